#!/usr/bin/python3
"""The adaptation loop of amesh_poisson_loop in Python: a solver in another language talking to
amesh-server through the .proto alone (stubs generated from proto/amesh/v1/mesh_adapter.proto
with protoc and grpc_python_plugin; python3-grpcio, python3-protobuf and python3-numpy).

P1 finite elements for -Δu = f on the unit square, u = tanh(k (y - 0.5 - 0.25 sin 2πx)) (k = 100)
on the boundary and as the reference. Each iteration: solve on the current mesh, print N, the L2
and H1 errors and the time; then send the mesh (vertices, triangles, boundary edges with refs,
corners) and u_h (a FieldChunk named "u") with MetricSource.from_field (L2 norm, the next
complexity, doubling) and read the adapted mesh from the answer's MeshChunk events.

  amesh-server --listen 127.0.0.1:50051 &
  client/examples/poisson_loop.py --server 127.0.0.1:50051 --iterations 6 --complexity 500

Options for the stub generation: --protoc (default: protoc on PATH), --plugin (default:
grpc_python_plugin on PATH), --proto-dir (default: ../../proto beside this script).
--csv FILE writes one row per iteration. Exit codes: 0 done, 1 a failure, 77 python3-grpcio or
python3-protobuf missing.
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

SKIP = 77
PI = math.pi


# ------------------------------------------------------------------------------------------------
# The manufactured problem.

class TanhLayer:
    def __init__(self, k=100.0, y0=0.5, a=0.25):
        self.k, self.y0, self.a = k, y0, a

    def level(self, x, y):
        return y - self.y0 - self.a * np.sin(2 * PI * x)

    def u(self, x, y):
        return np.tanh(self.k * self.level(x, y))

    def grad(self, x, y):
        t = np.tanh(self.k * self.level(x, y))
        g = self.k * (1 - t * t)
        return g * (-2 * PI * self.a * np.cos(2 * PI * x)), g

    def f(self, x, y):
        t = np.tanh(self.k * self.level(x, y))
        sech2 = 1 - t * t
        sx = -2 * PI * self.a * np.cos(2 * PI * x)
        sxx = 4 * PI * PI * self.a * np.sin(2 * PI * x)
        return 2 * self.k ** 2 * t * sech2 * (1 + sx * sx) - self.k * sech2 * sxx

    def subdivisions(self, p):
        """Sub-triangles per edge for the quadrature on each triangle (p: nt x 3 x 2), as in
        client/examples/poisson/fem.cc."""
        s = self.level(p[:, :, 0], p[:, :, 1])
        e = p[:, [1, 2, 0], :] - p
        lmax = np.sqrt((e ** 2).sum(axis=2)).max(axis=1)
        bulge = lmax ** 2 * 4 * PI * PI * abs(self.a) / 8
        smin, smax = s.min(axis=1) - bulge, s.max(axis=1) + bulge
        n = np.clip(np.ceil(self.k * (smax - smin) / 0.3), 1, 24).astype(int)
        n[(smin > 6 / self.k) | (smax < -6 / self.k)] = 1
        return n


# ------------------------------------------------------------------------------------------------
# Quadrature: Dunavant's 7-point degree-5 rule, composite on n x n sub-triangles.

_A1, _B1, _W1 = 0.059715871789770, 0.470142064105115, 0.132394152788506
_A2, _B2, _W2 = 0.797426985353087, 0.101286507323456, 0.125939180544827
DUNAVANT7 = np.array([[1 / 3, 1 / 3, 1 / 3, 0.225],
                      [_A1, _B1, _B1, _W1], [_B1, _A1, _B1, _W1], [_B1, _B1, _A1, _W1],
                      [_A2, _B2, _B2, _W2], [_B2, _A2, _B2, _W2], [_B2, _B2, _A2, _W2]])
_composite_cache = {}


def composite(n):
    """(lambda: q x 3, weights: q), weights summing to 1."""
    if n in _composite_cache:
        return _composite_cache[n]
    lam, w = [], []
    for i in range(n):
        for j in range(n - i):
            subs = [((i, j), (i + 1, j), (i, j + 1))]
            if i + j < n - 1:
                subs.append(((i + 1, j), (i + 1, j + 1), (i, j + 1)))
            for c in subs:
                c = np.array(c, dtype=float) / n  # (l1, l2) of the sub-triangle's corners
                l12 = DUNAVANT7[:, :3] @ c
                lam.append(np.column_stack([1 - l12.sum(axis=1), l12]))
                w.append(DUNAVANT7[:, 3] / (n * n))
    out = (np.vstack(lam), np.concatenate(w))
    _composite_cache[n] = out
    return out


# ------------------------------------------------------------------------------------------------
# P1 finite elements.

def geometry(xy, tri):
    p = xy[tri]  # nt x 3 x 2
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    det = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    # grad phi_i = perp(p_{i+1} - p_{i+2}) / det
    q1, q2 = p[:, [1, 2, 0]], p[:, [2, 0, 1]]
    grads = np.stack([(q1[:, :, 1] - q2[:, :, 1]) / det[:, None],
                      (q2[:, :, 0] - q1[:, :, 0]) / det[:, None]], axis=2)  # nt x 3 x 2
    return p, 0.5 * det, grads


def boundary_vertices(tri, nv):
    e = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    keys, counts = np.unique(e[:, 0].astype(np.int64) * nv + e[:, 1], return_counts=True)
    free = keys[counts == 1]
    on = np.zeros(nv, dtype=bool)
    on[free // nv] = True
    on[free % nv] = True
    return on


def integrate_by_groups(p, nsub, fn):
    """Calls fn(index array, lambda q x 3, weights q, points m x q x 2) for each group of triangles
    sharing a subdivision count."""
    for n in np.unique(nsub):
        idx = np.nonzero(nsub == n)[0]
        lam, w = composite(int(n))
        pts = np.matmul(lam[None, :, :], p[idx])  # m x q x 2
        fn(idx, lam, w, pts)


def cg(matvec, b, diag, tol=1e-11, maxiter=None):
    x = np.zeros_like(b)
    r = b.copy()
    z = r / diag
    d = z.copy()
    rz = r @ z
    bnorm = np.linalg.norm(b) or 1.0
    for _ in range(maxiter or 10 * len(b) + 100):
        q = matvec(d)
        alpha = rz / (d @ q)
        x += alpha * d
        r -= alpha * q
        if np.linalg.norm(r) <= tol * bnorm:
            return x
        z = r / diag
        rz_new = r @ z
        d = z + (rz_new / rz) * d
        rz = rz_new
    raise RuntimeError("CG did not converge")


def solve_poisson(xy, tri, prob):
    nv = len(xy)
    p, area, grads = geometry(xy, tri)
    if (area <= 0).any():
        raise RuntimeError("triangle %d is not counter-clockwise" % int(np.argmax(area <= 0)))
    on_b = boundary_vertices(tri, nv)
    dof = -np.ones(nv, dtype=np.int64)
    interior = np.nonzero(~on_b)[0]
    dof[interior] = np.arange(len(interior))
    u = np.zeros(nv)
    u[on_b] = prob.u(xy[on_b, 0], xy[on_b, 1])

    kloc = area[:, None, None] * np.einsum("tid,tjd->tij", grads, grads)  # nt x 3 x 3
    floc = np.zeros((len(tri), 3))

    def load(idx, lam, w, pts):
        fv = prob.f(pts[:, :, 0], pts[:, :, 1]) * w[None, :] * area[idx, None]
        floc[idx] = fv @ lam

    integrate_by_groups(p, prob.subdivisions(p), load)

    n = len(interior)
    rows = np.repeat(tri, 3, axis=1).ravel()  # (i, j) pairs: row = tri[t, i]
    cols = np.tile(tri, (1, 3)).ravel()
    vals = kloc.reshape(-1)
    b = np.zeros(n)
    np.add.at(b, dof[tri[~on_b[tri]]], floc[~on_b[tri]])
    # Dirichlet values to the right-hand side; keep the interior block.
    ri, ci = dof[rows], dof[cols]
    keep_row = ri >= 0
    to_rhs = keep_row & (ci < 0)
    np.add.at(b, ri[to_rhs], -vals[to_rhs] * u[cols[to_rhs]])
    inner = keep_row & (ci >= 0)
    ri, ci, vals = ri[inner], ci[inner], vals[inner]
    if n == 0:
        return u
    # Jacobi-preconditioned conjugate gradients on the COO entries (numpy only).
    diag = np.bincount(ri[ri == ci], weights=vals[ri == ci], minlength=n)
    x = cg(lambda v: np.bincount(ri, weights=vals * v[ci], minlength=n), b, diag)
    u[interior] = x
    return u


def error_norms(xy, tri, uh, prob):
    p, area, grads = geometry(xy, tri)
    gh = np.einsum("ti,tid->td", uh[tri], grads)
    acc = [0.0, 0.0]

    def err(idx, lam, w, pts):
        d = prob.u(pts[:, :, 0], pts[:, :, 1]) - uh[tri[idx]] @ lam.T
        gx, gy = prob.grad(pts[:, :, 0], pts[:, :, 1])
        ex, ey = gx - gh[idx, 0, None], gy - gh[idx, 1, None]
        acc[0] += float(((d * d) @ w) @ area[idx])
        acc[1] += float(((ex * ex + ey * ey) @ w) @ area[idx])

    integrate_by_groups(p, np.minimum(32, 2 * prob.subdivisions(p)), err)
    return math.sqrt(acc[0]), math.sqrt(acc[1])


def structured_square(n):
    """n x n cells of the unit square, each split along its lower-left diagonal; boundary edges
    with refs 1 (bottom), 2 (right), 3 (top), 4 (left); the four corners."""
    g = np.linspace(0.0, 1.0, n + 1)
    x, y = np.meshgrid(g, g)
    xy = np.column_stack([x.ravel(), y.ravel()])
    vid = lambda i, j: j * (n + 1) + i  # noqa: E731
    i, j = np.meshgrid(np.arange(n), np.arange(n))
    a, b, c, d = vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)
    tri = np.column_stack([np.stack([a, b, c], -1).reshape(-1, 3),
                           np.stack([a, c, d], -1).reshape(-1, 3)]).reshape(-1, 3)
    r = np.arange(n)
    edges = np.concatenate([
        np.column_stack([vid(r, 0), vid(r + 1, 0)]),
        np.column_stack([vid(n, r), vid(n, r + 1)]),
        np.column_stack([vid(n - r, n), vid(n - r - 1, n)]),
        np.column_stack([vid(0, n - r), vid(0, n - r - 1)])])
    refs = np.repeat([1, 2, 3, 4], n)
    corners = np.array([vid(0, 0), vid(n, 0), vid(n, n), vid(0, n)])
    return xy, tri.astype(np.int64), edges, refs, corners


# ------------------------------------------------------------------------------------------------
# The wire.

def generate_stubs(protoc, plugin, proto_dir):
    gen = tempfile.mkdtemp(prefix="amesh-py-loop-")
    subprocess.run([protoc, "-I", proto_dir, "--python_out", gen, "--grpc_python_out", gen,
                    "--plugin=protoc-gen-grpc_python=" + plugin, "amesh/v1/mesh_adapter.proto"],
                   check=True)
    sys.path.insert(0, gen)
    return gen


def adapt(stub, pb, mesh, u, complexity, args, k, chunk=32768):
    """One Adapt call: the mesh and u as the background and field, the adapted mesh back."""
    xy, tri, edges, refs, corners = mesh

    def requests():
        h = pb.AdaptHeader(num_vertices=len(xy), num_triangles=len(tri),
                           num_boundary_edges=len(edges), num_corners=len(corners),
                           field_names=["u"], request_id="py-poisson-loop-%d" % k)
        fm = h.metric.from_field
        fm.field, fm.norm, fm.complexity = "u", args.norm, complexity
        fm.hmin, fm.hmax = args.hmin, args.hmax
        h.options.gradation = args.gradation
        h.options.skip_report = True
        yield pb.AdaptRequest(header=h)
        flat = xy.ravel()
        for i in range(0, len(flat), 2 * chunk):
            yield pb.AdaptRequest(vertices=pb.VertexChunk(xy=flat[i:i + 2 * chunk].tolist()))
        flat = tri.ravel()
        for i in range(0, len(flat), 3 * chunk):
            yield pb.AdaptRequest(triangles=pb.TriangleChunk(
                vertices=flat[i:i + 3 * chunk].tolist()))
        flat = edges.ravel()
        for i in range(0, len(edges), chunk):
            yield pb.AdaptRequest(boundary_edges=pb.BoundaryEdgeChunk(
                vertices=flat[2 * i:2 * (i + chunk)].tolist(), refs=refs[i:i + chunk].tolist()))
        yield pb.AdaptRequest(corners=pb.CornerChunk(vertices=corners.tolist()))
        for i in range(0, len(u), chunk):
            yield pb.AdaptRequest(field=pb.FieldChunk(name="u", values=u[i:i + chunk].tolist()))

    out_xy, out_tri, out_edges, out_refs, out_corners = [], [], [], [], []
    result = None
    for ev in stub.Adapt(requests(), timeout=args.timeout):
        kind = ev.WhichOneof("event")
        if kind == "result":
            result = ev.result
        elif kind == "mesh":
            out_xy.extend(ev.mesh.xy)
            out_tri.extend(ev.mesh.triangles)
            out_edges.extend(ev.mesh.boundary_edges)
            out_refs.extend(ev.mesh.boundary_edge_refs)
            out_corners.extend(ev.mesh.corners)
    if result is None:
        raise RuntimeError("no AdaptResult in the answer")
    new = (np.array(out_xy).reshape(-1, 2), np.array(out_tri, dtype=np.int64).reshape(-1, 3),
           np.array(out_edges, dtype=np.int64).reshape(-1, 2), np.array(out_refs, dtype=np.int64),
           np.array(out_corners, dtype=np.int64))
    if len(new[0]) != result.num_vertices or len(new[1]) != result.num_triangles:
        raise RuntimeError("the answer does not match its AdaptResult counts")
    if len(new[3]) == 0:  # refs absent: keep one per edge for the next upload
        new = new[:3] + (np.zeros(len(new[2]), dtype=np.int64),) + new[4:]
    return new


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--server", default="localhost:50051")
    ap.add_argument("--iterations", type=int, default=6)
    ap.add_argument("--complexity", type=float, default=500.0)
    ap.add_argument("--factor", type=float, default=2.0)
    ap.add_argument("--start-cells", type=int, default=10)
    ap.add_argument("--norm", type=float, default=2.0)
    ap.add_argument("--gradation", type=float, default=1.5)
    ap.add_argument("--hmin", type=float, default=1e-5)
    ap.add_argument("--hmax", type=float, default=0.3)
    ap.add_argument("--sharpness", type=float, default=100.0)
    ap.add_argument("--timeout", type=float, default=300.0, help="per Adapt call, seconds")
    ap.add_argument("--csv")
    ap.add_argument("--protoc", default=shutil.which("protoc") or "protoc")
    ap.add_argument("--plugin", default=shutil.which("grpc_python_plugin") or "grpc_python_plugin")
    ap.add_argument("--proto-dir", default=os.path.normpath(os.path.join(here, "..", "..", "proto")))
    args = ap.parse_args()
    try:
        import grpc  # noqa: F401
        import google.protobuf  # noqa: F401
    except ImportError as e:
        print("SKIP: %s (install python3-grpcio python3-protobuf)" % e)
        return SKIP

    gen = generate_stubs(args.protoc, args.plugin, args.proto_dir)
    import grpc
    from amesh.v1 import mesh_adapter_pb2 as pb
    from amesh.v1 import mesh_adapter_pb2_grpc as pb_grpc

    prob = TanhLayer(args.sharpness)
    stub = pb_grpc.MeshAdapterStub(grpc.insecure_channel(
        args.server, options=[("grpc.max_receive_message_length", 64 * 1024 * 1024)]))
    mesh = structured_square(args.start_cells)
    rows = []
    print("%3s %8s %9s %12s %12s %8s %8s" % ("it", "N", "C", "L2 error", "H1 error", "solve s",
                                             "adapt s"))
    adapt_s, complexity = 0.0, 0.0
    try:
        for k in range(args.iterations):
            t0 = time.time()
            u = solve_poisson(mesh[0], mesh[1], prob)
            l2, h1 = error_norms(mesh[0], mesh[1], u, prob)
            solve_s = time.time() - t0
            rows.append((k, len(mesh[0]), len(mesh[1]), complexity, l2, h1, solve_s, adapt_s))
            print("%3d %8d %9.0f %12.4e %12.4e %8.3f %8.3f" % (k, len(mesh[0]), complexity, l2,
                                                             h1, solve_s, adapt_s), flush=True)
            if k + 1 == args.iterations:
                break
            complexity = args.complexity * args.factor ** k
            t1 = time.time()
            mesh = adapt(stub, pb, mesh, u, complexity, args, k)
            adapt_s = time.time() - t1
    except grpc.RpcError as e:
        print("FAIL: Adapt: %s: %s" % (e.code().name, e.details()), file=sys.stderr)
        return 1
    except RuntimeError as e:
        print("FAIL: %s" % e, file=sys.stderr)
        return 1
    finally:
        shutil.rmtree(gen, ignore_errors=True)
    if args.csv:
        with open(args.csv, "w") as f:
            f.write("kind,iteration,vertices,triangles,complexity,l2,h1,solve_seconds,"
                    "adapt_seconds\n")
            for r in rows:
                f.write("adapted,%d,%d,%d,%.10g,%.10g,%.10g,%.10g,%.10g\n" % r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
