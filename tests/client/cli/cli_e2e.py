#!/usr/bin/python3
"""End-to-end tests of the `amesh` binary's local subcommands (stats, convert): files in,
files out, --json output, exit codes. Plain python3 (numpy only for the evaluator case).

usage: cli_e2e.py --amesh PATH [--shared DIR] CASE      (exit 0 pass, 1 fail, 77 skip)
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

SKIP = 77
EXIT_OK, EXIT_USAGE, EXIT_INPUT, EXIT_FAILURE = 0, 1, 2, 3


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


def grid(n, jitter=0.0, seed=1):
    """n x n cells of the unit square, each split along (0,0)-(1,1) (0-based triangles);
    interior vertices moved by up to `jitter` cells."""
    rnd = random.Random(seed)
    def c(k):
        return k / n + (jitter * rnd.uniform(-1, 1) / n if 0 < k < n else 0.0)
    V = [(c(i), c(j)) for j in range(n + 1) for i in range(n + 1)]
    T = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            b, c, d = a + 1, a + n + 2, a + n + 1
            T += [(a, b, c), (a, c, d)]
    return V, T


def write_mesh(path, V, T):
    with open(path, "w") as f:
        f.write("MeshVersionFormatted 2\n\nDimension 2\n\nVertices\n%d\n" % len(V))
        for x, y in V:
            f.write("%.17g %.17g 0\n" % (x, y))
        f.write("\nTriangles\n%d\n" % len(T))
        for t in T:
            f.write("%d %d %d 0\n" % (t[0] + 1, t[1] + 1, t[2] + 1))
        f.write("\nEnd\n")


def write_sol(path, rows, kind):
    """rows: one tuple per vertex; kind 1 (scalar) or 3 (tensor m11 m12 m22)."""
    with open(path, "w") as f:
        f.write("MeshVersionFormatted 2\n\nDimension 2\n\nSolAtVertices\n%d\n1 %d\n" % (len(rows), kind))
        for r in rows:
            f.write(" ".join("%.17g" % v for v in r) + "\n")
        f.write("\nEnd\n")


def read_medit(path, keyword, per):
    """The records of `keyword` in a Medit ASCII file, as lists of `per` numbers."""
    tok = open(path).read().split()
    low = [t.lower() for t in tok]
    i = low.index(keyword.lower())
    n = int(tok[i + 1])
    vals = tok[i + 2:i + 2 + n * per]
    return [[float(v) for v in vals[k * per:(k + 1) * per]] for k in range(n)]


def read_sol_values(path):
    tok = open(path).read().split()
    low = [t.lower() for t in tok]
    i = low.index("solatvertices")
    n, nf, kind = int(tok[i + 1]), int(tok[i + 2]), int(tok[i + 3])
    check(nf == 1, "one field expected in %s" % path)
    ncomp = {1: 1, 2: 2, 3: 3}[kind]
    vals = [float(v) for v in tok[i + 4:i + 4 + n * ncomp]]
    return kind, [vals[k * ncomp:(k + 1) * ncomp] for k in range(n)]


class Runner:
    def __init__(self, amesh, shared, tmp):
        self.amesh, self.shared, self.tmp = amesh, shared, tmp

    def path(self, name):
        return os.path.join(self.tmp, name)

    def run(self, *args, expect=None):
        p = subprocess.run([self.amesh, *args], capture_output=True, text=True, timeout=100)
        # A crash shows as a negative return code (signal): never acceptable.
        check(p.returncode >= 0, "amesh %s crashed (signal %d): %s" % (" ".join(args), -p.returncode, p.stderr))
        check("terminate called" not in p.stderr, "uncaught exception: " + p.stderr)
        if expect is not None:
            check(p.returncode == expect, "amesh %s: exit %d, expected %d\nstdout: %s\nstderr: %s" %
                  (" ".join(args), p.returncode, expect, p.stdout[-2000:], p.stderr[-2000:]))
        if p.returncode != 0:
            check(p.stderr.strip() != "", "amesh %s failed without a message" % " ".join(args))
        return p

    def square(self, n=4, name="sq.mesh", jitter=0.0):
        V, T = grid(n, jitter)
        write_mesh(self.path(name), V, T)
        return self.path(name), V, T


# ------------------------------------------------------------------------------------------
def case_help(r):
    p = r.run("--help", expect=EXIT_OK)
    check("Exit codes" in p.stdout and "stats" in p.stdout and "convert" in p.stdout, p.stdout)
    r.run("--version", expect=EXIT_OK)
    p = r.run("stats", "--help", expect=EXIT_OK)
    check("--case" in p.stdout and "--metric" in p.stdout and "--json" in p.stdout, p.stdout)
    r.run("convert", "--help", expect=EXIT_OK)


def case_usage_errors(r):
    m, _, _ = r.square()
    r.run(expect=EXIT_USAGE)                                    # no subcommand
    r.run("frobnicate", expect=EXIT_USAGE)                      # unknown subcommand
    r.run("stats", m, "--case", "chi", "--bogus", expect=EXIT_USAGE)
    r.run("stats", m, expect=EXIT_USAGE)                        # no metric
    r.run("stats", "--case", "chi", expect=EXIT_USAGE)          # no mesh
    r.run("stats", m, "--case", "chi", "--metric", m, m, expect=EXIT_USAGE)  # both
    r.run("stats", m, "--metric", m, expect=EXIT_USAGE)         # one file only
    r.run("stats", m, "--case", "chi", "--colour", "purple", expect=EXIT_USAGE)
    r.run("convert", m, expect=EXIT_USAGE)                      # no output
    r.run("convert", m, r.path("out.txt"), expect=EXIT_USAGE)   # unsupported output
    r.run("convert", m, r.path("o.mesh"), "--sol-out", r.path("o.txt"), expect=EXIT_USAGE)


def case_stats_table(r):
    m, V, T = r.square(6)
    p = r.run("stats", m, "--case", "chi", expect=EXIT_OK)
    check("%d vertices, %d triangles" % (len(V), len(T)) in p.stdout, p.stdout)
    check("valid       yes" in p.stdout, p.stdout)
    check("angles" in p.stdout and "edge len_M" in p.stdout and "quality_M" in p.stdout, p.stdout)


def expected_uniform(n, h):
    """Figures of the n x n grid in M = I / h^2: sides n/h... in closed form."""
    side, diag = (1.0 / n) / h, math.sqrt(2.0) * (1.0 / n) / h
    nside, ndiag = 2 * n * (n + 1), n * n
    mean = (nside * side + ndiag * diag) / (nside + ndiag)
    return side, diag, nside, ndiag, mean


def case_stats_json(r):
    n, h = 4, 0.3
    m, V, T = r.square(n)
    out = r.path("report.json")
    p = r.run("stats", m, "--case", "uniform", "--param", "h=%r" % h, "--json", "--out", out,
              expect=EXIT_OK)
    j = json.loads(p.stdout)
    check(json.load(open(out)) == j, "--out differs from --json")
    check(j["nv"] == len(V) and j["nt"] == len(T) and j["nq"] == 0, j)
    check(j["valid"]["ok"] is True and j["valid"]["n_boundary_edges"] == 4 * n, j["valid"])
    # Right isosceles triangles: 2/3 of the corners at 45 degrees, 1/3 at 90.
    counts = [0] * 18
    counts[4], counts[9] = 4 * n * n, 2 * n * n
    check(j["angles"]["hist10_counts"] == counts, j["angles"])
    check(abs(j["angles"]["pct_70_100"] - 100.0 / 3) < 1e-9, j["angles"])
    side, diag, nside, ndiag, mean = expected_uniform(n, h)
    e = j["edge_len_metric"]
    check(e["n_edges"] == nside + ndiag, e)
    check(abs(e["mean"] - mean) < 1e-12 and abs(e["min"] - side) < 1e-12 and abs(e["max"] - diag) < 1e-12, e)
    check(e["pct_in_[1/sqrt2,sqrt2]"] == 100.0, e)
    q = j["quality_metric"]
    check(abs(q["mean"] - math.sqrt(3) / 2) < 1e-12, q)
    check(j["alignment"]["n_aniso_edges"] == 0 and j["alignment"]["mean_dev_deg"] is None, j["alignment"])
    for k in ("timings", "metric"):
        check(k in j, "missing key " + k)


def case_stats_background(r):
    n, h = 4, 0.3
    m, V, T = r.square(n)
    bg, _, _ = r.square(3, "bg.mesh")
    nbg = 16
    write_sol(r.path("bg.sol"), [(1 / h ** 2, 0.0, 1 / h ** 2)] * nbg, 3)
    p = r.run("stats", m, "--metric", bg, r.path("bg.sol"), "--json", expect=EXIT_OK)
    j = json.loads(p.stdout)
    _, _, _, _, mean = expected_uniform(n, h)
    check(abs(j["edge_len_metric"]["mean"] - mean) < 1e-9, j["edge_len_metric"])
    check("background" in j["metric"], j["metric"])
    # A scalar .sol is not a metric; a non-SPD tensor is rejected; wrong vertex count too.
    write_sol(r.path("scalar.sol"), [(1.0,)] * nbg, 1)
    p = r.run("stats", m, "--metric", bg, r.path("scalar.sol"), expect=EXIT_INPUT)
    check("type 3" in p.stderr, p.stderr)
    write_sol(r.path("neg.sol"), [(1.0, 0.0, -1.0)] * nbg, 3)
    r.run("stats", m, "--metric", bg, r.path("neg.sol"), expect=EXIT_INPUT)
    write_sol(r.path("short.sol"), [(1.0, 0.0, 1.0)] * 5, 3)
    r.run("stats", m, "--metric", bg, r.path("short.sol"), expect=EXIT_INPUT)


def case_stats_picture(r):
    m, V, T = r.square(8)
    svg = r.path("pic.svg")
    r.run("stats", m, "--case", "chi", "--picture", svg, expect=EXIT_OK)
    root = ET.parse(svg).getroot()
    check(root.tag.endswith("svg"), root.tag)
    polys = [e for e in root.iter() if e.tag.endswith("polygon")]
    check(len(polys) == len(T), "%d polygons for %d triangles" % (len(polys), len(T)))
    r.run("stats", m, "--case", "chi", "--picture", svg, "--colour", "angle", expect=EXIT_OK)
    r.run("stats", m, "--case", "chi", "--picture", r.path("no/such/dir.svg"), expect=EXIT_FAILURE)


def case_convert_roundtrip(r):
    m, V, T = r.square(5)
    chain = ["a.meshb", "b.msh", "c.mesh"]
    src = m
    for name in chain:
        r.run("convert", src, r.path(name), expect=EXIT_OK)
        src = r.path(name)
    V2 = read_medit(r.path("c.mesh"), "Vertices", 3)
    T2 = read_medit(r.path("c.mesh"), "Triangles", 4)
    check(len(V2) == len(V) and len(T2) == len(T), "counts changed")
    for (x, y), v in zip(V, V2):
        check(x == v[0] and y == v[1], "vertex moved: %r -> %r" % ((x, y), v))
    check(sorted(tuple(int(k) - 1 for k in t[:3]) for t in T2) == sorted(T), "triangles changed")
    # binary v3 and a .vtu with cell fields
    r.run("convert", m, r.path("d.meshb"), "--meshb-version", "3", expect=EXIT_OK)
    r.run("convert", r.path("d.meshb"), r.path("e.vtu"), "--case", "chi", expect=EXIT_OK)
    root = ET.parse(r.path("e.vtu")).getroot()
    piece = next(e for e in root.iter() if e.tag == "Piece")
    check(int(piece.get("NumberOfCells")) == len(T), piece.attrib)
    names = [e.get("Name") for e in root.iter() if e.tag == "DataArray"]
    check("max_angle" in names and "quality_metric" in names, names)
    # write failure (directory does not exist) is exit 3
    r.run("convert", m, r.path("no/such/dir.mesh"), expect=EXIT_FAILURE)


def case_convert_fields(r):
    m, V, T = r.square(3)
    rows = [(1.0 + i, 0.5 * i, 3.0 + i) for i in range(len(V))]
    write_sol(r.path("in.sol"), rows, 3)
    r.run("convert", m, r.path("f.msh"), "--sol", r.path("in.sol"), expect=EXIT_OK)
    r.run("convert", r.path("f.msh"), r.path("g.mesh"), "--sol-out", r.path("g.sol"), expect=EXIT_OK)
    kind, back = read_sol_values(r.path("g.sol"))
    check(kind == 3, "field type %d" % kind)
    check([tuple(b) for b in back] == rows, "field values changed")
    # .msh -> .mesh without --sol-out: written, with a note that the field was dropped
    p = r.run("convert", r.path("f.msh"), r.path("h.mesh"), expect=EXIT_OK)
    check("--sol-out" in p.stderr, p.stderr)
    # a .sol that does not fit the mesh
    write_sol(r.path("short.sol"), rows[:4], 3)
    r.run("convert", m, r.path("i.msh"), "--sol", r.path("short.sol"), expect=EXIT_INPUT)


def case_missing_file(r):
    m, _, _ = r.square()
    missing = r.path("does_not_exist.mesh")
    p = r.run("stats", missing, "--case", "chi", expect=EXIT_INPUT)
    check("does_not_exist.mesh" in p.stderr, p.stderr)
    r.run("convert", missing, r.path("o.mesh"), expect=EXIT_INPUT)
    r.run("stats", m, "--metric", m, r.path("nope.sol"), expect=EXIT_INPUT)
    r.run("convert", m, r.path("o.msh"), "--sol", r.path("nope.sol"), expect=EXIT_INPUT)


def case_malformed_file(r):
    bad = r.path("bad.mesh")
    with open(bad, "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n")
    r.run("stats", bad, "--case", "chi", expect=EXIT_INPUT)
    r.run("convert", bad, r.path("o.mesh"), expect=EXIT_INPUT)
    idx = r.path("idx.mesh")
    with open(idx, "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\n"
                "Triangles\n1\n1 2 9 0\nEnd\n")
    r.run("stats", idx, "--case", "chi", expect=EXIT_INPUT)
    junk = r.path("junk.meshb")
    with open(junk, "wb") as f:
        f.write(bytes(range(256)) * 7)
    r.run("stats", junk, "--case", "chi", expect=EXIT_INPUT)
    r.run("convert", junk, r.path("o.mesh"), expect=EXIT_INPUT)
    empty = r.path("empty.msh")
    open(empty, "w").close()
    r.run("convert", empty, r.path("o.mesh"), expect=EXIT_INPUT)


def case_unknown_case(r):
    m, _, _ = r.square()
    p = r.run("stats", m, "--case", "bogus", expect=EXIT_INPUT)
    check("bogus" in p.stderr, p.stderr)
    r.run("convert", m, r.path("o.vtu"), "--case", "bogus", expect=EXIT_INPUT)


def case_bad_metric(r):
    m, _, _ = r.square()
    r.run("stats", m, "--case", "uniform", "--param", "h=-1", expect=EXIT_INPUT)
    r.run("stats", m, "--case", "chi", "--eps", "0", expect=EXIT_INPUT)
    p = r.run("stats", m, "--case", "chi", "--param", "novalue", expect=EXIT_INPUT)
    check("key=value" in p.stderr, p.stderr)
    r.run("stats", m, "--case", "chi", "--param", "frobs=2", expect=EXIT_INPUT)


def case_stats_matches_evaluator(r):
    ev = os.path.join(r.shared, "eval", "evaluate.py")
    if not os.path.exists(ev):
        print("skip: no evaluator at", ev)
        return SKIP
    if subprocess.run(["/usr/bin/python3", "-c", "import numpy"], capture_output=True).returncode:
        print("skip: python3-numpy missing")
        return SKIP
    # Jittered: on a lattice, lengths of exactly 1/sqrt2 in the clipped part of chi make the
    # percentages depend on the last bit of numpy's SIMD tanh (see evaluate_crosscheck_test.cc).
    m, V, T = r.square(30, jitter=0.3)
    p = r.run("stats", m, "--case", "chi", "--json", expect=EXIT_OK)
    ours = json.loads(p.stdout)
    py = json.loads(subprocess.run(["/usr/bin/python3", ev, m, "chi"], capture_output=True,
                                   text=True, check=True).stdout)
    for sect in ("angles", "edge_len_metric", "quality_metric", "alignment"):
        for k, v in py[sect].items():
            if isinstance(v, list):
                check(v == ours[sect][k] or all(abs(a - b) <= 1e-6 * max(abs(a), 1) for a, b in zip(v, ours[sect][k])),
                      "%s.%s" % (sect, k))
            elif isinstance(v, (int, float)) and v is not None:
                o = ours[sect][k]
                check(abs(v - o) <= 1e-6 * max(abs(v), abs(o)) + 1e-12, "%s.%s: %r vs %r" % (sect, k, v, o))


def case_adapt_geometry(r):
    """adapt --local --geometry: the hole's boundary vertices on the circle, errors with the
    file and line, --reconstruct excluding --geometry."""
    p = r.run("adapt", "--help", expect=EXIT_OK)
    if "--geometry" not in p.stdout:
        return SKIP  # a build without the client library: adapt is a placeholder
    geom = r.path("hole.geom")
    with open(geom, "w") as f:
        f.write("# square and hole\npoint 1 0 0\npoint 2 1 0\npoint 3 1 1\npoint 4 0 1\n"
                "segment 1 2 1\nsegment 2 3 2\nsegment 3 4 3\nsegment 4 1 4\n"
                "circle 0.5 0.5 0.3 5\n")
    out = r.path("hole.mesh")
    r.run("adapt", "--local", "-q", "--case", "uniform", "--param", "h=0.1", "--geometry", geom,
          "--hausd", "0.001", "-o", out, expect=EXIT_OK)
    V = read_medit(out, "Vertices", 3)
    E = read_medit(out, "Edges", 3)
    hole = [e for e in E if int(e[2]) == 5]
    check(len(hole) > 30, "%d hole edges (hausd 0.001 asks for more than 30)" % len(hole))
    for e in hole:
        for v in e[:2]:
            x, y = V[int(v) - 1][:2]
            rad = math.hypot(x - 0.5, y - 0.5)
            check(abs(rad - 0.3) < 1e-12, "hole vertex at radius %.17g" % rad)
    bad = r.path("bad.geom")
    with open(bad, "w") as f:
        f.write("point 1 0 0\npoint 2 1 0\npoint 3 1 1\nsegment 1 2 1\n\nsegment 3 1 2\n")
    p = r.run("adapt", "--local", "--case", "uniform", "--geometry", bad, expect=EXIT_INPUT)
    check("bad.geom:6:" in p.stderr and "previous curve ended at point '2'" in p.stderr, p.stderr)
    p = r.run("adapt", "--local", "--case", "uniform", "--geometry", r.path("none.geom"),
              expect=EXIT_INPUT)
    check("none.geom" in p.stderr, p.stderr)
    r.run("adapt", "--local", "--case", "uniform", "--geometry", geom, "--reconstruct",
          expect=EXIT_USAGE)
    r.run("adapt", "--local", "--case", "uniform", "--ridge-angle", "200", expect=EXIT_USAGE)


CASES = {k[5:]: v for k, v in globals().items() if k.startswith("case_")}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--amesh", required=True)
    ap.add_argument("--shared", default="")
    ap.add_argument("case", choices=sorted(CASES))
    a = ap.parse_args()
    if not os.access(a.amesh, os.X_OK):
        print("no amesh binary at", a.amesh)
        return 1
    with tempfile.TemporaryDirectory(prefix="amesh_cli_") as tmp:
        try:
            rc = CASES[a.case](Runner(a.amesh, a.shared, tmp))
        except Failure as e:
            print("FAIL:", e)
            return 1
        except (ValueError, KeyError, OSError, StopIteration, ET.ParseError) as e:
            print("FAIL: unexpected %s: %s" % (type(e).__name__, e))
            return 1
    if rc == SKIP:
        return SKIP
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
