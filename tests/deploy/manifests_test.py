#!/usr/bin/env python3
"""Offline checks of the deployment files (deploy/compose.yaml, deploy/k8s, deploy/Dockerfile).

  manifests_test.py --repo REPO --server path/to/amesh-server

1. yamllint (tests/deploy/yamllint.yaml) over deploy/compose.yaml and deploy/k8s.
2. Every AMESH_* variable the files set is a flag variable of amesh-server (its --help).
3. kubectl kustomize of deploy/k8s and deploy/k8s/overlays/tls; `kubectl label --local`
   parses every object with kubectl's own types; `kubectl create --dry-run=client -f -` when
   an API server answers (kubectl needs one for discovery even in client dry-run).
4. The rendered objects agree with each other and with the image: probes on the gRPC port and
   the health service, grace periods longer than the server's drain, selectors matching the pod
   labels, the HPA and the PDB on the Deployment, the ConfigMap reference (hash suffix), the
   non-root user of the Dockerfile, TLS mount paths.
Exit 0: passed; 1: a check failed; 77: skipped (yamllint or kubectl missing: says which).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

try:
    import yaml
except ImportError:  # python3-yaml comes with yamllint
    print("SKIP: python3-yaml is not installed (apt-get install yamllint)")
    sys.exit(77)

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print(f"FAIL: {what}")
    return cond


def run(cmd, stdin=None, timeout=60):
    p = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def by_kind(objs):
    out = {}
    for o in objs:
        if o:
            out.setdefault(o["kind"], []).append(o)
    return out


def selects(selector, labels):
    return bool(selector) and all(labels.get(k) == v for k, v in selector.items())


def env_names_of_server(server):
    code, out, err = run([server, "--help"])
    if code != 0:
        return None
    return set(re.findall(r"AMESH_[A-Z_]+", out + err))


def check_rendered(objs, flags, name, tls):
    k = by_kind(objs)
    check(sorted(k) == ["ConfigMap", "Deployment", "HorizontalPodAutoscaler",
                        "PodDisruptionBudget", "Service"], f"{name}: kinds {sorted(k)}")
    if not check(len(k.get("Deployment", [])) == 1 and len(k.get("ConfigMap", [])) == 1,
                 f"{name}: one Deployment and one ConfigMap"):
        return
    dep, cm = k["Deployment"][0], k["ConfigMap"][0]
    pod = dep["spec"]["template"]
    labels = pod["metadata"]["labels"]
    check(selects(dep["spec"]["selector"]["matchLabels"], labels),
          f"{name}: Deployment selector matches its pod labels")
    spec = pod["spec"]
    (c,) = spec["containers"]
    cfg = cm["data"]
    for key in cfg:
        check(key in flags, f"{name}: ConfigMap key {key} is an amesh-server variable")
    # The ConfigMap's generated name (with its hash) is the one the pod reads.
    refs = [e["configMapRef"]["name"] for e in c.get("envFrom", []) if "configMapRef" in e]
    check(refs == [cm["metadata"]["name"]], f"{name}: envFrom {refs} = {cm['metadata']['name']}")
    ports = {p["name"]: p["containerPort"] for p in c["ports"]}
    listen_port = int(cfg["AMESH_LISTEN"].rsplit(":", 1)[1])
    metrics_port = int(cfg["AMESH_METRICS_LISTEN"].rsplit(":", 1)[1])
    check(ports.get("grpc") == listen_port, f"{name}: container port grpc = AMESH_LISTEN's")
    check(ports.get("metrics") == metrics_port, f"{name}: container port metrics")
    grace = float(cfg["AMESH_GRACE_SECONDS"])
    pre_stop = c.get("lifecycle", {}).get("preStop", {}).get("exec", {}).get("command", [])
    pre_stop_s = float(pre_stop[1]) if pre_stop[:1] == ["sleep"] else 0.0
    check(spec["terminationGracePeriodSeconds"] > grace + pre_stop_s,
          f"{name}: terminationGracePeriodSeconds {spec['terminationGracePeriodSeconds']} > "
          f"drain {grace} + preStop {pre_stop_s}")
    live, ready = c["livenessProbe"], c["readinessProbe"]
    check(live["periodSeconds"] * live["failureThreshold"] > grace,
          f"{name}: liveness does not fail during a drain ({live['periodSeconds']} s x "
          f"{live['failureThreshold']} > {grace} s)")
    check(ready["failureThreshold"] * ready["periodSeconds"] <= 10,
          f"{name}: readiness drops a draining pod within 10 s")
    if not tls:
        for probe, service in ((live, None), (ready, "amesh.v1.MeshAdapter"),
                               (c["startupProbe"], None)):
            g = probe.get("grpc", {})
            check(g.get("port") == listen_port and g.get("service") == service,
                  f"{name}: native gRPC probe on {listen_port} service {service!r}: {g}")
    else:
        env = {e["name"]: e.get("value") for e in c.get("env", [])}
        mounts = {m["name"]: m["mountPath"] for m in c.get("volumeMounts", [])}
        vols = {v["name"]: v for v in spec.get("volumes", [])}
        tls_vol = [n for n, v in vols.items() if v.get("secret", {}).get("secretName") == "amesh-tls"]
        check(len(tls_vol) == 1 and tls_vol[0] in mounts, f"{name}: Secret amesh-tls mounted")
        if tls_vol and tls_vol[0] in mounts:
            mount = mounts[tls_vol[0]]
            for var in ("AMESH_TLS_CERT", "AMESH_TLS_KEY"):
                check(var in flags and (env.get(var) or "").startswith(mount + "/"),
                      f"{name}: {var} inside the TLS mount")
            for probe in (live, ready, c["startupProbe"]):
                cmd = probe.get("exec", {}).get("command", [])
                check("grpc" not in probe and cmd[:2] == ["amesh", "health"],
                      f"{name}: TLS probes are `amesh health` (gRPC probes cannot do TLS)")
                check("--tls-ca" in cmd and cmd[cmd.index("--tls-ca") + 1].startswith(mount),
                      f"{name}: TLS probe trusts the mounted CA")
    sc = spec.get("securityContext", {})
    check(sc.get("runAsNonRoot") is True and sc.get("runAsUser") == 10001,
          f"{name}: pod runs as the image's non-root user 10001")
    check(c["securityContext"].get("readOnlyRootFilesystem") is True,
          f"{name}: read-only root filesystem")
    check("cpu" in c["resources"]["requests"] and "memory" in c["resources"]["limits"],
          f"{name}: CPU request (for the HPA) and memory limit")

    (svc,) = k["Service"]
    check(svc["spec"].get("clusterIP") == "None", f"{name}: the Service is headless")
    check(selects(svc["spec"]["selector"], labels), f"{name}: Service selects the pods")
    check({p["targetPort"] for p in svc["spec"]["ports"]} <= set(ports),
          f"{name}: Service target ports are named container ports")
    (hpa,) = k["HorizontalPodAutoscaler"]
    ref = hpa["spec"]["scaleTargetRef"]
    check(ref["kind"] == "Deployment" and ref["name"] == dep["metadata"]["name"],
          f"{name}: the HPA scales the Deployment")
    cpu = [m for m in hpa["spec"]["metrics"] if m["resource"]["name"] == "cpu"]
    check(len(cpu) == 1, f"{name}: the HPA scales on CPU")
    check(hpa["spec"]["minReplicas"] <= dep["spec"]["replicas"] <= hpa["spec"]["maxReplicas"],
          f"{name}: replicas within the HPA range")
    (pdb,) = k["PodDisruptionBudget"]
    check(selects(pdb["spec"]["selector"]["matchLabels"], labels), f"{name}: PDB selects the pods")
    check(pdb["spec"].get("maxUnavailable", 99) < hpa["spec"]["minReplicas"],
          f"{name}: the PDB always leaves a replica")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo", required=True)
    ap.add_argument("--server", required=True, help="the amesh-server binary (its --help)")
    a = ap.parse_args()
    deploy = os.path.join(a.repo, "deploy")
    k8s = os.path.join(deploy, "k8s")
    skipped = []

    flags = env_names_of_server(a.server)
    if not check(flags and "AMESH_LISTEN" in flags, "amesh-server --help lists AMESH_* variables"):
        return 1

    # 1. yamllint.
    yamllint = shutil.which("yamllint")
    if yamllint:
        code, out, err = run([yamllint, "-s", "-c",
                              os.path.join(os.path.dirname(__file__), "yamllint.yaml"),
                              os.path.join(deploy, "compose.yaml"), k8s])
        check(code == 0, f"yamllint:\n{out}{err}")
    else:
        skipped.append("yamllint not found (apt-get install yamllint)")

    # 2. The image and compose.
    dockerfile = open(os.path.join(deploy, "Dockerfile")).read()
    check(re.search(r"^USER 10001:10001$", dockerfile, re.M), "Dockerfile: USER 10001:10001")
    check(re.search(r'^ENTRYPOINT \["amesh-server"\]$', dockerfile, re.M),
          "Dockerfile: amesh-server is the entry point")
    for arg in ("BUILD_BASE", "RUNTIME_BASE"):
        check(re.search(rf"^ARG {arg}=debian:bookworm", dockerfile, re.M),
              f"Dockerfile: base image build argument {arg}")
    check(len(re.findall(r"^FROM ", dockerfile, re.M)) == 2, "Dockerfile: two stages")
    for var in re.findall(r"\b(AMESH_[A-Z_]+)=", dockerfile):
        check(var in flags, f"Dockerfile: {var} is an amesh-server variable")
    compose = yaml.safe_load(open(os.path.join(deploy, "compose.yaml")))
    svcs = compose["services"]
    check({"server", "server-2", "adapt"} <= set(svcs), "compose: server, server-2, adapt")
    for n in ("server", "server-2"):
        env = svcs[n].get("environment", {})
        for var in env:
            check(var in flags, f"compose {n}: {var} is an amesh-server variable")
        gp = int(str(svcs[n]["stop_grace_period"]).rstrip("s"))
        check(gp > float(env["AMESH_GRACE_SECONDS"]), f"compose {n}: stop_grace_period > drain")
        check("amesh" in svcs[n]["networks"]["mesh"]["aliases"], f"compose {n}: alias amesh")
    job = svcs["adapt"]
    check(job["entrypoint"] == ["amesh"] and job["command"][0] == "adapt" and
          "dns:///amesh:50051" in job["command"], "compose adapt: the CLI against the alias")
    check(job["depends_on"]["server"]["condition"] == "service_healthy",
          "compose adapt: waits for a healthy server")
    # `docker compose` (the plugin) or Debian's docker-compose; `config` needs no engine.
    for tool in (["docker", "compose"], ["docker-compose"]):
        if shutil.which(tool[0]) and (tool[0] == "docker-compose" or
                                      run(tool + ["version"])[0] == 0):
            code, out, err = run(tool + ["-f", os.path.join(deploy, "compose.yaml"),
                                         "--profile", "replicas", "--profile", "job", "config",
                                         "-q"])
            check(code == 0, f"{' '.join(tool)} config: {err}")
            break
    else:
        skipped.append("docker compose config (no compose tool)")

    # 3./4. Kubernetes.
    kubectl = shutil.which("kubectl")
    if not kubectl:
        skipped.append("kubectl not found: kustomize rendering and dry-run not checked")
    else:
        reachable = run([kubectl, "version", "--request-timeout=3s"], timeout=20)[0] == 0
        for path, tls in ((k8s, False), (os.path.join(k8s, "overlays", "tls"), True)):
            name = os.path.relpath(path, a.repo)
            code, rendered, err = run([kubectl, "kustomize", path])
            if not check(code == 0, f"kubectl kustomize {name}: {err}"):
                continue
            objs = [o for o in yaml.safe_load_all(rendered) if o]
            code, out, err = run([kubectl, "label", "--local", "-f", "-", "-o", "name",
                                  "amesh.test/checked=yes"], stdin=rendered)
            check(code == 0 and len(out.split()) == len(objs),
                  f"kubectl parses every object of {name}: {out}{err}")
            if reachable:
                code, out, err = run([kubectl, "create", "--dry-run=client", "-f", "-"],
                                     stdin=rendered)
                check(code == 0, f"kubectl create --dry-run=client {name}: {err}")
            check_rendered(objs, flags, name, tls)
        if not reachable:
            skipped.append("kubectl create --dry-run=client: no API server answers (kubectl "
                           "needs one for discovery; kustomize + local parse were checked)")

    for s in skipped:
        print(f"note: {s}")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    if not kubectl or not yamllint:
        print("SKIP: " + "; ".join(skipped))
        return 77
    print("manifests OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
