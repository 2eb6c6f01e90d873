# incal fit configs/imu_tk_xsens.yaml
# A real recording nobody here produced: an Xsens accelerometer in raw ADC
# counts, hand-placed in about 37 still poses (imu_tk's test data; source and
# licence in data/imu_tk_xsens/README.md). Reference-free: the still
# intervals are found in the time series, and the 9 accelerometer
# coefficients of linear21 (scale, bias, non-orthogonality) are fitted so
# that |G| = g at every interval. README.md compares the result with
# imu_tk's; docs/invariant.md explains the conversion between conventions.
dataset:
  path: ../data/imu_tk_xsens/xsens_acc.csv
  columns: {gx: ax, gy: ay, gz: az}   # t is the time column already
  static:
    window_s: 1.0             # imu_tk's 101-sample window at 100 Hz
    threshold: auto           # candidates: multipliers x the variance over init_s
    init_s: 50.0              # imu_tk's initial still period
    multipliers: [2, 3, 4, 5, 6, 7, 8, 9, 10]
    min_interval_s: 1.0       # imu_tk uses intervals of >= 100 samples
    min_intervals: 12
reference:
  gravity: 9.81744            # m/s^2, as imu_tk uses; no magnetometer, so no field_nT or dip_deg
model:
  plugin: linear21            # only its accelerometer coefficients are fitted
solver:
  plugin: gauss-newton
  options: {max_iterations: 100}
objective:
  kind: invariant
evaluation:
  holdout: none
output:
  dir: ../out/imu_tk_xsens
