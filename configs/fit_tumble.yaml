# incal fit configs/fit_tumble.yaml
# Fits the tumble configs/simulate_tumble.yaml makes: the accelerometer on
# the still intervals, then the gyro over the turns (docs/gyroscopes.md).
dataset:
  path: ../out/tumble/tumble.csv
  static:
    init_s: 50
    min_intervals: 12
    rate_bias: initial_period
reference:
  gravity: 9.80665
model:
  plugin: linear21
  options: {rate: true}
solver:
  plugin: gauss-newton
objective:
  kind: invariant
evaluation:
  holdout: none
output:
  dir: ../out/tumble/fit
