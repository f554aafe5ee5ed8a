apiVersion: apps/v1
kind: Deployment
metadata:
  name: amesh
spec:
  template:
    spec:
      containers:
        - name: amesh-server
          env:
            - name: AMESH_TLS_CERT
              value: /etc/amesh/tls/tls.crt
            - name: AMESH_TLS_KEY
              value: /etc/amesh/tls/tls.key
          startupProbe:
            grpc: null
            exec:
              command:
                - amesh
                - health
                - --server
                - 127.0.0.1:50051
                - --tls-ca
                - /etc/amesh/tls/ca.crt
                - --tls-server-name
                - amesh
                - --timeout
                - "1"
          readinessProbe:
            grpc: null
            exec:
              command:
                - amesh
                - health
                - --server
                - 127.0.0.1:50051
                - --service
                - amesh.v1.MeshAdapter
                - --tls-ca
                - /etc/amesh/tls/ca.crt
                - --tls-server-name
                - amesh
                - --timeout
                - "1"
          livenessProbe:
            grpc: null
            exec:
              command:
                - amesh
                - health
                - --server
                - 127.0.0.1:50051
                - --tls-ca
                - /etc/amesh/tls/ca.crt
                - --tls-server-name
                - amesh
                - --timeout
                - "1"
          volumeMounts:
            - name: tls
              mountPath: /etc/amesh/tls
              readOnly: true
      volumes:
        - name: tls
          secret:
            secretName: amesh-tls
            defaultMode: 0440
