# The amesh base: Deployment, headless Service, HPA, PDB and the flags' ConfigMap.
# Applied through deploy/k8s (plaintext) or deploy/k8s/overlays/tls. Change the image with
# `kustomize edit set image amesh=REGISTRY/amesh:TAG` or the images: entry below; flags are the
# configMapGenerator literals (a change rolls the pods).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/part-of: amesh
    includeSelectors: false
resources:
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
configMapGenerator:
  - name: amesh-flags
    # Every amesh-server flag has an AMESH_* variable (amesh-server --help).
    literals:
      - AMESH_LISTEN=0.0.0.0:50051
      - AMESH_METRICS_LISTEN=0.0.0.0:9464
      - AMESH_LOG_FORMAT=json
      - AMESH_LOG_LEVEL=info
      # One adaptation per requested CPU; the queue absorbs bursts, beyond it RESOURCE_EXHAUSTED.
      - AMESH_MAX_CONCURRENT=2
      - AMESH_QUEUE=8
      - AMESH_MAX_VERTICES=10000000
      - AMESH_MAX_REQUEST_MB=1024
      # The drain on SIGTERM; terminationGracePeriodSeconds in deployment.yaml must exceed it.
      - AMESH_GRACE_SECONDS=30
images:
  - name: amesh
    newName: amesh
    newTag: dev
