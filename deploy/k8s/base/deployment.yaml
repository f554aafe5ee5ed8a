# amesh-server replicas. Probes are Kubernetes' native gRPC probes on grpc.health.v1.Health:
# readiness on "amesh.v1.MeshAdapter", liveness on the server as a whole (""). On SIGTERM the
# server turns NOT_SERVING, answers new calls UNAVAILABLE (clients retry on another replica) and
# lets running calls finish for AMESH_GRACE_SECONDS; the pod's grace period is longer than that.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: amesh
  labels:
    app.kubernetes.io/name: amesh
    app.kubernetes.io/component: server
spec:
  replicas: 3
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: amesh
      app.kubernetes.io/component: server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: amesh
        app.kubernetes.io/component: server
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      # AMESH_GRACE_SECONDS (30) + the preStop pause (5) + margin to exit.
      terminationGracePeriodSeconds: 45
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: amesh
              app.kubernetes.io/component: server
      containers:
        - name: amesh-server
          image: amesh
          imagePullPolicy: IfNotPresent
          envFrom:
            - configMapRef:
                name: amesh-flags
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9464
              protocol: TCP
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              memory: 4Gi
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 1
            failureThreshold: 30
          readinessProbe:
            grpc:
              port: 50051
              service: amesh.v1.MeshAdapter
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 1
          # The drain reports NOT_SERVING too: 10 s x 4 failures > AMESH_GRACE_SECONDS, so that
          # the kubelet never restarts a draining server.
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 4
          lifecycle:
            # Endpoint removal and SIGTERM race: keep accepting for a moment so that clients see
            # the pod leave DNS before it starts refusing calls.
            preStop:
              exec:
                command: ["sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
