# Headless: DNS answers with every ready pod's address, and the client balances round-robin
# itself (gRPC keeps long-lived HTTP/2 connections, which a ClusterIP would pin to one pod).
# Clients: dns:///amesh.NAMESPACE.svc.cluster.local:50051
apiVersion: v1
kind: Service
metadata:
  name: amesh
  labels:
    app.kubernetes.io/name: amesh
    app.kubernetes.io/component: server
spec:
  clusterIP: None
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/name: amesh
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
    - name: metrics
      port: 9464
      targetPort: metrics
      protocol: TCP
