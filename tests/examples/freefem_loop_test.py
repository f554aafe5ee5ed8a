#!/usr/bin/python3
"""FreeFEM as a client (client/examples/freefem/lshape_loop.edp) end to end: a spawned
amesh-server, FreeFem++ running the L-shape loop against it for three adaptations (complexity
500 -> 1000 -> 2000) beside its adaptmesh loop, and its CSV: the amesh iterates grow with the
complexity, their L2 and H1 errors fall by a factor at every iteration, adaptmesh matched the
vertex counts, no boundary edge lost its Dirichlet label. The last adapted mesh is read back
here as well: every boundary edge of its triangles is in its Edges with a side label 1..6 and
each label covers that side's length. The same for `-case source` (the unit square with the
interior r^(1/2) singularity, labels 1..4), both loops for 4 solves. Then the script's failures:
a wrong amesh path and no server both exit 3 with a message naming the cause, an unknown -case
exits 2.

  freefem_loop_test.py --server BIN --amesh BIN --script lshape_loop.edp [--freefem FreeFem++]
Exit code 77 (skip) when FreeFem++ is not installed (Debian: freefem++).
"""
import argparse
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fixtures"))
import spawn_server  # noqa: E402

SKIP = 77
ITERATIONS = 4
SIDES = {1: 1.0, 2: 1.0, 3: 2.0, 4: 2.0, 5: 1.0, 6: 1.0}
SQUARE_SIDES = {1: 1.0, 2: 1.0, 3: 1.0, 4: 1.0}


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def run_script(a, workdir, server, amesh, iterations, adaptmesh=1, case="corner"):
    cmd = [a.freefem, "-nw", "-v", "0", a.script, "-server", server, "-amesh", amesh,
           "-iterations", str(iterations), "-workdir", workdir, "-adaptmesh", str(adaptmesh),
           "-case", case]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def read_medit(path):
    """Vertices, triangles and (v0, v1, ref) edges of an ASCII Medit mesh (0-based)."""
    with open(path) as f:
        tok = f.read().split()
    xy, tri, edges, i = [], [], [], 0
    while i < len(tok):
        key = tok[i]
        i += 1
        if key == "Vertices":
            n = int(tok[i])
            xy = [(float(tok[i + 1 + 3 * k]), float(tok[i + 2 + 3 * k])) for k in range(n)]
            i += 1 + 3 * n
        elif key == "Triangles":
            n = int(tok[i])
            tri = [tuple(int(tok[i + 1 + 4 * k + j]) - 1 for j in range(3)) for k in range(n)]
            i += 1 + 4 * n
        elif key == "Edges":
            n = int(tok[i])
            edges = [(int(tok[i + 1 + 3 * k]) - 1, int(tok[i + 2 + 3 * k]) - 1,
                      int(tok[i + 3 + 3 * k])) for k in range(n)]
            i += 1 + 3 * n
    return xy, tri, edges


def check_labels(path, sides):
    xy, tri, edges = read_medit(path)
    if not tri or not edges:
        fail("%s: no triangles or no edges" % path)
    count = {}
    for t in tri:
        for j in range(3):
            e = tuple(sorted((t[j], t[(j + 1) % 3])))
            count[e] = count.get(e, 0) + 1
    boundary = {e for e, c in count.items() if c == 1}
    labelled = {tuple(sorted(e[:2])): e[2] for e in edges}
    missing = boundary - set(labelled)
    if missing:
        fail("%s: %d boundary edges not in Edges, e.g. %s" % (path, len(missing),
                                                               sorted(missing)[0]))
    length = {}
    for (v0, v1), ref in labelled.items():
        if (v0, v1) not in boundary:
            fail("%s: Edges entry %d-%d (ref %d) is not on the boundary" % (path, v0, v1, ref))
        if ref not in sides:
            fail("%s: boundary edge %d-%d has label %d, not a side label 1..%d" % (
                path, v0, v1, ref, len(sides)))
        d = math.dist(xy[v0], xy[v1])
        length[ref] = length.get(ref, 0.0) + d
    for ref, want in sides.items():
        if abs(length.get(ref, 0.0) - want) > 1e-9:
            fail("%s: label %d covers length %.12g, side length %g" % (path, ref,
                                                                      length.get(ref, 0.0), want))
    return len(xy), len(boundary)


