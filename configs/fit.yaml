# incal fit configs/fit.yaml
# Fits the bundled example with the founding model. Paths are relative to
# this file. Every key is listed in spec/formats.md; unknown keys are errors.
dataset:
  path: ../data/example/stand.csv
  # columns: {gx: ax, gy: ay, gz: az}   # rename columns of other files onto incal's names
  axes: iscwsa                # or x-reference, or a signed permutation such as [-y, x, z]
reference:
  gravity: 1.0                # total gravity in the corrected unit (1 = "g")
  field_nT: 50000.0
  dip_deg: 60.0
model:
  plugin: linear21            # or full-matrix, polynomial (`incal plugins` lists them)
  options: {rotation: small-angle}
  # fixed: [Qr6]              # coefficients or groups (gravity, magnetic, alignment) held at nominal
  # temperature: {order: 1, reference_c: 25.0}   # p(T) = p0 + p1 (T - T0); needs a temp column
  # allow_weak: false         # true: hold coefficients the data cannot determine at nominal
solver:
  plugin: gauss-newton        # or ceres-lm, ipopt (same optimum; `incal plugins` lists options)
  options: {max_iterations: 100}
  # bounds: {Qr4: [-0.0175, 0.0175], alignment: [-0.02, 0.02]}   # ceres-lm and ipopt only
strategy: joint               # or stepwise (the traditional method, for comparison)
objective:
  kind: reference
  # sigma: {gravity: 1.0, magnetic: 50000.0}   # residual scales; default: the reference totals
  # loss: {kind: huber, scale: 3.0}   # or cauchy: down-weights mis-set stations; scale in noise sigmas
evaluation:
  holdout: {every: 5}         # or {fraction: 0.2, seed: 1}, or {stations: [S0001, ...]}
  min_inclination_deg: 5.0    # toolface/azimuth statistics leave out stations nearer vertical
output:
  dir: ../out/linear21        # or --out DIR
