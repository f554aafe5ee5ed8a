#!/usr/bin/python3
"""End-to-end tests of `amesh adapt`, `amesh health` and `amesh capabilities` against a spawned
amesh-server: files in, files out, --json, --local vs remote, exit codes and error messages.

usage: cli_remote_e2e.py --amesh PATH --server-bin PATH CASE     (exit 0 pass, 1 fail)
"""
import argparse
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import xml.etree.ElementTree as ET

EXIT_OK, EXIT_USAGE, EXIT_INPUT, EXIT_FAILURE, EXIT_CANCELLED = 0, 1, 2, 3, 4


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


class Server:
    def __init__(self, binary, *args):
        self.p = subprocess.Popen([binary, "--listen", "127.0.0.1:0", "--log-format", "json",
                                   *args], stderr=subprocess.PIPE, text=True)
        self.log = []
        self.port = None
        end = time.time() + 15
        while time.time() < end and self.port is None:
            line = self.p.stderr.readline()
            if not line:
                break
            self.log.append(line)
            try:
                ev = json.loads(line)
            except ValueError:
                continue
            if ev.get("event") == "listening":
                self.port = ev["port"]
        check(self.port is not None, "server did not start: " + "".join(self.log))
        threading.Thread(target=lambda: [self.log.append(l) for l in self.p.stderr],
                         daemon=True).start()
        self.target = "127.0.0.1:%d" % self.port

    def stop(self):
        self.p.send_signal(signal.SIGTERM)
        rc = self.p.wait(timeout=30)
        check(rc == 0, "server exit code %d" % rc)


def run(amesh, *args, timeout=120):
    r = subprocess.run([amesh, *args], capture_output=True, text=True, timeout=timeout)
    return r.returncode, r.stdout, r.stderr


def read_medit_vertices(path):
    with open(path) as f:
        tok = f.read().split()
    i = tok.index("Vertices")
    n = int(tok[i + 1])
    return [(float(tok[i + 2 + 3 * k]), float(tok[i + 3 + 3 * k])) for k in range(n)]


def read_sol_values(path):
    with open(path) as f:
        tok = f.read().split()
    i = tok.index("SolAtVertices")
    n, nf = int(tok[i + 1]), int(tok[i + 2])
    types = [int(t) for t in tok[i + 3:i + 3 + nf]]
    check(types == [1] * nf, "scalar fields expected, got types %s" % types)
    vals = [float(t) for t in tok[i + 3 + nf:i + 3 + nf + n * nf]]
    return n, nf, vals


def write_grid(d, n):
    """n x n grid of the unit square with boundary edges (refs 1-4) and corners (1-based)."""
    V = [(i / n, j / n) for j in range(n + 1) for i in range(n + 1)]
    T = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            T += [(a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)]
    k = n + 1
    E = [(i, i + 1, 1) for i in range(n)] + [(j * k + n, (j + 1) * k + n, 2) for j in range(n)]
    E += [(n * k + i, n * k + i - 1, 3) for i in range(n, 0, -1)]
    E += [(j * k, (j - 1) * k, 4) for j in range(n, 0, -1)]
    path = os.path.join(d, "bg.mesh")
    with open(path, "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 2\nVertices\n%d\n" % len(V))
        for x, y in V:
            f.write("%.17g %.17g 0\n" % (x, y))
        f.write("Edges\n%d\n" % len(E))
        for a, b, r in E:
            f.write("%d %d %d\n" % (a + 1, b + 1, r))
        f.write("Triangles\n%d\n" % len(T))
        for t in T:
            f.write("%d %d %d 0\n" % (t[0] + 1, t[1] + 1, t[2] + 1))
        f.write("Corners\n4\n1\n%d\n%d\n%d\nEnd\n" % (n + 1, k * k, n * k + 1))
    return path, V


def write_sol(path, rows, kind):
    with open(path, "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n%d\n1 %d\n" % (len(rows), kind))
        for r in rows:
            f.write(" ".join("%.17g" % v for v in r) + "\n")
        f.write("End\n")


def case_adapt_files(a, d):
    s = Server(a.server_bin)
    try:
        rc, out, err = run(a.amesh, "adapt", "--server", s.target, "--case", "uniform",
                           "--param", "h=0.1", "-o", d + "/out.mesh", "--stats", d + "/s.json",
                           "--picture", d + "/p.svg", "--json", "--request-id", "cli-e2e")
        check(rc == EXIT_OK, "adapt rc %d: %s" % (rc, err))
        j = json.loads(out)
        check(j["mode"] == "remote" and j["request_id"] == "cli-e2e", "summary %s" % out[:300])
        nv = len(read_medit_vertices(d + "/out.mesh"))
        check(nv == j["vertices"] and 80 < nv < 250, "vertices %d vs %s" % (nv, j["vertices"]))
        st = json.load(open(d + "/s.json"))
        check(st["nv"] == nv, "stats nv %s" % st["nv"])
        check(j["report"]["nv"] == nv, "report in summary")
        ET.parse(d + "/p.svg")
        check(any('"cli-e2e"' in l for l in s.log), "request id not in the server log")
    finally:
        s.stop()


