#!/usr/bin/env bash
# Regenerates the small committed fleet data/fleet/ used by configs/batch.yaml:
# eight tools simulated with configs/fleet-tool.yaml (seeds 101-108); tools
# 5-8 on a second stand where the field is 48 500 nT at 58.5 deg dip (the
# manifest says so per tool), and tool 6's magnetometer x bias set to 900 nT,
# so the fleet outlier list has a tool to name. Run from anywhere; needs a
# build (scripts/build.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
incal="$root/build/bin/incal"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for i in 1 2 3 4 5 6 7 8; do
  extra=()
  [ "$i" -ge 5 ] && extra=(--set reference.field_nT=48500 --set reference.dip_deg=58.5)
  [ "$i" = 6 ] && extra+=(--set "truth.values={B_Bx: 900.0}")
  "$incal" simulate "$root/configs/fleet-tool.yaml" --seed $((100 + i)) --out "$tmp/$i" "${extra[@]}" >/dev/null
  cp "$tmp/$i/stand.csv" "$root/data/fleet/MWD-10$i.csv"
  cp "$tmp/$i/truth.yaml" "$root/data/fleet/MWD-10$i.truth.yaml"
done
echo "wrote data/fleet/MWD-101..108.csv and their truth"
