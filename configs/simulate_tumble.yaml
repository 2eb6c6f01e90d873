# incal simulate configs/simulate_tumble.yaml
# A MEMS IMU tumbled by hand: 50 s still, then 30 poses joined by 4 s
# turns of 45-135 degrees, 100 Hz, raw counts as a 16-bit ADC gives them.
# The series (t, gx gy gz, wx wy wz) and its truth go to out/tumble;
# configs/fit_tumble.yaml fits it (docs/gyroscopes.md).
output:
  dir: ../out/tumble
  file: tumble.csv
seed: 27
reference:
  gravity: 9.80665            # m/s^2
model:
  plugin: linear21
  options: {rate: true}       # the accelerometer and the rate triad
raw_per_unit:
  gravity: 414.0              # counts per m/s^2
  rate: 4800.0                # counts per rad/s
truth:
  draw:
    accel_bias_ms2: 0.05
    accel_scale_ppm: 5000
    angle_deg: 1.0
    gyro_scale_ppm: 5000
    gyro_bias_rad_s: 0.01
schedule:
  kind: tumble
  poses: 30
  rate_hz: 100
  init_s: 50                  # the still start (the gyro bias's period)
  still_s: 3
  motion_s: 4
  turn_deg: [45, 135]
noise:
  gravity: 0.01               # m/s^2 per sample
  rate: 0.001                 # rad/s per sample