def case_local_matches_remote(a, d):
    s = Server(a.server_bin)
    try:
        rc, _, err = run(a.amesh, "adapt", "--server", s.target, "--case", "chi", "-q",
                         "-o", d + "/remote.mesh")
        check(rc == EXIT_OK, "remote rc %d: %s" % (rc, err))
    finally:
        s.stop()
    rc, out, err = run(a.amesh, "adapt", "--local", "--case", "chi", "-o", d + "/local.mesh")
    check(rc == EXIT_OK, "local rc %d: %s" % (rc, err))
    check("adapted (local)" in out, "local summary: " + out[:200])
    check(open(d + "/remote.mesh", "rb").read() == open(d + "/local.mesh", "rb").read(),
          "remote and --local meshes differ")


def case_background_metric(a, d):
    mesh, V = write_grid(d, 10)
    write_sol(d + "/bg.sol", [(100.0, 0.0, 100.0)] * len(V), 3)  # h = 0.1
    s = Server(a.server_bin)
    try:
        rc, out, err = run(a.amesh, "adapt", "--server", s.target, "--mesh", mesh, "--metric",
                           d + "/bg.sol", "-o", d + "/out.meshb", "--json", "-q")
        check(rc == EXIT_OK, "rc %d: %s" % (rc, err))
        j = json.loads(out)
        check(80 < j["vertices"] < 250 and j["report"]["valid"]["ok"], "summary %s" % out[:400])
        check(os.path.getsize(d + "/out.meshb") > 1000, "no .meshb written")
        # A non-SPD tensor is refused by the server: exit 2, the message names the field.
        rows = [(100.0, 0.0, 100.0)] * len(V)
        rows[7] = (1.0, 2.0, 1.0)
        write_sol(d + "/bad.sol", rows, 3)
        rc, out, err = run(a.amesh, "adapt", "--server", s.target, "--mesh", mesh, "--metric",
                           d + "/bad.sol", "-q")
        check(rc == EXIT_INPUT, "bad tensor rc %d: %s" % (rc, err))
        check("INVALID_ARGUMENT" in err and "metric.m[21]" in err and "vertex 7" in err,
              "message: " + err)
    finally:
        s.stop()


def case_field_transfer(a, d):
    mesh, V = write_grid(d, 30)
    write_sol(d + "/u.sol", [(2 * x + 3 * y, math.tanh(20 * (y - 0.5 - 0.2 * x))) for x, y in V],
              1)
    with open(d + "/u.sol") as f:
        txt = f.read().replace("\n1 1\n", "\n2 1 1\n")  # two scalar fields per vertex
    with open(d + "/u.sol", "w") as f:
        f.write(txt)
    s = Server(a.server_bin)
    try:
        rc, out, err = run(a.amesh, "adapt", "--server", s.target, "--mesh", mesh, "--field",
                           d + "/u.sol", "--field-name", "sol1", "--complexity", "400",
                           "--field-hmin", "0.001", "--field-hmax", "0.2",
                           "--transfer-all", "-o", d + "/out.mesh", "--json", "-q")
        check(rc == EXIT_OK, "rc %d: %s" % (rc, err))
        j = json.loads(out)
        check(j["fields"] == ["sol0", "sol1"], "fields %s" % j["fields"])
        P = read_medit_vertices(d + "/out.mesh")
        n, nf, vals = read_sol_values(d + "/out.sol")
        check(n == len(P) and nf == 2, "out.sol: %d values x %d for %d vertices" % (n, nf, len(P)))
        worst = max(abs(vals[2 * k] - (2 * x + 3 * y)) for k, (x, y) in enumerate(P))
        check(worst < 1e-9, "linear field transferred with error %g" % worst)
        rc, _, err = run(a.amesh, "adapt", "--server", s.target, "--mesh", mesh, "--field",
                         d + "/u.sol", "--transfer", "nope", "-q")
        check(rc == EXIT_INPUT and "nope" in err, "unknown transfer rc %d: %s" % (rc, err))
    finally:
        s.stop()


