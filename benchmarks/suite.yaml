# incal bench benchmarks/suite.yaml [--quick] [--jobs N] [--plugin-path DIR]
# The standard scenarios x contestants (docs/bench.md). Each scenario is a
# simulated stand family: every one of `tools` tools gets its own truth
# (drawn from the scenario's seed and the tool's index) and its own noise.
# Each contestant is fitted on each tool like `incal fit`, with a quarter of
# the stations held out for accuracy. Add a contestant for your own plugin
# (--plugin-path DIR) and it enters every scenario's leaderboard.
tools: 20
quick_tools: 3
seed: 1
holdout_fraction: 0.25
output:
  dir: ../out/bench

contestants:
  - {name: linear21/gauss-newton, model: {plugin: linear21}, solver: {plugin: gauss-newton}}
  - {name: linear21/ceres-lm, model: {plugin: linear21}, solver: {plugin: ceres-lm}}
  - {name: linear21/ipopt, model: {plugin: linear21}, solver: {plugin: ipopt}}
  - {name: linear21/stepwise, model: {plugin: linear21}, solver: {plugin: gauss-newton}, strategy: stepwise}
  - {name: linear21+cauchy/gauss-newton, model: {plugin: linear21}, solver: {plugin: gauss-newton},
     objective: {loss: {kind: cauchy, scale: 3.0}}}
  - {name: full-matrix/gauss-newton, model: {plugin: full-matrix}, solver: {plugin: gauss-newton}}
  - {name: polynomial3/gauss-newton, model: {plugin: polynomial, options: {order: 3}}, solver: {plugin: gauss-newton}}
  # - {name: mine, model: {plugin: my-model}, solver: {plugin: ceres-lm}, scenarios: all}   # enters every scenario

scenarios:
  - name: paper-lab-stand
    description: >-
      The founding paper's lab stand: 7 inclinations x 8 toolfaces at only 2 azimuths (40 and 80
      deg), installation errors within about 1 deg, 0.05 deg stand setting noise.
    contestants: [linear21/gauss-newton, linear21/ceres-lm, linear21/stepwise, full-matrix/gauss-newton]
    simulate:
      seed: 2012
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: linear21}
      truth: {draw: {accel_bias_ms2: 0.01, accel_scale_ppm: 2000, mag_bias_nT: 150, mag_scale_ppm: 3000, angle_deg: 0.3}}
      schedule: {kind: grid, inclination_deg: [5, 20, 35, 50, 65, 80, 95], toolface_deg: [0, 45, 90, 135, 180, 225, 270, 315], azimuth_deg: [40, 80]}
      noise: {gravity: 2.0e-4, magnetic: 40.0, stand_deg: 0.05}

  - name: full-stand
    description: >-
      A full stand: 7 inclinations x 8 toolfaces x 4 azimuths (224 positions), sensor noise only.
    contestants: [linear21/gauss-newton, linear21/ceres-lm, linear21/ipopt, linear21/stepwise, full-matrix/gauss-newton, polynomial3/gauss-newton]
    simulate:
      seed: 101
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: linear21}
      noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.0}

  - name: sparse-stand
    description: >-
      A sparse stand: 12 positions (inclinations 30, 90, 150 x toolfaces 0, 90, 180, 270 at azimuth
      45), about the fewest that determine linear21's 21 coefficients.
    contestants: [linear21/gauss-newton, linear21/ceres-lm, full-matrix/gauss-newton]
    simulate:
      seed: 202
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: linear21}
      schedule: {kind: grid, inclination_deg: [30, 90, 150], toolface_deg: [0, 90, 180, 270], azimuth_deg: [45], repeat: 2}
      noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.0}

  - name: near-vertical
    description: >-
      Near-vertical heavy: four of five inclinations within 10 deg of vertical (2, 5, 8, 10 and 90
      deg), where toolface and azimuth are poorly conditioned.
    contestants: [linear21/gauss-newton, linear21/ceres-lm, full-matrix/gauss-newton]
    simulate:
      seed: 303
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: linear21}
      schedule: {kind: grid, inclination_deg: [2, 5, 8, 10, 90], toolface_deg: [0, 45, 90, 135, 180, 225, 270, 315], azimuth_deg: [0, 90, 180, 270]}
      noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.0}

  - name: nonlinear-truth
    description: >-
      Sensors with a cubic response (polynomial order 3 truth, 300 ppm terms) on a full random stand
      of 300 attitudes: a linear model cannot reach the floor.
    contestants: [linear21/gauss-newton, polynomial3/gauss-newton, full-matrix/gauss-newton]
    simulate:
      seed: 404
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: polynomial, options: {order: 3}}
      truth: {draw: {nonlinear_ppm: 300}}
      schedule: {kind: random, count: 300}
      noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.0}

  - name: full-matrix-truth
    description: >-
      A full-matrix truth (scale, non-orthogonality and an installation rotation per triad) on the
      full stand.
    contestants: [linear21/gauss-newton, full-matrix/gauss-newton]
    simulate:
      seed: 505
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: full-matrix}
      noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.0}

  - name: hot-cold-tumbles
    description: >-
      The full stand at 5, 45 and 85 degC with a truth that drifts linearly with temperature; every
      contestant fits temperature terms of order 1.
    contestants: [linear21/gauss-newton, linear21/ceres-lm]
    fit: {model: {temperature: {order: 1, reference_c: 25.0}}}
    simulate:
      seed: 606
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: linear21}
      temperature: {values_c: [5, 45, 85], order: 1, reference_c: 25.0}
      noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.0}

  - name: mis-set-stations
    description: >-
      The full stand with 6 stations set 10 deg off in toolface: without and with a robust loss.
    contestants: [linear21/gauss-newton, linear21+cauchy/gauss-newton, linear21/stepwise]
    baseline: {objective: {loss: {kind: cauchy, scale: 3.0}}}   # the floor: the truth model, robust
    # Without a loss such a fit fails (exit 1, naming the stations); the limit is lifted here so
    # that the benchmark measures what the outliers do to a fit that ignores them.
    fit: {evaluation: {max_normalised_residual: none}}
    simulate:
      seed: 707
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: linear21}
      outliers: {count: 6, toolface_deg: 10}
      noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.0}

  - name: poor-start
    description: >-
      The full stand, each solver started from a perturbed initial guess (scales 5% off, biases 5%
      of the field, angles 0.05 rad, drawn per tool) with the exact rotation so the problem is not
      linear.
    contestants: [linear21/gauss-newton, linear21/ceres-lm, linear21/ipopt]
    start_perturbation: 0.05
    fit: {model: {options: {rotation: exact}}}
    simulate:
      seed: 808
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: linear21, options: {rotation: exact}}
      noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.0}
