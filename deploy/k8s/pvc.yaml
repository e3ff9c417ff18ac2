# The shared folder of a sharded Monte Carlo study on Kubernetes (docs/cluster.md): every
# pod of the Indexed Job (indexed-job.yaml) writes its part here and the merge Job
# (merge-job.yaml) reads them all, from any node, so the volume must be ReadWriteMany.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: rover-mc-data
  labels:
    app.kubernetes.io/name: rover
spec:
  accessModes:
    - ReadWriteMany
  # A class that offers ReadWriteMany (NFS, CephFS, EFS, Azure Files, Filestore, ...);
  # remove the line to take the cluster's default class, if that one does.
  storageClassName: nfs-client
  resources:
    requests:
      storage: 2Gi
