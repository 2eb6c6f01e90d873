# incal simulate configs/fleet-tool.yaml --seed N --out DIR
# One tool of the small committed fleet in data/fleet/ (scripts/make-fleet.sh
# makes them all): a 96-position stand, drawn truth per seed. Keys as in
# configs/simulate.yaml.
output: {dir: ../data/fleet, file: stand.csv}
seed: 1
reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
model: {plugin: linear21, options: {rotation: small-angle}}
raw_per_unit: {gravity: 20000.0, magnetic: 0.5}
truth:
  draw: {accel_bias_ms2: 0.004, accel_scale_ppm: 500, mag_bias_nT: 70, mag_scale_ppm: 1600, angle_deg: 0.2}
  values: {}
schedule:
  kind: grid
  inclination_deg: [15, 45, 75, 105, 135, 165]
  toolface_deg: [0, 45, 90, 135, 180, 225, 270, 315]
  azimuth_deg: [0, 180]
noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.01}
