# incal fit configs/paper-fit.yaml
# The base fit of configs/paper-comparison.yaml: linear21 on the simulated
# paper-like stand (configs/paper-stand.yaml), keys as in configs/fit.yaml.
dataset: {path: ../data/paper-stand/stand.csv, axes: iscwsa}
reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
model: {plugin: linear21}
solver: {plugin: gauss-newton, options: {max_iterations: 100}}
strategy: joint
objective: {kind: reference}
evaluation: {holdout: {every: 4}, min_inclination_deg: 5.0}
output: {dir: ../out/paper-fit}
