#!/usr/bin/env bash
# Quick start: install dependencies, build, and fit the bundled example
# stand dataset with the founding model (linear21 + gauss-newton).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
"$root/build/bin/incal" fit "$root/configs/fit.yaml" --out "$root/out/example"
