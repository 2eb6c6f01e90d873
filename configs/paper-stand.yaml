# incal simulate configs/paper-stand.yaml
# A simulated stand resembling the founding paper's (Yu et al. 2012): a lab
# stand that turns the tool through inclination and toolface but reaches only
# a few azimuths, a dipmeter with installation errors (non-orthogonality and
# misalignment) that give angle errors before calibration of up to about 2
# degrees in toolface and azimuth and 0.3 degrees in inclination. Makes data/paper-stand/stand.csv and truth.yaml, used by
# configs/paper-comparison.yaml. Keys as in configs/simulate.yaml.
output:
  dir: ../data/paper-stand
  file: stand.csv
seed: 2012
reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
model: {plugin: linear21, options: {rotation: small-angle}}
raw_per_unit: {gravity: 20000.0, magnetic: 0.5}
truth:
  draw:
    accel_bias_ms2: 0.01
    accel_scale_ppm: 2000
    mag_bias_nT: 150
    mag_scale_ppm: 3000
    angle_deg: 0.3            # non-orthogonality and misalignment: within +-1 degree
    nonlinear_ppm: 0
  values: {}
schedule:
  kind: grid
  inclination_deg: [5, 20, 35, 50, 65, 80, 95]
  toolface_deg: [0, 45, 90, 135, 180, 225, 270, 315]
  azimuth_deg: [40, 80]       # the lab reaches only a narrow range of azimuths
  repeat: 1
noise:
  gravity: 2.0e-4
  magnetic: 40.0
  stand_deg: 0.05
