# The merge of a sharded Monte Carlo study on Kubernetes (docs/cluster.md): joins the
# parts the Indexed Job (indexed-job.yaml) wrote on the shared claim into
# /data/out/<stem>/slip, which then holds the same files, byte for byte, as one unsharded
# `rover run`. Apply it only after that Job is complete (a Job cannot wait for another):
#   kubectl wait --for=condition=complete job/rover-mc --timeout=2h \
#     && kubectl apply -f deploy/k8s/merge-job.yaml
#   kubectl wait --for=condition=complete job/rover-mc-merge --timeout=10m
apiVersion: batch/v1
kind: Job
metadata:
  name: rover-mc-merge
  labels:
    app.kubernetes.io/name: rover
    app.kubernetes.io/component: monte-carlo-merge
spec:
  backoffLimit: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: rover
        app.kubernetes.io/component: monte-carlo-merge
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: merge
          image: registry.example.com/rover:latest
          # A shell for the glob (the image's /bin/sh); rover merge itself refuses missing,
          # duplicate or foreign parts. <stem> is the scenario file's name without .toml.
          command: ["/bin/sh", "-c"]
          args:
            - >-
              dir=/data/out/serpentine-mc/slip;
              exec rover merge "$dir" "$dir"/parts/part-*.json
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              memory: 1Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: data
              mountPath: /data
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: rover-mc-data
        - name: tmp
          emptyDir: {}
