output:
  dir: ../out/design
reference:
  gravity: 1.0
  field_nT: 50000.0
  dip_deg: 60.0
model:
  plugin: linear21
  options: {rotation: small-angle}
raw_per_unit:
  gravity: 20000.0
  magnetic: 0.5
noise:
  gravity: 1.0e-4
  magnetic: 20.0
stand:
  inclination_deg: {from: 0, to: 180, step: 5}
  toolface_deg: {from: 0, to: 315, step: 45}
  azimuth_deg: {from: 0, to: 270, step: 90}
  repeat: 1
  cost:
    inclination: 1.0
    toolface: 1.0
    azimuth: 5.0
target:
  kind: weak_limits
  min_redundancy: 2.0
