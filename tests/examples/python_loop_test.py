#!/usr/bin/python3
"""The Python adaptation loop (client/examples/poisson_loop.py) end to end: a spawned amesh-server,
the example run against it for three adaptations (complexity 500 -> 1000 -> 2000 from a 10 x 10
grid), and its CSV: the L2 and H1 errors fall at every iteration and the vertex counts follow the
complexities. Then a check of the example's P1 solver on its own (exact for a linear solution).

  python_loop_test.py --server BIN --example poisson_loop.py --protoc P --plugin G --proto-dir D
Exit code 77 (skip) when python3-grpcio, python3-protobuf or python3-numpy is missing.
"""
import argparse
import csv
import importlib.util
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fixtures"))
import spawn_server  # noqa: E402

SKIP = 77


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    for a in ("--server", "--example", "--protoc", "--plugin", "--proto-dir"):
        ap.add_argument(a, required=True)
    a = ap.parse_args()
    try:
        import grpc  # noqa: F401
        import google.protobuf  # noqa: F401
        import numpy as np
    except ImportError as e:
        print("SKIP: %s (install python3-grpcio python3-protobuf python3-numpy)" % e)
        return SKIP

    # The solver alone: P1 reproduces a linear solution (f = 0) on a perturbed grid.
    spec = importlib.util.spec_from_file_location("poisson_loop", a.example)
    ex = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ex)

    class Linear:
        u = staticmethod(lambda x, y: 1 + 2 * x - 3 * y)
        f = staticmethod(lambda x, y: 0 * x)

        def subdivisions(self, p):
            return np.ones(len(p), dtype=int)

    xy, tri, _, _, _ = ex.structured_square(6)
    on_b = ex.boundary_vertices(tri, len(xy))
    if on_b.sum() != 24:
        fail("boundary vertices of a 6 x 6 grid: %d" % on_b.sum())
    xy[~on_b] += 0.02 * np.column_stack([np.sin(np.arange((~on_b).sum())),
                                         np.cos(np.arange((~on_b).sum()))])
    u = ex.solve_poisson(xy, tri, Linear())
    err = np.abs(u - Linear.u(xy[:, 0], xy[:, 1])).max()
    if err > 1e-9:
        fail("P1 is not exact for a linear solution: max error %g" % err)
    # The quadrature: ||u||_L2^2 = 1 - 2/k for the tanh layer (u_h = 0).
    xy, tri, _, _, _ = ex.structured_square(12)
    l2, _ = ex.error_norms(xy, tri, np.zeros(len(xy)), ex.TanhLayer())
    if abs(l2 * l2 - 0.98) > 2e-4:
        fail("||u||^2 = %.6f, expected 0.98" % (l2 * l2))

    srv, port, log = spawn_server.start(a.server)
    out = tempfile.mkdtemp(prefix="amesh-pyloop-")
    path = os.path.join(out, "py.csv")
    try:
        run = subprocess.run([sys.executable, a.example, "--server", "127.0.0.1:%d" % port,
                              "--iterations", "4", "--start-cells", "10", "--complexity", "500",
                              "--factor", "2", "--csv", path, "--protoc", a.protoc,
                              "--plugin", a.plugin, "--proto-dir", a.proto_dir],
                             capture_output=True, text=True, timeout=240)
        print(run.stdout)
        if run.returncode != 0:
            fail("the example exited %d: %s\nserver: %s" % (run.returncode, run.stderr,
                                                            "".join(log[-20:])))
        with open(path) as f:
            rows = list(csv.DictReader(f))
    finally:
        srv.terminate()
        srv.wait(20)
    if len(rows) != 4:
        fail("%d rows" % len(rows))
    if int(rows[0]["vertices"]) != 121:
        fail("start grid with %s vertices" % rows[0]["vertices"])
    for k in range(1, 4):
        r, p = rows[k], rows[k - 1]
        c = float(r["complexity"])
        if c != 500 * 2 ** (k - 1):
            fail("iteration %d: complexity %g" % (k, c))
        n = int(r["vertices"])
        if not 0.5 * c < n < 2 * c:
            fail("iteration %d: %d vertices for complexity %g" % (k, n, c))
        if not float(r["l2"]) < float(p["l2"]):
            fail("iteration %d: L2 error %s not below %s" % (k, r["l2"], p["l2"]))
        if not float(r["h1"]) < float(p["h1"]):
            fail("iteration %d: H1 error %s not below %s" % (k, r["h1"], p["h1"]))
    print("python loop: " + ", ".join("N %s L2 %.3e" % (r["vertices"], float(r["l2"]))
                                      for r in rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
