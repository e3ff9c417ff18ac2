# A sharded Monte Carlo study as a Kubernetes Indexed Job (docs/cluster.md): pod i of
# `completions` runs shard i+1 of N; rover reads i from JOB_COMPLETION_INDEX, which
# Kubernetes sets in every pod of an Indexed Job, when --shards N is given. Each pod writes
# /data/out/<stem>/slip/parts/part-K-of-N.json on the shared claim (pvc.yaml); the merge
# (merge-job.yaml) is applied once this Job is complete.
#
# Before: the image (deploy/Containerfile) pushed to a registry the cluster pulls from, the
# claim applied, and the scenario in a ConfigMap:
#   kubectl create configmap rover-scenario --from-file=scenarios/serpentine-mc.toml
# Then:
#   kubectl apply -f deploy/k8s/indexed-job.yaml
#   kubectl wait --for=condition=complete job/rover-mc --timeout=2h
apiVersion: batch/v1
kind: Job
metadata:
  name: rover-mc
  labels:
    app.kubernetes.io/name: rover
    app.kubernetes.io/component: monte-carlo
spec:
  completionMode: Indexed
  # completions is the number of shards: keep it equal to --shards below.
  completions: 4
  # At most this many pods at once (a smaller number queues the rest, like Slurm's %limit).
  parallelism: 4
  # A failed pod is replaced by one with the same index, which runs its shard again from
  # the start; twice per index (Kubernetes 1.29 and later; older ones ignore the field and
  # count failures for the whole Job against backoffLimit).
  backoffLimitPerIndex: 2
  template:
    metadata:
      labels:
        app.kubernetes.io/name: rover
        app.kubernetes.io/component: monte-carlo
    spec:
      # Required by Indexed Jobs with backoffLimitPerIndex; the Job controller retries.
      restartPolicy: Never
      securityContext:
        # The image's user (deploy/Containerfile); fsGroup makes the claim writable to it.
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: rover
          # Replace with the pushed image (docs/cluster.md, "Build and push the image").
          image: registry.example.com/rover:latest
          args:
            - run
            - /scenarios/serpentine-mc.toml
            - --friction
            - slip
            - --out
            - /data/out
            - --quiet
            - --shards
            - "4"
          resources:
            # One core per shard: rover runs a shard's samples on one core.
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
            - name: scenario
              mountPath: /scenarios
              readOnly: true
            # The root file system is read-only; a scratch /tmp for anything temporary.
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: rover-mc-data
        - name: scenario
          configMap:
            name: rover-scenario
        - name: tmp
          emptyDir: {}
