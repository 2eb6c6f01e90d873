# incal fit configs/imu_tk_xsens_gyro.yaml
# imu_tk's Xsens recording, both halves: the accelerometer (as in
# imu_tk_xsens.yaml) and the rate gyro, in raw ADC counts at 100 Hz, hand-
# placed in about 37 still poses joined by motions (source and licence in
# data/imu_tk_xsens/README.md). The accelerometer's 9 coefficients are
# fitted first, reference-free, on the still intervals; then the gyro's
# scale and six alignment angles so that the rates integrated over each
# motion turn one interval's gravity direction onto the next one's. The
# gyro's bias is the mean of the first 50 s, as imu_tk takes it.
# README.md and docs/gyroscopes.md compare the result with imu_tk's.
dataset:
  path: ../data/imu_tk_xsens/xsens_acc.csv
  columns: {gx: ax, gy: ay, gz: az}
  rates:                      # the gyro's own file, row for row at the same times
    path: ../data/imu_tk_xsens/xsens_gyro.csv
    columns: {wx: gx, wy: gy, wz: gz}
  static:
    window_s: 1.0
    threshold: auto
    init_s: 50.0              # also the gyro bias's period (rate_bias: initial_period)
    multipliers: [2, 3, 4, 5, 6, 7, 8, 9, 10]
    min_interval_s: 1.0
    min_intervals: 12
    rate_bias: initial_period # imu_tk's choice; `fitted` estimates it with the rest
reference:
  gravity: 9.81744
model:
  plugin: linear21
  options: {rate: true}
solver:
  plugin: gauss-newton
  options: {max_iterations: 100}
objective:
  kind: invariant
evaluation:
  holdout: none
output:
  dir: ../out/imu_tk_xsens_gyro
