apiVersion: v1
kind: Service
metadata:
  name: unsteady-frames
  labels:
    app.kubernetes.io/name: unsteady-frames
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: unsteady-frames
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
