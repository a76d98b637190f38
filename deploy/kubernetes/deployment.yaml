# Unsteady Frames: one replica = one pod = one uvicorn worker computing at most
# UNSTEADY_FRAMES_MAX_CONCURRENT heavy requests at once (README, "Scaling out").
# The image: scripts/wheelhouse.sh && docker build -t unsteady-frames:0.2.0 .
# pushed to your registry (set `image:` to it).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: unsteady-frames
  labels:
    app.kubernetes.io/name: unsteady-frames
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: unsteady-frames
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: unsteady-frames
    spec:
      # preStop (5 s, so the Service stops routing here) + the server's drain,
      # UNSTEADY_FRAMES_SHUTDOWN_TIMEOUT_S (10 s), + 5 s to exit: 20 s.
      terminationGracePeriodSeconds: 20
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: api
          image: unsteady-frames:0.2.0
          imagePullPolicy: IfNotPresent
          ports:
            - name: http
              containerPort: 8000
              protocol: TCP
          env:
            - name: UNSTEADY_FRAMES_HOST
              value: "0.0.0.0"
            - name: UNSTEADY_FRAMES_PORT
              value: "8000"
            - name: UNSTEADY_FRAMES_WORKERS
              value: "1"
            - name: UNSTEADY_FRAMES_MAX_CONCURRENT
              value: "2"
            - name: UNSTEADY_FRAMES_QUEUE_SIZE
              value: "8"
            - name: UNSTEADY_FRAMES_REQUEST_TIMEOUT_S
              value: "10"
            - name: UNSTEADY_FRAMES_MAX_REQUEST_MEMORY_MB
              value: "512"
            - name: UNSTEADY_FRAMES_SHUTDOWN_TIMEOUT_S
              value: "10"
            # Spooled answers on /tmp at once (per uvicorn worker), well
            # under the volume's 1Gi; beyond it 503 server-busy.
            - name: UNSTEADY_FRAMES_MAX_SPOOL_MB
              value: "512"
          resources:
            # Requests: the governance budget, a process with up to four
            # requests at the sample limit in flight peaks under 1 GB (two run
            # at once here).  Limits: half as much again, so that a request the
            # estimate misjudges is refused by the service, not OOM-killed.
            requests:
              cpu: "1"
              memory: 1Gi
              ephemeral-storage: 1Gi
            limits:
              cpu: "2"
              memory: 1536Mi
              ephemeral-storage: 2Gi
          startupProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 2
            failureThreshold: 30
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 3
            failureThreshold: 2
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: tmp
              mountPath: /tmp
      volumes:
        # On disk, not in memory: long answers are spooled to /tmp (a
        # 100 000-sample JSON answer is about 200 MB; UNSTEADY_FRAMES_MAX_SPOOL_MB
        # bounds them to 512 MB, and a full disk is a 503, not an eviction).
        - name: tmp
          emptyDir:
            sizeLimit: 1Gi
