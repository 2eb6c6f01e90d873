#!/usr/bin/env bash
# Installs incal's build dependencies from Debian 12 packages. Idempotent:
# prints nothing and changes nothing when everything is already present.
set -euo pipefail
packages=(cmake g++ ninja-build ccache pkg-config libeigen3-dev libyaml-cpp-dev libceres-dev
          coinor-libipopt-dev libgtest-dev libbenchmark-dev clang-14 libfuzzer-14-dev
          chromium poppler-utils  # report.html rendered in a test; certificate.pdf printed, its text checked
          libsqlite3-dev sqlite3  # the calibration history database (docs/history.md); sqlite3 for tests and users
          pybind11-dev python3-dev python3-numpy python3-pandas python3-pytest python3-matplotlib  # the Python API
          python3-yaml)  # scripts/check_docs.py
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
