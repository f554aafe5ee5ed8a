"""Reference values for analytic_field_test.cc, from ../shared/eval/cases.py.

Run once:  /usr/bin/python3 tests/core/metric/gen_reference.py ../shared/eval > /tmp/ref.inc
and paste the arrays into analytic_field_test.cc (they are constants there: the test does not
need numpy or the evaluator)."""
import sys

import numpy as np

sys.path.insert(0, sys.argv[1])
import cases  # noqa: E402

rng = np.random.default_rng(20240501)


def pts(case):
    p = [(0.5, 0.5), (0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (1.0, 0.0)]
    if case == "cross":
        for d in [0.0, 0.01, 0.05, 0.1, 0.2, 0.215, 0.22, 0.3, 0.5]:
            p.append((0.5 + d, 0.5 - 0.7 * d))
    elif case == "circle":
        for r in [0.0, 0.3, 0.6, 0.7, 0.74, 0.75, 0.76, 0.8, 0.9, 1.2]:
            th = rng.uniform(0, np.pi / 2)
            p.append((r * np.cos(th), r * np.sin(th)))
    elif case == "diag":
        for d in [0.0, 0.002, -0.004, 0.01, -0.02, 0.03, 0.05, -0.1, 0.001, -0.0015, 0.006, -0.008]:
            x = rng.uniform(0, 1)
            p.append((x, 0.2 * x + 0.5 + d))
    elif case == "chi":
        for d in [0.0, 0.003, -0.006, 0.01, -0.02, 0.04]:
            x = rng.uniform(0, 1)
            p.append((x, 0.5 + 0.25 * np.sin(2 * np.pi * x) + d))
        for d in [0.0, 0.002, -0.008, 0.015, -0.03]:
            x = rng.uniform(0, 1)
            p.append((x, x + d))
        p.append((0.1, 0.1 + 0.001))
        p.append((0.75, 0.25 + 0.001))  # near the crossing of both fronts at x = 0.75? (y = 0.25)
    while len(p) < 20:
        p.append(tuple(rng.uniform(0, 1, 2)))
    return np.array(p)


def emit(label, case, P, **kw):
    a, b, d = cases.metric(case, P[:, 0], P[:, 1], **kw)
    print("// %s: cases.metric(%r, x, y%s)" % (label, case,
          "".join(", %s=%r" % kv for kv in kw.items())))
    print("const RefPoint k%s[] = {" % label)
    for (x, y), m11, m12, m22 in zip(P, a, b, d):
        print("    {%r, %r, %r, %r, %r}," % (float(x), float(y), float(m11), float(m12), float(m22)))
    print("};")


for case in cases.CASES:
    emit(case.capitalize(), case, pts(case))
emit("ChiScaled", "chi", pts("chi")[:10], scale=4.0)
emit("DiagEps", "diag", pts("diag")[:10], eps=0.02)
emit("CrossScaled", "cross", pts("cross")[:8], scale=2.5)

# diag and chi functions
print("// f(x, y): cases.f_diag / cases.f_chi")
print("const RefValue kFunctions[] = {")
for case in ["diag", "chi"]:
    f = cases.FUNCS[case][0]
    for (x, y) in pts(case)[:8]:
        print('    {"%s", %r, %r, %r},' % (case, float(x), float(y), float(f(x, y))))
print("};")

# sampled background at random points (and a few outside the square / on grid lines)
for case in ["diag", "chi"]:
    P = rng.uniform(0, 1, (16, 2))
    P = np.vstack([P, [[0.5, 0.5], [0.0, 0.37], [1.0, 0.999], [0.123, 0.123]]])
    # outside the square: BackgroundMetric clips to [0, 1]^2, i.e. the nearest boundary point
    P = np.vstack([P, [[-0.1, 0.3], [1.2, 0.45], [0.5, -3.0], [1.5, 1.5], [0.7, 1.0001]]])
    a, b, d = cases.metric(case, P[:, 0], P[:, 1], source="bg")
    print("// cases.metric(%r, x, y, source='bg') (200 x 200 BackgroundMetric)" % case)
    print("const RefPoint kBg%s[] = {" % case.capitalize())
    for (x, y), m11, m12, m22 in zip(P, a, b, d):
        print("    {%r, %r, %r, %r, %r}," % (float(x), float(y), float(m11), float(m12), float(m22)))
    print("};")