def case_errors_and_exit_codes(a, d):
    rc, _, err = run(a.amesh, "adapt", "--server", "127.0.0.1:1", "--case", "chi", "--timeout",
                     "2", "-q")
    check(rc == EXIT_FAILURE and "UNAVAILABLE" in err, "unreachable rc %d: %s" % (rc, err))
    rc, _, err = run(a.amesh, "adapt", "--local", "-q")
    check(rc == EXIT_USAGE and "metric is needed" in err, "no metric rc %d: %s" % (rc, err))
    rc, _, err = run(a.amesh, "adapt", "--local", "--case", "chi", "-o", d + "/x.txt")
    check(rc == EXIT_USAGE, "bad extension rc %d: %s" % (rc, err))
    rc, _, err = run(a.amesh, "adapt", "--local", "--mesh", d + "/missing.mesh", "--case", "chi")
    check(rc == EXIT_INPUT and "missing.mesh" in err, "missing file rc %d: %s" % (rc, err))
    s = Server(a.server_bin)
    try:
        rc, _, err = run(a.amesh, "adapt", "--server", s.target, "--case", "no_such_case", "-q")
        check(rc == EXIT_INPUT and "header.metric.analytic" in err, "unknown case rc %d: %s"
              % (rc, err))
        # A deadline far shorter than the meshing: exit 4.
        rc, _, err = run(a.amesh, "adapt", "--server", s.target, "--case", "chi", "--scale", "64",
                         "--timeout", "0.2", "-q")
        check(rc == EXIT_CANCELLED and "DEADLINE_EXCEEDED" in err, "deadline rc %d: %s" % (rc, err))
        # SIGINT while meshing: exit 4, the server logs a cancellation.
        p = subprocess.Popen([a.amesh, "adapt", "--server", s.target, "--case", "chi", "--scale",
                              "64", "-q"], stderr=subprocess.PIPE, text=True)
        time.sleep(0.4)
        p.send_signal(signal.SIGINT)
        rc = p.wait(timeout=30)
        err = p.stderr.read()
        check(rc == EXIT_CANCELLED and "CANCELLED" in err, "interrupt rc %d: %s" % (rc, err))
        end = time.time() + 5
        while time.time() < end and not any('"outcome":"CANCELLED"' in l for l in s.log):
            time.sleep(0.05)
        check(any('"outcome":"CANCELLED"' in l for l in s.log), "no CANCELLED in the server log")
        # The server is still fine.
        rc, _, err = run(a.amesh, "adapt", "--server", s.target, "--case", "uniform", "-q")
        check(rc == EXIT_OK, "after cancel rc %d: %s" % (rc, err))
    finally:
        s.stop()


def case_token(a, d):
    with open(d + "/token", "w") as f:
        f.write("e2e-token\n")
    with open(d + "/wrong", "w") as f:
        f.write("nope\n")
    s = Server(a.server_bin, "--auth-token-file", d + "/token")
    try:
        rc, _, err = run(a.amesh, "adapt", "--server", s.target, "--case", "uniform", "-q")
        check(rc == EXIT_FAILURE and "UNAUTHENTICATED" in err, "no token rc %d: %s" % (rc, err))
        rc, _, err = run(a.amesh, "adapt", "--server", s.target, "--case", "uniform", "-q",
                         "--token-file", d + "/wrong")
        check(rc == EXIT_FAILURE and "UNAUTHENTICATED" in err, "wrong token rc %d" % rc)
        rc, _, err = run(a.amesh, "adapt", "--server", s.target, "--case", "uniform", "-q",
                         "--token-file", d + "/token")
        check(rc == EXIT_OK, "right token rc %d: %s" % (rc, err))
        env = dict(os.environ, AMESH_TOKEN_FILE=d + "/token", AMESH_SERVER=s.target)
        r = subprocess.run([a.amesh, "capabilities", "--json"], capture_output=True, text=True,
                           env=env, timeout=30)
        check(r.returncode == 0 and json.loads(r.stdout)["auth_required"] is True,
              "capabilities via env rc %d: %s" % (r.returncode, r.stderr))
    finally:
        s.stop()


def case_health_and_capabilities(a, d):
    s = Server(a.server_bin, "--max-concurrent", "3", "--queue", "5")
    try:
        rc, out, err = run(a.amesh, "health", "--server", s.target)
        check(rc == EXIT_OK and out.strip() == "SERVING", "health rc %d: %s %s" % (rc, out, err))
        rc, out, _ = run(a.amesh, "health", "--server", s.target, "--service",
                         "amesh.v1.MeshAdapter", "--json")
        check(rc == EXIT_OK and json.loads(out)["status"] == "SERVING", "health json " + out)
        rc, out, err = run(a.amesh, "capabilities", "--server", s.target, "--json")
        check(rc == EXIT_OK, "capabilities rc %d: %s" % (rc, err))
        c = json.loads(out)
        check("chi" in c["analytic_metrics"] and c["workers"] == 3 and c["queue"] == 5,
              "capabilities %s" % out)
        rc, out, _ = run(a.amesh, "capabilities", "--server", s.target)
        check(rc == EXIT_OK and "amesh.v1" in out, "capabilities text " + out)
    finally:
        s.stop()
    rc, out, err = run(a.amesh, "health", "--server", s.target, "--timeout", "1")
    check(rc == EXIT_FAILURE and "UNAVAILABLE" in err, "health after stop rc %d: %s" % (rc, err))
    rc, out, _ = run(a.amesh, "capabilities", "--local", "--json")
    check(rc == EXIT_OK and "chi" in json.loads(out)["analytic_metrics"], "local caps " + out)


CASES = {name[5:]: fn for name, fn in globals().items() if name.startswith("case_")}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--amesh", required=True)
    ap.add_argument("--server-bin", required=True)
    ap.add_argument("case", choices=sorted(CASES))
    a = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="amesh-cli-") as d:
        try:
            CASES[a.case](a, d)
        except Failure as e:
            print("FAIL %s: %s" % (a.case, e), file=sys.stderr)
            return 1
    print("ok " + a.case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
