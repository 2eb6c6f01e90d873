# incal fit configs/fit.yaml
# Fits the bundled example with the founding model. Paths are relative to
# this file (paths given on the command line, --data and --set dataset.path=,
# are relative to the current directory). Every key is described in
# docs/formats.md; unknown keys are errors. Swap the model or solver with one
# --set: --set model.plugin=full-matrix, --set solver.plugin=ipopt.
dataset:
  path: ../data/example/stand.csv
  # columns: {gx: ax, gy: ay, gz: az}   # rename columns of other files onto incal's names
  axes: iscwsa                # or x-reference, or a signed permutation such as [-y, x, z]
  # max_mb: 4096              # the largest dataset file accepted, in MiB
  # rates:                    # a rate gyro (wx wy wz) in a file of its own, row for row at the same t
  #   path: gyro.csv
  #   columns: {wx: gx, wy: gy, wz: gz}
  # static:                   # a time series (t column) -> its still intervals as stations
  #                           # (docs/formats.md, "dataset.static"); `static: true` takes every default
  #   window_s: 1.0           # variance window, seconds
  #   threshold: auto         # a variance norm (raw units^2), or auto: the candidates below
  #   multipliers: [2, 3, 4, 5, 6, 7, 8, 9, 10]   # auto: candidate thresholds x the noise floor
  #   init_s: 0.0             # auto: the noise floor over the first init_s seconds (0: 10th percentile)
  #   min_interval_s: 1.0     # shorter still runs are not stations
  #   min_intervals: 12       # fewer is an error
  #   samples: means          # or all: every still sample a station
  #   triad: gravity          # whose variance: gravity (default when present) or magnetic
  #   rate_bias: initial_period   # with rates: the gyro bias is the mean of the first init_s s, or fitted
  #   max_motion_s: 60        # with rates: the longest motion integrated between two intervals
reference:
  gravity: 1.0                # total gravity in the corrected unit (1 = "g")
  field_nT: 50000.0
  dip_deg: 60.0
  # declination_deg: 0.0      # east of true north; with it, stand and computed azimuths are true
# tool:                       # optional, carried into coefficients.yaml and report.json
#   serial: MWD-0412          # apply warns when a dataset's "# serial: ..." line differs
#   type: MWD
#   operator: A. Driller
#   stand: lab-3
#   date: 2026-12-13
model:
  plugin: linear21            # or full-matrix, polynomial (`incal plugins` lists them)
  # options: {rotation: exact}   # options belong to the plugin; linear21's default is small-angle
  # fixed: [Qr6]              # coefficients or groups (gravity, magnetic, alignment) held at nominal
  # temperature: {order: 1, reference_c: 25.0}   # p(T) = p0 + p1 (T - T0); needs a temp column
  # allow_weak: false         # true: hold coefficients the data cannot determine at nominal
  # weak_limits: {scale: 0.01, bias: 0.01, nonlinear: 0.01, angle_deg: 0.2}
  #                           # a coefficient whose sigma exceeds its limit is weak (exit 1):
  #                           # scale relative to nominal; bias, nonlinear as a fraction of the
  #                           # reference total; angles in degrees
solver:
  plugin: gauss-newton        # or ceres-lm, ipopt (same optimum; `incal plugins` lists options)
  options: {max_iterations: 100}   # understood by all three solvers
  # bounds: {Qr4: [-0.0175, 0.0175], alignment: [-0.02, 0.02]}   # ceres-lm and ipopt only
strategy: joint               # or stepwise (the traditional method, for comparison)
objective:
  kind: reference             # or invariant: |G|, |B| and dip only, no stand angles (docs/invariant.md)
  # sigma: {gravity: 1.0, magnetic: 50000.0}   # residual scales; default: the reference totals
  #                           # (invariant also dip_deg: default one radian)
  # loss: {kind: huber, scale: 3.0}   # or cauchy: down-weights mis-set stations; scale in noise sigmas
  # estimate: [dip]           # reference quantities fitted too: dip (G_ref, B_ref need their scale fixed)
evaluation:
  holdout: {every: 5}         # or {fraction: 0.2, seed: 1}, {stations: [S0001, ...]}, or none
  min_inclination_deg: 5.0    # toolface/azimuth statistics leave out stations nearer vertical
  # max_normalised_residual: 25   # a station this many noise sigmas off fails a fit without a
  #                           # robust loss (none: no limit)
# certificate:                # judge the calibrated tool against a tool code (docs/certificate.md)
#   toolcode: toolcodes/iscwsa-mwd-rev5.yaml   # relative to this file
#   bound: 0.95               # one-sided level of each term's upper bound
#   fraction: 1.0             # of the tool code's 1 sigma the bound may reach
#   location: Aberdeen, bay 2 # the stand's, for the record
#   validation: holdout       # or a kind with folds, e.g. {kind: kfold, k: 5}: each fold fitted without its stations
# history:                    # record each calibration in a history database (docs/history.md)
#   db: ../out/history.db     # or --record DB; relative to this file
output:
  dir: ../out/linear21        # or --out DIR
