# incal compare configs/paper-comparison.yaml
# The founding paper's comparison: the traditional stepwise fit against the
# joint fit of all 21 coefficients (linear21, Gauss-Newton), on a simulated
# stand resembling the paper's (configs/paper-stand.yaml). The printed table
# is the paper's: sigma = sqrt(sum(err^2)/n) of DEV and RB, plus AZIM, on
# validation stations. Keys in docs/compare.md.
base: paper-fit.yaml
variants:
  - {name: stepwise, set: {strategy: stepwise}}
  - {name: joint, set: {strategy: joint}}
validation: {kind: kfold, k: 4, seed: 1}
output: {dir: ../out/paper-comparison}
