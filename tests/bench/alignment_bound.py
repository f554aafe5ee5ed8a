#!/usr/bin/python3
"""How aligned can a triangle mesh be? Alignment by anisotropy band, and the cross case's bound.

evaluate.py counts an edge as aligned when it lies within 10 degrees of an eigenvector of the
metric at its midpoint, among the edges where the anisotropy r = hmax / hmin >= 2. A triangle has
three edges in three directions; at most two of them follow the two (orthogonal) eigenvectors,
the third is a diagonal. A unit right triangle of aspect r has its diagonal atan(1 / r) off the
long eigenvector, so where r < 5.67 (atan(1/r) > 10 degrees) about one edge in three cannot be
aligned, however good the mesh. Quads have no diagonal.

  alignment_bound.py bands MESH CASE     alignment of MESH (medit) per band of r, and the rough
                                         bound 100 - (share of edges with r < 5.67) / 3
  alignment_bound.py cross [OUT.mesh]    the ideal mesh of the cross metric -- the tensor grid
                                         with unit spacing in the metric along x and y, each cell
                                         split by a diagonal -- and its alignment: no triangle
                                         mesh that is unit in the metric does much better

Needs ../shared/eval (evaluate.py, cases.py, medit.py) on the path: set AMESH_EVAL_DIR to that
directory (default: ../shared/eval beside the repository).
"""
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
EVAL = os.environ.get("AMESH_EVAL_DIR", os.path.join(HERE, "..", "..", "..", "shared", "eval"))
sys.path.insert(0, EVAL)
import cases  # noqa: E402
import evaluate  # noqa: E402
import medit  # noqa: E402

R_DIAGONAL = 1.0 / np.tan(np.radians(10.0))  # 5.67: a unit right triangle's diagonal is aligned


def bands(V, T, Q, case):
    E, _ = evaluate.unique_edges(T, Q)
    M = evaluate.metric_fn(case, None, 1.0)
    pm = 0.5 * (V[E[:, 0]] + V[E[:, 1]])
    a, b, c = M(pm[:, 0], pm[:, 1])
    l1, l2, phi = cases.eig_sym(a, b, c)
    r = np.sqrt(np.maximum(l1, 1e-300) / np.maximum(l2, 1e-300))
    sel = r >= 2.0
    d = V[E[sel, 1]] - V[E[sel, 0]]
    dth = np.degrees(np.abs(np.arctan2(d[:, 1], d[:, 0]) - phi[sel])) % 90.0
    ok = np.minimum(dth, 90.0 - dth) <= 10.0
    rs = r[sel]
    rows = []
    for lo, hi in [(2, 3), (3, 4), (4, R_DIAGONAL), (R_DIAGONAL, 10), (10, np.inf)]:
        z = (rs >= lo) & (rs < hi)
        rows.append((lo, hi, 100.0 * z.mean(), 100.0 * ok[z].mean() if z.any() else float("nan"),
                     100.0 * (z & ~ok).sum() / len(ok)))
    bound = 100.0 - 100.0 * (rs < R_DIAGONAL).mean() / 3.0
    lo = rs < R_DIAGONAL
    split = (100.0 * lo.mean(), 100.0 * ok[lo].mean() if lo.any() else float("nan"),
             100.0 * ok[~lo].mean() if (~lo).any() else float("nan"))
    return 100.0 * ok.mean(), len(ok), rows, bound, split


def print_bands(V, T, Q, case):
    pct, n, rows, bound, split = bands(V, T, Q, case)
    print(f"aligned within 10 deg: {pct:.1f}% of {n} anisotropic edges (r >= 2)")
    print("| r band | % of anisotropic edges | % aligned in band | misses (points of the total) |")
    print("|---|---|---|---|")
    for lo, hi, share, al, miss in rows:
        print(f"| [{lo:g}, {hi:.3g}) | {share:.1f} | {al:.1f} | {miss:.1f} |")
    print(f"r < {R_DIAGONAL:.2f}: {split[0]:.1f}% of the edges, {split[1]:.1f}% of them aligned;"
          f" r >= {R_DIAGONAL:.2f}: {split[2]:.1f}% aligned")
    print(f"rough bound for triangles (a third of the edges with r < {R_DIAGONAL:.2f} are diagonals):"
          f" {bound:.1f}%")


def unit_nodes(h):
    """Nodes on [0, 1] with unit spacing in the 1D metric 1 / h(x)^2."""
    xs = np.linspace(0.0, 1.0, 200001)
    f = 1.0 / h(xs)
    F = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(xs))])
    n = max(1, int(round(F[-1])))
    return np.interp(np.linspace(0.0, F[-1], n + 1), F, xs)


def cross_grid():
    def h(x):
        return np.minimum(2.0 ** (20.0 * np.abs(x - 0.5)) * 0.005, 0.1)  # cases.metric_cross

    x = unit_nodes(h)
    y = x.copy()
    ny = len(y)
    X, Y = np.meshgrid(x, y, indexing="ij")
    V = np.c_[X.ravel(), Y.ravel()]
    T = []
    for i in range(len(x) - 1):
        for j in range(ny - 1):
            a, b, c, d = i * ny + j, (i + 1) * ny + j, (i + 1) * ny + j + 1, i * ny + j + 1
            # diagonals mirrored about x = 0.5 and y = 0.5, as the mesh should be
            if (0.5 * (x[i] + x[i + 1]) - 0.5) * (0.5 * (y[j] + y[j + 1]) - 0.5) < 0:
                T += [[a, b, d], [b, c, d]]
            else:
                T += [[a, b, c], [a, c, d]]
    return V, np.array(T, dtype=np.int64)


def write_medit(path, V, T):
    with open(path, "w") as f:
        f.write(f"MeshVersionFormatted 2\nDimension 2\nVertices\n{len(V)}\n")
        for p in V:
            f.write(f"{p[0]:.17g} {p[1]:.17g} 0\n")
        f.write(f"Triangles\n{len(T)}\n")
        for t in T:
            f.write(f"{t[0] + 1} {t[1] + 1} {t[2] + 1} 0\n")
        f.write("End\n")


def main(argv):
    if len(argv) >= 4 and argv[1] == "bands":
        m = medit.read_mesh(argv[2])
        print_bands(m["V"], m["T"], m["Q"], argv[3])
        return 0
    if len(argv) >= 2 and argv[1] == "cross":
        V, T = cross_grid()
        print(f"cross: ideal tensor grid, {len(V)} vertices, {len(T)} right triangles")
        if len(argv) >= 3:
            write_medit(argv[2], V, T)
        print_bands(V, T, np.zeros((0, 4), dtype=np.int64), "cross")
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
