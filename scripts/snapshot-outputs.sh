#!/usr/bin/env bash
# Writes the outputs of every shipped config into OUT, for a before/after
# comparison of a change that must not change a byte (issue 22's refactor):
#   bash scripts/snapshot-outputs.sh OUT [BUILD]      # BUILD: default build/
#   python3 scripts/same-outputs.py OLD NEW           # equal but for run times
# Runs from a scratch folder linking the project's configs and data, so the
# configs' own output folders are not touched.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$(mkdir -p "$1" && cd "$1" && pwd)"
build="$(cd "${2:-$root/build}" && pwd)"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
for d in configs data benchmarks; do ln -s "$root/$d" "$scratch/$d"; done
cd "$scratch"
incal="$build/bin/incal"
run() {  # name command...: its stdout and stderr, and its exit code
  local name="$1"
  shift
  set +e
  "$@" > "$out/$name.log" 2>&1
  echo "exit $?" >> "$out/$name.log"
  set -e
}
run fit "$incal" fit configs/fit.yaml --out o/fit --jobs 2
run fit-full-matrix "$incal" fit configs/fit.yaml --set model.plugin=full-matrix --out o/fit-full-matrix
run fit-polynomial "$incal" fit configs/fit.yaml --set model.plugin=polynomial --set 'model.options={order: 3}' --out o/fit-polynomial
run fit-stepwise "$incal" fit configs/fit.yaml --set strategy=stepwise --out o/fit-stepwise
run fit-cauchy "$incal" fit configs/fit.yaml --set 'objective.loss={kind: cauchy, scale: 3}' --out o/fit-cauchy
run fit-ceres "$incal" fit configs/fit.yaml --set solver.plugin=ceres-lm --out o/fit-ceres
run fit-ipopt "$incal" fit configs/fit.yaml --set solver.plugin=ipopt --out o/fit-ipopt
run fit-invariant "$incal" fit configs/fit.yaml --set objective.kind=invariant --set 'objective.estimate=[dip]' --out o/fit-invariant
run fit-paper "$incal" fit configs/paper-fit.yaml --out o/fit-paper
run fit-imu-tk "$incal" fit configs/imu_tk_xsens.yaml --out o/fit-imu-tk
run apply "$incal" apply --coefficients o/fit/coefficients.yaml --data data/example/stand.csv --out o/applied.csv
run simulate "$incal" simulate configs/simulate.yaml --out o/simulate
run simulate-paper "$incal" simulate configs/paper-stand.yaml --out o/simulate-paper
run simulate-fleet "$incal" simulate configs/fleet-tool.yaml --out o/simulate-fleet
run compare "$incal" compare configs/compare.yaml --out o/compare --jobs 2
run compare-paper "$incal" compare configs/paper-comparison.yaml --out o/compare-paper
run batch "$incal" batch configs/batch.yaml --out o/batch --jobs 2
run bench "$incal" bench benchmarks/suite.yaml --quick --out o/bench --jobs 2
rm -rf "$out/o"
mv o "$out/o"
echo "wrote $out"
