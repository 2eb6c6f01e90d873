# incal design configs/design.yaml
# The fewest stand positions that determine linear21 to its weak-coefficient
# limits, on a stand that sets inclinations 0-180 deg in 5 deg steps,
# toolfaces in 45 deg steps and azimuths in 90 deg steps, for a tool with the
# bundled example's noise (configs/simulate.yaml). Paths are relative to this
# file; every key is listed (commented where unused); unknown keys are errors.
# docs/design.md explains the criterion and the outputs.
output:
  dir: ../out/design          # schedule.csv, design.json, design.html (or --out DIR)
reference:                    # the stand's field, as in the fit
  gravity: 1.0
  field_nT: 50000.0
  dip_deg: 60.0
  # declination_deg: 0.0      # east of true north: candidate azimuths are then true azimuths
model:                        # the fit the schedule is for: the fit config's model section
  plugin: linear21
  options: {rotation: small-angle}
  # fixed: [...]              # coefficients the fit holds (not designed for)
  # weak_limits: {scale: 0.01, bias: 0.01, nonlinear: 0.01, angle_deg: 0.2}
  # temperature: {order: 1, reference_c: 25}   # with stand.temperatures_c
raw_per_unit:                 # what the tool emits per corrected unit (as simulate's)
  gravity: 20000.0
  magnetic: 0.5
noise:                        # 1 sigma per axis of one reading
  gravity: 1.0e-4             # gravity unit
  magnetic: 20.0              # nT
stand:                        # what the stand can set: every combination of these
  inclination_deg: {from: 0, to: 180, step: 5}
  toolface_deg: {from: 0, to: 315, step: 45}
  azimuth_deg: {from: 0, to: 270, step: 90}
  # candidates: candidates.csv   # instead of the three: the settable positions (inc, tf, azi columns)
  # temperatures_c: [5, 45, 85]  # each position at each temperature (temperature terms)
  repeat: 1                   # readings per position
  # max_positions: 200        # at most this many positions (default: as many as candidates)
  cost:                       # per change of each axis between consecutive positions
    inclination: 1.0
    toolface: 1.0
    azimuth: 5.0              # re-levelling the stand for another azimuth costs more
target:
  kind: weak_limits           # every free coefficient's sigma within model.weak_limits
  # kind: sigmas              # or explicit sigmas by name, in each coefficient's unit:
  # sigmas: {B_Gx: 2.0e-5, Qr4: 1.0e-4}
  # kind: azimuth_rms         # or a predicted validation AZIM RMS, degrees:
  # azimuth_rms_deg: 0.05
  min_redundancy: 2.0         # residuals at least this many times the free coefficients
