#!/usr/bin/python3
"""Soak bench: many Adapt calls against one spawned amesh-server, its resident memory sampled
from /proc/<pid>/status; prints the RSS slope (MB per 1,000 calls) over the calls after a
warm-up. A benchmark, not a test (docs/benchmarks.md, "Soak").

  cmake --preset release && cmake --build --preset release --target amesh-server
  /usr/bin/python3 tests/bench/soak.py --server build/release/server/amesh-server [--calls 1000]

The calls cycle through an adaptation of the unit square (uniform metric), one of an L-shaped
domain with a per-vertex metric on sent triangles, a request refused with INVALID_ARGUMENT (a NaN
coordinate) and a call the client cancels after its first event, so that every path that
allocates per call is exercised. Stubs are generated at start-up with Debian's protoc and
grpc_python_plugin (python3-grpcio, python3-protobuf).
"""
import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tests", "fixtures"))
import spawn_server  # noqa: E402


def rss_mb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def slope(xs, ys):
    """Least-squares slope of ys against xs."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True, help="amesh-server binary (Release)")
    ap.add_argument("--calls", type=int, default=1000)
    ap.add_argument("--warmup", type=int, default=100, help="calls before the slope is fitted")
    ap.add_argument("--sample-every", type=int, default=25)
    ap.add_argument("--protoc", default="/usr/bin/protoc")
    ap.add_argument("--plugin", default="/usr/bin/grpc_python_plugin")
    a = ap.parse_args()

    gen = tempfile.mkdtemp(prefix="amesh-soak-")
    protos = ["amesh/v1/mesh_adapter.proto", "google/rpc/status.proto",
              "google/rpc/error_details.proto"]
    subprocess.run([a.protoc, "-I", os.path.join(ROOT, "proto"), "--python_out", gen,
                    "--grpc_python_out", gen, "--plugin=protoc-gen-grpc_python=" + a.plugin] +
                   protos, check=True)
    sys.path.insert(0, gen)
    import grpc
    from amesh.v1 import mesh_adapter_pb2 as pb
    from amesh.v1 import mesh_adapter_pb2_grpc as pb_grpc

    def square(bad=False):
        h = pb.AdaptHeader(num_vertices=4, num_boundary_edges=4, num_corners=4)
        h.metric.analytic.name = "uniform"
        h.metric.analytic.params["h"] = 0.05
        yield pb.AdaptRequest(header=h)
        yield pb.AdaptRequest(vertices=pb.VertexChunk(
            xy=[0, 0, 1, 0, float("nan") if bad else 1, 1, 0, 1]))
        yield pb.AdaptRequest(boundary_edges=pb.BoundaryEdgeChunk(
            vertices=[0, 1, 1, 2, 2, 3, 3, 0], refs=[1, 2, 3, 4]))
        yield pb.AdaptRequest(corners=pb.CornerChunk(vertices=[0, 1, 2, 3]))

    def l_shape():
        xy = [0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2, 1, 0.5, 0.5, 1]
        tri = [0, 1, 6, 1, 2, 6, 2, 3, 6, 3, 4, 7, 4, 5, 7, 5, 0, 7, 0, 6, 7, 6, 3, 7]
        h = pb.AdaptHeader(num_vertices=8, num_triangles=8)
        h.metric.per_vertex.SetInParent()
        yield pb.AdaptRequest(header=h)
        yield pb.AdaptRequest(vertices=pb.VertexChunk(xy=xy))
        yield pb.AdaptRequest(triangles=pb.TriangleChunk(vertices=tri))
        m = []
        for v in range(8):
            hx, hy = 0.02 + 0.01 * (v % 3), 0.08
            m += [1 / hx ** 2, 0, 1 / hy ** 2]
        yield pb.AdaptRequest(metric=pb.MetricChunk(m=m))

    srv, port, log = spawn_server.start(a.server)
    outcomes = {}
    try:
        channel = grpc.insecure_channel("127.0.0.1:%d" % port)
        stub = pb_grpc.MeshAdapterStub(channel)
        xs, ys = [], []
        t0 = time.time()
        for i in range(a.calls):
            kind = ("square", "l_shape", "invalid", "cancelled")[i % 4]
            try:
                if kind == "square":
                    call = stub.Adapt(square(), timeout=60)
                elif kind == "l_shape":
                    call = stub.Adapt(l_shape(), timeout=60)
                elif kind == "invalid":
                    call = stub.Adapt(square(bad=True), timeout=60)
                else:
                    call = stub.Adapt(l_shape(), timeout=60)
                    next(call)
                    call.cancel()
                for _ in call:
                    pass
                code = "OK"
            except grpc.RpcError as e:
                code = e.code().name
            outcomes[(kind, code)] = outcomes.get((kind, code), 0) + 1
            if (i + 1) % a.sample_every == 0:
                xs.append(i + 1)
                ys.append(rss_mb(srv.pid))
        wall = time.time() - t0
        channel.close()
    finally:
        srv.send_signal(signal.SIGTERM)
        srv.wait(30)

    fit = [(x, y) for x, y in zip(xs, ys) if x > a.warmup]
    per_1000 = 1000.0 * slope([x for x, _ in fit], [y for _, y in fit]) if len(fit) > 1 else 0.0
    print("calls: %d in %.1f s (%.1f calls/s)" % (a.calls, wall, a.calls / wall))
    print("outcomes: " + ", ".join("%s %s: %d" % (k, c, n) for (k, c), n in sorted(outcomes.items())))
    print("server RSS: %.1f MB after %d calls, %.1f MB after %d, peak sample %.1f MB" %
          (ys[0], xs[0], ys[-1], xs[-1], max(ys)))
    print("RSS slope after call %d: %+.2f MB per 1,000 calls" % (a.warmup, per_1000))
    bad = [k for k, c in outcomes if (k in ("square", "l_shape") and c != "OK") or
           (k == "invalid" and c != "INVALID_ARGUMENT")]
    if bad:
        print("FAIL: unexpected outcomes for " + ", ".join(sorted(set(bad))), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
