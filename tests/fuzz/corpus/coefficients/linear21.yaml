# incal calibration coefficients
format_version: 2
incal_version: 0.2.0
status: converged
model:
  plugin: linear21
  options:
    {}
constants:
  {}
reference:
  gravity: 1
  field_nT: 50000
  dip_deg: 60
  declination_deg: 0
input:
  axes: [x, y, z]
  columns:
    {}
  min_inclination_deg: 5
parameters:
  - {name: K_Gx, value: 4.9952930431441574e-05, sigma: 1.1917454647787498e-09, kind: scale, unit: g per raw unit}
  - {name: K_Gy, value: 5.0008039069410067e-05, sigma: 1.1938432357543651e-09, kind: scale, unit: g per raw unit}
  - {name: K_Gz, value: 5.0012101138601585e-05, sigma: 9.6657699021632988e-10, kind: scale, unit: g per raw unit}
  - {name: B_Gx, value: -0.0004667967239305287, sigma: 1.2711563278132022e-05, kind: bias, unit: g}
  - {name: B_Gy, value: 9.0644986160471895e-05, sigma: 1.2711683368447313e-05, kind: bias, unit: g}
  - {name: B_Gz, value: 0.00047092417772884223, sigma: 1.2711621246313103e-05, kind: bias, unit: g}
  - {name: K_Bx, value: 2.0008292044580305, sigma: 0.00011809666241270535, kind: scale, unit: nT per raw unit}
  - {name: K_By, value: 2.0040990886689247, sigma: 0.00011751859561129329, kind: scale, unit: nT per raw unit}
  - {name: K_Bz, value: 2.0007670107170679, sigma: 0.00010319223362387503, kind: scale, unit: nT per raw unit}
  - {name: B_Bx, value: -59.204021729699292, sigma: 1.6189616435189143, kind: bias, unit: nT}
  - {name: B_By, value: 26.915091583324699, sigma: 1.6189434924556219, kind: bias, unit: nT}
  - {name: B_Bz, value: 24.32192274984628, sigma: 1.6189380261184021, kind: bias, unit: nT}
  - {name: Qg1, value: -0.002243402192396713, sigma: 2.3873148313858546e-05, kind: angle, unit: rad}
  - {name: Qg2, value: 0.0021222236570231342, sigma: 2.3857730173567069e-05, kind: angle, unit: rad}
  - {name: Qg3, value: -0.0044347288812964757, sigma: 2.3857907190874392e-05, kind: angle, unit: rad}
  - {name: Qb1, value: -0.00033073274813976046, sigma: 7.8093964094426592e-05, kind: angle, unit: rad}
  - {name: Qb2, value: -0.0022002675729020098, sigma: 7.8383405270823273e-05, kind: angle, unit: rad}
  - {name: Qb3, value: -0.0013459157274751722, sigma: 8.3199998821508495e-05, kind: angle, unit: rad}
  - {name: Qr4, value: -0.0033316685208127348, sigma: 5.8641818864768469e-05, kind: angle, unit: rad}
  - {name: Qr5, value: 0.0039655932759040929, sigma: 5.1576742551659648e-05, kind: angle, unit: rad}
  - {name: Qr6, value: -0.0054452305571079775, sigma: 5.1577101637666617e-05, kind: angle, unit: rad}
