# Replicas follow CPU: the analysis is CPU-bound, one heavy request keeps one
# core busy for up to UNSTEADY_FRAMES_REQUEST_TIMEOUT_S (README, "Scaling out").
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: unsteady-frames
  labels:
    app.kubernetes.io/name: unsteady-frames
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: unsteady-frames
  minReplicas: 2
  maxReplicas: 8
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
