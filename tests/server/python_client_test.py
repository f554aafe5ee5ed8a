#!/usr/bin/python3
"""A Python client of amesh.v1, generated from the .proto at test time with Debian's protoc and
grpc_python_plugin, run against a spawned amesh-server: an adaptation with its quality report,
an INVALID_ARGUMENT with google.rpc.BadRequest details, GetCapabilities, server reflection,
then SIGTERM -> exit 0.

  python_client_test.py --server BIN --protoc PROTOC --plugin GRPC_PYTHON_PLUGIN --proto-dir DIR
Exit code 77 (skip) when python3-grpcio or python3-protobuf is missing.
"""
import argparse
import math
import os
import signal
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fixtures"))
import spawn_server  # noqa: E402

SKIP = 77


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def no_reflection(binary):
    """--no-reflection: the reflection service answers UNIMPLEMENTED, health still serves."""
    import grpc
    srv, port, log = spawn_server.start(binary, "--no-reflection")
    try:
        channel = grpc.insecure_channel("127.0.0.1:%d" % port)
        reflect = channel.stream_stream(
            "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo")
        try:
            next(iter(reflect(iter([b"\x3a\x00"]), timeout=10)))
            fail("--no-reflection: reflection still answers")
        except grpc.RpcError as e:
            if e.code() != grpc.StatusCode.UNIMPLEMENTED:
                fail("--no-reflection: expected UNIMPLEMENTED, got %s" % e.code())
        health = channel.unary_unary("/grpc.health.v1.Health/Check")
        if health(b"", timeout=10) != b"\x08\x01":  # HealthCheckResponse{status: SERVING}
            fail("--no-reflection: health does not answer SERVING")
        channel.close()
        print("--no-reflection: reflection UNIMPLEMENTED, health SERVING")
    finally:
        srv.send_signal(signal.SIGTERM)
        srv.wait(20)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True)
    ap.add_argument("--protoc", required=True)
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--proto-dir", required=True)
    a = ap.parse_args()
    try:
        import grpc  # noqa: F401
        import google.protobuf  # noqa: F401
    except ImportError as e:
        print("SKIP: %s (install python3-grpcio python3-protobuf)" % e)
        return SKIP

    gen = tempfile.mkdtemp(prefix="amesh-py-")
    protos = ["amesh/v1/mesh_adapter.proto", "google/rpc/status.proto",
              "google/rpc/error_details.proto", "grpc/reflection/v1alpha/reflection.proto"]
    subprocess.run([a.protoc, "-I", a.proto_dir, "--python_out", gen, "--grpc_python_out", gen,
                    "--plugin=protoc-gen-grpc_python=" + a.plugin] + protos, check=True)
    sys.path.insert(0, gen)
    import grpc
    from amesh.v1 import mesh_adapter_pb2 as pb
    from amesh.v1 import mesh_adapter_pb2_grpc as pb_grpc
    from google.rpc import error_details_pb2, status_pb2

    srv, port, log = spawn_server.start(a.server)

    try:
        channel = grpc.insecure_channel("127.0.0.1:%d" % port)
        stub = pb_grpc.MeshAdapterStub(channel)

        def square(xy=(0, 0, 1, 0, 1, 1, 0, 1)):
            h = pb.AdaptHeader(num_vertices=4, num_boundary_edges=4, num_corners=4)
            h.metric.analytic.name = "uniform"
            h.metric.analytic.params["h"] = 0.1
            h.request_id = "python-1"
            yield pb.AdaptRequest(header=h)
            yield pb.AdaptRequest(vertices=pb.VertexChunk(xy=list(xy)))
            yield pb.AdaptRequest(boundary_edges=pb.BoundaryEdgeChunk(
                vertices=[0, 1, 1, 2, 2, 3, 3, 0], refs=[1, 2, 3, 4]))
            yield pb.AdaptRequest(corners=pb.CornerChunk(vertices=[0, 1, 2, 3]))

        xy, tri, report, result, progress = [], [], None, None, 0
        for ev in stub.Adapt(square(), timeout=60):
            kind = ev.WhichOneof("event")
            if kind == "progress":
                progress += 1
            elif kind == "result":
                result = ev.result
            elif kind == "mesh":
                xy.extend(ev.mesh.xy)
                tri.extend(ev.mesh.triangles)
            elif kind == "report":
                report = ev.report
        if result is None or report is None:
            fail("no result header or no report")
        if result.request_id != "python-1":
            fail("request id not echoed: %r" % result.request_id)
        nv = len(xy) // 2
        if nv != result.num_vertices or nv != report.vertices:
            fail("vertex counts disagree: %d / %d / %d" % (nv, result.num_vertices,
                                                          report.vertices))
        if not 80 < nv < 250:
            fail("unexpected vertex count %d for h = 0.1 on the unit square" % nv)
        if len(tri) != 3 * result.num_triangles or max(tri) >= nv:
            fail("bad triangles")
        if not report.validity.ok:
            fail("invalid mesh: " + report.validity.first_problem)
        if len(report.angles.hist10) != 18 or sum(report.angles.hist10) != 3 * len(tri) // 3:
            fail("angle histogram: %s" % list(report.angles.hist10))
        if not 0.5 < report.edge_length.mean < 2.0:
            fail("mean metric edge length %g" % report.edge_length.mean)
        if progress < 1:
            fail("no progress events")
        print("adapted: %d vertices, %d triangles, mean l_M %.3f, %.1f%% angles > 120"
              % (nv, result.num_triangles, report.edge_length.mean, report.angles.pct_gt120))

        # A NaN coordinate: INVALID_ARGUMENT naming the field, with BadRequest details.
        try:
            for _ in stub.Adapt(square(xy=(0, 0, 1, 0, float("nan"), 1, 0, 1)), timeout=30):
                pass
            fail("a NaN coordinate was accepted")
        except grpc.RpcError as e:
            if e.code() != grpc.StatusCode.INVALID_ARGUMENT:
                fail("expected INVALID_ARGUMENT, got %s" % e.code())
            if "vertices.xy[4]" not in e.details():
                fail("the message does not name the field: " + e.details())
            raw = dict(e.trailing_metadata() or ()).get("grpc-status-details-bin")
            if raw is None:
                fail("no grpc-status-details-bin trailer")
            st = status_pb2.Status.FromString(raw)
            br = error_details_pb2.BadRequest()
            if not st.details or not st.details[0].Unpack(br):
                fail("no BadRequest in the details")
            if br.field_violations[0].field != "vertices.xy[4]":
                fail("BadRequest field %r" % br.field_violations[0].field)
            print("rejected: " + e.details())

        caps = stub.GetCapabilities(pb.GetCapabilitiesRequest(), timeout=10)
        if "chi" not in caps.analytic_metrics or caps.api_version != "amesh.v1":
            fail("capabilities: %s" % caps)

        # Server reflection (grpc.reflection.v1alpha): ListServices, with hand-encoded bytes
        # (ServerReflectionRequest.list_services = field 7, an empty string).
        reflect = channel.stream_stream(
            "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo")
        answer = next(iter(reflect(iter([b"\x3a\x00"]), timeout=10)))
        for name in (b"amesh.v1.MeshAdapter", b"grpc.health.v1.Health"):
            if name not in answer:
                fail("reflection does not list %s: %r" % (name.decode(), answer))
        print("reflection lists amesh.v1.MeshAdapter and grpc.health.v1.Health")

        # What a reflection client (grpcurl, grpc_reflection's ProtoReflectionDescriptorDatabase)
        # does next: the file of a symbol with its dependencies, rebuilt into a descriptor pool.
        import importlib.util
        from google.protobuf import descriptor_pb2, descriptor_pool
        # Loaded by path: the package name "grpc" is grpcio's.
        spec = importlib.util.spec_from_file_location(
            "amesh_reflection_pb2", os.path.join(gen, "grpc/reflection/v1alpha/reflection_pb2.py"))
        rpb = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(rpb)
        info = channel.stream_stream(
            "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
            request_serializer=rpb.ServerReflectionRequest.SerializeToString,
            response_deserializer=rpb.ServerReflectionResponse.FromString)
        reqs = [rpb.ServerReflectionRequest(file_containing_symbol="amesh.v1.MeshAdapter"),
                rpb.ServerReflectionRequest(file_containing_symbol="no.such.Symbol")]
        answers = list(info(iter(reqs), timeout=10))
        if len(answers) != 2:
            fail("reflection: %d answers to 2 requests" % len(answers))
        pool = descriptor_pool.DescriptorPool()
        protos_by_name = {}
        for raw in answers[0].file_descriptor_response.file_descriptor_proto:
            fdp = descriptor_pb2.FileDescriptorProto.FromString(raw)
            protos_by_name[fdp.name] = fdp

        def add(name):
            fdp = protos_by_name.pop(name, None)
            if fdp is None:
                return
            for dep in fdp.dependency:
                add(dep)
            pool.Add(fdp)
        for name in list(protos_by_name):
            add(name)
        svc = pool.FindServiceByName("amesh.v1.MeshAdapter")
        if "Adapt" not in [m.name for m in svc.methods]:
            fail("reflection: the rebuilt service has no Adapt")
        if answers[1].error_response.error_code != 5:  # NOT_FOUND
            fail("reflection: unknown symbol answered %s" % answers[1])
        print("reflection descriptors rebuild amesh.v1.MeshAdapter (%d methods)" % len(svc.methods))
        channel.close()
        no_reflection(a.server)
    finally:
        srv.send_signal(signal.SIGTERM)
        try:
            rc = srv.wait(timeout=20)
        except subprocess.TimeoutExpired:
            srv.kill()
            fail("the server did not stop on SIGTERM")
    if rc != 0:
        fail("the server exited with %d:\n%s" % (rc, "".join(log)))
    print("server stopped cleanly")
    return 0


if __name__ == "__main__":
    sys.exit(main())
