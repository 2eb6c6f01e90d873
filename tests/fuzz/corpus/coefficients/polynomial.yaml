# incal calibration coefficients
format_version: 2
incal_version: 0.2.0
status: converged
model:
  plugin: polynomial
  options:
    {}
constants:
  norm_g: 20000.383214051304
  norm_b: 24982.072187091057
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
  - {name: K_Gx, value: 0.99909335742410543, sigma: 5.7086917916015579e-05, kind: scale, unit: g per raw unit}
  - {name: K_Gy, value: 1.0002605894161152, sigma: 5.7308605435917791e-05, kind: scale, unit: g per raw unit}
  - {name: K_Gz, value: 1.000211888264027, sigma: 6.162236578204456e-05, kind: scale, unit: g per raw unit}
  - {name: B_Gx, value: -0.00045984531421809416, sigma: 1.7434993760219161e-05, kind: bias, unit: g}
  - {name: B_Gy, value: 8.1873465169370003e-05, sigma: 1.744253989715944e-05, kind: bias, unit: g}
  - {name: B_Gz, value: 0.00047906833145170677, sigma: 1.9549819267943005e-05, kind: bias, unit: g}
  - {name: K_Bx, value: 49980.319414076235, sigma: 7.0105830428257088, kind: scale, unit: nT per raw unit}
  - {name: K_By, value: 50054.115063464487, sigma: 7.0533215191525196, kind: scale, unit: nT per raw unit}
  - {name: K_Bz, value: 49970.224732697818, sigma: 7.078288290462007, kind: scale, unit: nT per raw unit}
  - {name: B_Bx, value: -58.269376908839007, sigma: 2.3364596218996252, kind: bias, unit: nT}
  - {name: B_By, value: 26.163706202310525, sigma: 2.3354763000808929, kind: bias, unit: nT}
  - {name: B_Bz, value: 27.796057863972834, sigma: 2.5609628470450678, kind: bias, unit: nT}
  - {name: Qg1, value: -0.0022435287397003958, sigma: 2.391131899007038e-05, kind: angle, unit: rad}
  - {name: Qg2, value: 0.0021223358787107239, sigma: 2.3894098060368767e-05, kind: angle, unit: rad}
  - {name: Qg3, value: -0.0044344328891327807, sigma: 2.3896321069536734e-05, kind: angle, unit: rad}
  - {name: Qb1, value: -0.00032945939590626929, sigma: 7.7705324728615812e-05, kind: angle, unit: rad}
  - {name: Qb2, value: -0.0021978341548729526, sigma: 7.7974020853560465e-05, kind: angle, unit: rad}
  - {name: Qb3, value: -0.0013433187365641224, sigma: 8.2777959765558814e-05, kind: angle, unit: rad}
  - {name: Qr4, value: -0.0033312191971412268, sigma: 5.8350465604118956e-05, kind: angle, unit: rad}
  - {name: Qr5, value: 0.0039645316817356786, sigma: 5.1317962249922555e-05, kind: angle, unit: rad}
  - {name: Qr6, value: -0.0054415631595020764, sigma: 5.1336630738811933e-05, kind: angle, unit: rad}
  - {name: C2_Gx, value: -2.4324464949292882e-05, sigma: 4.1901277214353554e-05, kind: nonlinear, unit: g}
  - {name: C2_Gy, value: 3.2252583546982961e-05, sigma: 4.2079518950572417e-05, kind: nonlinear, unit: g}
  - {name: C2_Gz, value: -1.8794719743975113e-05, sigma: 3.4315121562885537e-05, kind: nonlinear, unit: g}
  - {name: C2_Bx, value: -3.1511643460883776, sigma: 5.6200605226474369, kind: nonlinear, unit: nT}
  - {name: C2_By, value: 2.7619232425405542, sigma: 5.5713454106294744, kind: nonlinear, unit: nT}
  - {name: C2_Bz, value: -8.7172924978649178, sigma: 5.0500722819337245, kind: nonlinear, unit: nT}
  - {name: C3_Gx, value: -2.5387785173335857e-05, sigma: 8.5064057183110918e-05, kind: nonlinear, unit: g}
  - {name: C3_Gy, value: -0.00013343259235156071, sigma: 8.5856637407807104e-05, kind: nonlinear, unit: g}
  - {name: C3_Gz, value: 6.5642796003789188e-05, sigma: 7.7922349815282837e-05, kind: nonlinear, unit: g}
  - {name: C3_Bx, value: 7.9526423352004221, sigma: 11.085458234160818, kind: nonlinear, unit: nT}
  - {name: C3_By, value: 21.49934594798491, sigma: 11.073632724947846, kind: nonlinear, unit: nT}
  - {name: C3_Bz, value: 19.992325861272132, sigma: 10.115899290633608, kind: nonlinear, unit: nT}
