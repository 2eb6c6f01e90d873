# incal compare configs/compare.yaml
# Compares correction models, solvers and strategies on the bundled example
# with 5-fold cross-validation. Paths are relative to this file; every key is
# described in docs/compare.md and unknown keys are errors.
base: fit.yaml                # a fit config: dataset, reference, objective, evaluation
# datasets: [../data/example/stand.csv]   # default: the base's dataset
variants:                     # each a name and --set-style overrides of the base
  - {name: linear21 stepwise, set: {strategy: stepwise}}
grid:                         # the cartesian product, named automatically (model/solver)
  model: [{plugin: linear21}, {plugin: full-matrix}, {plugin: polynomial, options: {order: 3}}]
  solver: [gauss-newton, ceres-lm]
validation: {kind: kfold, k: 5, seed: 1}
# or {kind: holdout} (the base's evaluation.holdout), {kind: leave-one-inclination-out},
#    {kind: leave-toolface-sector-out, sector_deg: 90}, {kind: leave-group-out, column: run},
#    {kind: none}; the leave-*-out kinds hold whole stand positions out and so reveal extrapolation
# coverage: {inclination_deg: 10, toolface_deg: 30, azimuth_deg: 30, input_margin: 0.05,
#            qc: {gravity: 0.003, field: 0.006, dip_deg: 0.45}, schedule: positions.csv}
# rank_by: val_rms_azi        # a numeric column of comparison.csv; smaller is better
# significance: {resamples: 1000, seed: 1, level: 0.95, negligible_deg: 1.0e-6}
#                             # the paired bootstrap of each variant's difference from the best
output:
  dir: ../out/compare         # or --out DIR
