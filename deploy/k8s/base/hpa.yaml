# Scale on CPU: meshing is CPU-bound (one core per running adaptation).
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: amesh
  labels:
    app.kubernetes.io/name: amesh
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: amesh
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      # Adaptations last seconds to minutes: do not flap.
      stabilizationWindowSeconds: 300
      policies:
        - type: Pods
          value: 1
          periodSeconds: 60