def main():
    ap = argparse.ArgumentParser()
    for a in ("--server", "--amesh", "--script"):
        ap.add_argument(a, required=True)
    ap.add_argument("--freefem", default="")
    a = ap.parse_args()
    a.freefem = a.freefem or shutil.which("FreeFem++-nw") or shutil.which("FreeFem++") or ""
    if not a.freefem or not os.access(a.freefem, os.X_OK):
        print("SKIP: FreeFem++ not found (install freefem++)")
        return SKIP

    srv, port, log = spawn_server.start(a.server)
    out = tempfile.mkdtemp(prefix="amesh-freefem-")
    server = "127.0.0.1:%d" % port
    try:
        results = []
        for case, table, sides in (("corner", "lshape.csv", SIDES),
                                   ("source", "source.csv", SQUARE_SIDES)):
            workdir = os.path.join(out, case)
            run = run_script(a, workdir, server, a.amesh, ITERATIONS, case=case)
            print(run.stdout)
            if run.returncode != 0:
                fail("-case %s: the script exited %d: %s\nserver: %s" % (
                    case, run.returncode, run.stdout + run.stderr, "".join(log[-20:])))
            with open(os.path.join(workdir, table)) as f:
                results.append((case, workdir, sides, list(csv.DictReader(f))))
        # The failures, while the server is up: a wrong amesh path, then a port nobody serves.
        bad_amesh = run_script(a, os.path.join(out, "bad"), server,
                               os.path.join(out, "no-such-amesh"), 2, 0)
    finally:
        srv.terminate()
        srv.wait(20)
    no_server = run_script(a, os.path.join(out, "bad"), server, a.amesh, 2, 0)
    bad_case = run_script(a, os.path.join(out, "bad"), server, a.amesh, 2, 0, "edge")

    summary = [check_run(*r) for r in results]

    # FreeFEM prints cerr on stdout.
    said = bad_amesh.stdout + bad_amesh.stderr
    if bad_amesh.returncode != 3 or "command not found, check -amesh" not in said:
        fail("wrong -amesh: exit %d, output %s" % (bad_amesh.returncode, said))
    said = no_server.stdout + no_server.stderr
    if no_server.returncode != 3 or "is an amesh server listening at %s" % server not in said:
        fail("no server: exit %d, output %s" % (no_server.returncode, said))
    said = bad_case.stdout + bad_case.stderr
    if bad_case.returncode != 2 or "-case corner|source" not in said:
        fail("-case edge: exit %d, output %s" % (bad_case.returncode, said))

    for line in summary:
        print(line)
    shutil.rmtree(out, ignore_errors=True)  # kept when a check fails, to look at
    return 0


def check_run(case, workdir, sides, rows):
    """The CSV of one -case run and its last amesh mesh; returns a summary line."""
    def fail_case(msg):
        fail("-case %s: %s" % (case, msg))

    by = {m: [r for r in rows if r["method"] == m] for m in ("amesh", "adaptmesh")}
    for m, rs in by.items():
        if [int(r["iteration"]) for r in rs] != list(range(ITERATIONS)):
            fail_case("%s rows: %s" % (m, [r["iteration"] for r in rs]))
        for r in rs:
            if int(r["unlabelled_edges"]) != 0 or float(r["dirichlet_residual"]) > 1e-9:
                fail_case("%s iteration %s: %s unlabelled boundary edges, Dirichlet residual %s"
                          % (m, r["iteration"], r["unlabelled_edges"], r["dirichlet_residual"]))
        for k in range(1, ITERATIONS):
            r, p = rs[k], rs[k - 1]
            # Complexity doubles: about half the L2 error (the singularity included).
            if not float(r["l2"]) < float(p["l2"]) / 1.4:
                fail_case("%s iteration %d: L2 error %s not 1.4x below %s" % (m, k, r["l2"],
                                                                               p["l2"]))
            if not float(r["h1"]) < float(p["h1"]):
                fail_case("%s iteration %d: H1 error %s not below %s" % (m, k, r["h1"],
                                                                          p["h1"]))
            if not int(r["vertices"]) > int(p["vertices"]):
                fail_case("%s iteration %d: %s vertices after %s" % (m, k, r["vertices"],
                                                                      p["vertices"]))
    for k in range(1, ITERATIONS):
        c, n = float(by["amesh"][k]["complexity"]), int(by["amesh"][k]["vertices"])
        if c != 500 * 2 ** (k - 1) or not 0.5 * c < n < 2 * c:
            fail_case("amesh iteration %d: %d vertices for complexity %g" % (k, n, c))
        nb = int(by["adaptmesh"][k]["vertices"])
        if abs(nb / n - 1) > 0.15:
            fail_case("adaptmesh iteration %d: %d vertices, amesh %d (not matched)"
                      % (k, nb, n))

    last = os.path.join(workdir, "amesh_%d.mesh" % (ITERATIONS - 1))
    nv, nbe = check_labels(last, sides)
    if nv != int(by["amesh"][-1]["vertices"]) or nbe != int(by["amesh"][-1]["boundary_edges"]):
        fail_case("%s: %d vertices, %d boundary edges; FreeFEM read %s, %s" % (
            last, nv, nbe, by["amesh"][-1]["vertices"], by["amesh"][-1]["boundary_edges"]))
    return "freefem loop, %s: " % case + ", ".join(
        "N %s/%s L2 %.3e/%.3e" % (ra["vertices"], rb["vertices"], float(ra["l2"]),
                                  float(rb["l2"])) for ra, rb in zip(by["amesh"],
                                                                     by["adaptmesh"]))


if __name__ == "__main__":
    sys.exit(main())
