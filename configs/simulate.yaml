# incal simulate configs/simulate.yaml
# Makes the bundled example dataset data/example/stand.csv and its truth
# (data/example/truth.yaml). Paths are relative to this file.
output:
  dir: ../data/example        # the CSV and truth.yaml go here (or --out DIR)
  file: stand.csv
seed: 20121                   # same seed, same data (or --seed N)
reference:                    # the stand's field
  gravity: 1.0                # corrected gravity unit: 1 = "g"
  field_nT: 50000.0
  dip_deg: 60.0
model:                        # the true model the raw data is made from
  plugin: linear21
  options: {rotation: small-angle}
raw_per_unit:                 # what the tool emits per corrected unit
  gravity: 20000.0            # counts per g
  magnetic: 0.5               # counts per nT
truth:
  draw:                       # 1-sigma magnitudes of drawn coefficients (ISCWSA MWD defaults)
    accel_bias_ms2: 0.004
    accel_scale_ppm: 500
    mag_bias_nT: 70
    mag_scale_ppm: 1600
    angle_deg: 0.2            # non-orthogonality and misalignment
  values: {}                  # explicit truth by name, e.g. {Qr4: 0.003}, overrides the draw
schedule:
  kind: grid                  # grid: every inclination x azimuth x toolface; or random (count: N)
  inclination_deg: [15, 45, 75, 90, 105, 135, 165]
  toolface_deg: [0, 45, 90, 135, 180, 225, 270, 315]
  azimuth_deg: [0, 90, 180, 270]
  repeat: 1
noise:                        # 1 sigma, white
  gravity: 1.0e-4             # per axis, in the gravity unit
  magnetic: 20.0              # per axis, nT
  stand_deg: 0.01             # stand setting error on each angle
# temperature:                # hot/cold tumbles: the schedule at each temperature, temp column
#   values_c: [5, 45, 85]
#   order: 1                  # truth drifts with temperature (0: none)
#   reference_c: 25.0
outliers:
  count: 0                    # stations whose real position is off by the offsets below
  toolface_deg: 10.0
  inclination_deg: 0.0
