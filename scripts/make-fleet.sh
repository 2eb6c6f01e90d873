#!/usr/bin/env bash
# Regenerates the small committed fleet data/fleet/ used by configs/batch.yaml:
# eight tools simulated with configs/fleet-tool.yaml (seeds 101-108); tool 6's
# magnetometer x bias is set to 900 nT, so the fleet outlier list has a tool
# to name. Run from anywhere; needs a build (scripts/build.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
incal="$root/build/bin/incal"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for i in 1 2 3 4 5 6 7 8; do
  extra=()
  [ "$i" = 6 ] && extra=(--set "truth.values={B_Bx: 900.0}")
  "$incal" simulate "$root/configs/fleet-tool.yaml" --seed $((100 + i)) --out "$tmp/$i" "${extra[@]}" >/dev/null
  cp "$tmp/$i/stand.csv" "$root/data/fleet/MWD-10$i.csv"
  cp "$tmp/$i/truth.yaml" "$root/data/fleet/MWD-10$i.truth.yaml"
done
echo "wrote data/fleet/MWD-101..108.csv and their truth"
