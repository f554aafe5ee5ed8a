# TLS for amesh-server: mounts the Secret "amesh-tls" (tls.crt, tls.key and ca.crt, as
# cert-manager writes them, or `kubectl create secret generic amesh-tls --from-file=...`) and
# points the server at it. Kubernetes' native gRPC probes cannot speak TLS, so the probes become
# `amesh health` over TLS (exec); the certificate must be valid for the name "amesh".
apiVersion: kustomize.config.k8s.io/v1alpha1
kind: Component
patches:
  - target:
      kind: Deployment
      name: amesh
    path: deployment-tls.yaml
