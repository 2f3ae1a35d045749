# Zero to JupyterHub (the jupyterhub Helm chart): labkit's course for a class.
#   helm upgrade --install course jupyterhub/jupyterhub --namespace course \
#       --create-namespace --values deploy/jupyterhub/config.yaml
# Replace the image's name with where you pushed deploy/jupyterhub/Containerfile's build,
# and the authenticator with your institution's (see the chart's documentation).
singleuser:
  image:
    name: registry.example.edu/course/labkit-hub  # the Containerfile's image
    tag: "2025a"                                  # one tag a term: rebuilds do not drift
    pullPolicy: IfNotPresent
  defaultUrl: /lab/tree/labkit                    # JupyterLab, in the course folder
  # Memory: one lecture notebook's kernel holds 340-610 MB with every live view open
  # (benchmarks/bench_kernel.py, "kernel resident" rows), JupyterLab's server about
  # 115 MB more. The guarantee fits one open lecture; the limit two at once (a student
  # who goes back to last week's notebook) before the kernel is killed for memory.
  memory:
    guarantee: 1G
    limit: 2G
  # CPU: Mesa's llvmpipe renders every frame on the CPU, with as many threads as it
  # sees cores unless told. The guarantee keeps a full node usable for everyone; the
  # limit lets a slider drag use two cores when the node has them to spare.
  cpu:
    guarantee: 0.5
    limit: 2
  extraEnv:
    LP_NUM_THREADS: "2"       # llvmpipe's threads: the CPU limit, not the node's cores
  storage:
    capacity: 2Gi             # ~/labkit (the student copies with outputs) and caches
  startTimeout: 300
hub:
  config:
    JupyterHub:
      authenticator_class: dummy  # for a trial only: replace it before students log in
culling:
  enabled: true
  timeout: 3600               # an idle server stops after an hour; the work stays on disk
  every: 600
