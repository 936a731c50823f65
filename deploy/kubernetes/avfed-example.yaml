# The memo's example on three pods, one per host of deploy/hosts-example.toml (docs/deploy.md):
# a headless Service per host gives each pod its DNS name; a Job per host runs its part once.
#   kubectl create configmap avfed-hosts --from-file=hosts.toml=deploy/hosts-example.toml
#   kubectl apply -f deploy/kubernetes/avfed-example.yaml
apiVersion: v1
kind: Service
metadata: {name: avfed-a}
spec: {clusterIP: None, selector: {avfed-host: avfed-a}, ports: [{name: dds, port: 7400, protocol: UDP}]}
---
apiVersion: v1
kind: Service
metadata: {name: avfed-b}
spec: {clusterIP: None, selector: {avfed-host: avfed-b}, ports: [{name: dds, port: 7400, protocol: UDP}]}
---
apiVersion: v1
kind: Service
metadata: {name: avfed-c}
spec: {clusterIP: None, selector: {avfed-host: avfed-c}, ports: [{name: dds, port: 7400, protocol: UDP}]}
---
apiVersion: batch/v1
kind: Job
metadata: {name: avfed-a}
spec:
  backoffLimit: 0
  template:
    metadata: {labels: {avfed-host: avfed-a}}
    spec:
      restartPolicy: Never
      containers:
        - name: avfed
          image: avfed
          args: ["run", "/usr/local/share/avfed/scenarios/tmx3491-example.toml", "--hosts", "/etc/avfed/hosts.toml", "--host", "avfed-a"]
          volumeMounts: [{name: hosts, mountPath: /etc/avfed}]
      volumes: [{name: hosts, configMap: {name: avfed-hosts}}]
---
apiVersion: batch/v1
kind: Job
metadata: {name: avfed-b}
spec:
  backoffLimit: 0
  template:
    metadata: {labels: {avfed-host: avfed-b}}
    spec:
      restartPolicy: Never
      containers:
        - name: avfed
          image: avfed
          args: ["run", "/usr/local/share/avfed/scenarios/tmx3491-example.toml", "--hosts", "/etc/avfed/hosts.toml", "--host", "avfed-b"]
          volumeMounts: [{name: hosts, mountPath: /etc/avfed}]
      volumes: [{name: hosts, configMap: {name: avfed-hosts}}]
---
apiVersion: batch/v1
kind: Job
metadata: {name: avfed-c}
spec:
  backoffLimit: 0
  template:
    metadata: {labels: {avfed-host: avfed-c}}
    spec:
      restartPolicy: Never
      containers:
        - name: avfed
          image: avfed
          args: ["run", "/usr/local/share/avfed/scenarios/tmx3491-example.toml", "--hosts", "/etc/avfed/hosts.toml", "--host", "avfed-c"]
          volumeMounts: [{name: hosts, mountPath: /etc/avfed}]
      volumes: [{name: hosts, configMap: {name: avfed-hosts}}]
