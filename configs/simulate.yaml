# incal simulate configs/simulate.yaml
# Makes the bundled example dataset data/example/stand.csv and its truth
# (data/example/truth.yaml). Paths are relative to this file. Every key the
# simulator accepts is listed here (commented where this example does not use
# it); unknown keys are errors. docs/formats.md, "Simulate config", has more.
output:
  dir: ../data/example        # the CSV and truth.yaml go here (or --out DIR)
  file: stand.csv
seed: 20121                   # same seed, same data (or --seed N)
reference:                    # the stand's field
  gravity: 1.0                # corrected gravity unit: 1 = "g"
  field_nT: 50000.0
  dip_deg: 60.0
  # declination_deg: 0.0      # east of true north: the azi column then holds true azimuths
model:                        # the true model the raw data is made from (any model plugin)
  plugin: linear21
  options: {rotation: small-angle}
  # A polynomial truth (nonlinear sensors): plugin: polynomial, options: {order: 3}
  # (or {order: 5, matrix: full}); its C2.., C5.. terms are drawn with truth.draw.nonlinear_ppm.
  # A full-matrix truth: plugin: full-matrix (matrix elements drawn like scales and angles).
raw_per_unit:                 # what the tool emits per corrected unit
  gravity: 20000.0            # counts per g
  magnetic: 0.5               # counts per nT
  # rate: 4800.0              # counts per rad/s (a rate triad; configs/simulate_tumble.yaml)
truth:
  draw:                       # 1-sigma magnitudes of drawn coefficients (ISCWSA MWD defaults)
    accel_bias_ms2: 0.004
    accel_scale_ppm: 500
    mag_bias_nT: 70
    mag_scale_ppm: 1600
    angle_deg: 0.2            # non-orthogonality and misalignment
    nonlinear_ppm: 100        # higher-order terms (polynomial C2..C5): each drawn so its RMS effect
                              # on the corrected vectors is this fraction of the triad's total
    # gyro_scale_ppm: 1000    # a rate triad's scales (linear21 rate: true) ...
    # gyro_bias_rad_s: 0.005  # ... and biases; its angles use angle_deg
  values: {}                  # explicit truth by name, e.g. {Qr4: 0.003, B_Bx: 40.0}, overrides the draw
                              # (a polynomial model's terms too: {C3_Gx: 2e-4} with plugin: polynomial)
schedule:
  kind: grid                  # grid: every inclination x azimuth x toolface, in that nesting order
  inclination_deg: [15, 45, 75, 90, 105, 135, 165]
  toolface_deg: [0, 45, 90, 135, 180, 225, 270, 315]
  azimuth_deg: [0, 90, 180, 270]
  repeat: 1                   # each grid position this many times
  # kind: random              # random: `count` attitudes uniform over the sphere (cos(inc)
  # count: 200                #   uniform in [-1, 1], toolface and azimuth uniform in [0, 360)),
  #                           #   drawn from `seed`; the lists above are then not used
  # kind: file                # file: the positions of a CSV (inc, tf, azi columns, optional temp) in
  # path: schedule.csv        #   row order, e.g. the schedule.csv `incal design` writes; `repeat` applies
  # kind: tumble              # tumble: a time series (t, gx gy gz, wx wy wz) of still poses joined by
  # poses: 30                 #   turns, for a model with a rate triad (configs/simulate_tumble.yaml)
  # rate_hz: 100
  # init_s: 50                # the still start
  # still_s: 3                # each later pose
  # motion_s: 4               # each turn, about a fixed axis, zero rate at both ends
  # turn_deg: [45, 135]       # each turn's angle, uniform in this range
noise:                        # 1 sigma, white
  gravity: 1.0e-4             # per axis, in the gravity unit
  magnetic: 20.0              # per axis, nT
  stand_deg: 0.01             # stand setting error on each angle
  # rate: 0.001               # tumble: per rate sample, rad/s
# temperature:                # hot/cold tumbles: the whole schedule at each temperature, temp column
#   values_c: [5, 45, 85]
#   order: 1                  # truth drifts with temperature (0: none; 1 or 2: temperature terms)
#   reference_c: 25.0         # T0 of p(T) = p0 + p1 (T - T0) [+ p2 (T - T0)^2]
#   drift:                    # 1-sigma drift per degree C of the drawn temperature terms
#     scale_ppm_per_c: 20     #   (order-2 terms are 1/50 of these per degree C squared)
#     accel_bias_ms2_per_c: 5.0e-5
#     mag_bias_nT_per_c: 0.5
#     angle_deg_per_c: 0.001
outliers:
  count: 0                    # stations whose real position is off by the offsets below
  toolface_deg: 10.0
  inclination_deg: 0.0
