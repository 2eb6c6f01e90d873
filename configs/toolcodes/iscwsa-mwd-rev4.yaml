# ISCWSA MWD tool code, revision 4 (2015): the sensor terms and their 1-sigma
# magnitudes, for incal's calibration certificate (docs/certificate.md).
#
# Source: the ISCWSA MWD error model, revision 4, as published by the
# Industry Steering Committee on Wellbore Survey Accuracy; framework and
# weighting functions from H. S. Williamson, "Accuracy Prediction for
# Directional Measurement While Drilling", SPE 67616, SPE Drilling &
# Completion 15(4), 2000. The magnitudes below are the revision's sensor
# terms: the x/y terms (ABXY-TI1S/TI2S, ASXY-TI1S/TI2S/TI3S, MBXY-TI1S/TI2S,
# MSXY-TI1S/TI2S/TI3S) apply to each of x and y, which a calibration stand
# separates.
#
# Not sensor calibration terms, so not here: axial magnetic interference
# (AMIL, 300 nT), BHA sag, tool-to-borehole misalignment, declination and
# reference-field errors, depth terms. The model has no magnetometer-to-
# accelerometer misalignment term: MMX, MMY, MMZ default to 0.02 deg
# (multi-station-analysis practice, about 0.00035 rad) unless given.
name: ISCWSA MWD rev 4
source: "ISCWSA MWD error model revision 4 (2015); Williamson, SPE 67616 (2000)"
terms:
  ABX: {sigma: 0.004, unit: m/s2}
  ABY: {sigma: 0.004, unit: m/s2}
  ABZ: {sigma: 0.004, unit: m/s2}
  ASX: {sigma: 0.0005}
  ASY: {sigma: 0.0005}
  ASZ: {sigma: 0.0005}
  MBX: {sigma: 70, unit: nT}
  MBY: {sigma: 70, unit: nT}
  MBZ: {sigma: 70, unit: nT}
  MSX: {sigma: 0.0016}
  MSY: {sigma: 0.0016}
  MSZ: {sigma: 0.0016}
