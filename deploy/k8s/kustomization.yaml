# amesh on Kubernetes (see deploy/README.md):
#   kubectl apply -k deploy/k8s                # plaintext gRPC on :50051, metrics on :9464
#   kubectl apply -k deploy/k8s/overlays/tls   # the same with TLS from the Secret amesh-tls
# The pieces are in base/ (flags: its configMapGenerator; image: its images: entry).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - base
