#!/usr/bin/env bash
# Configures and builds incal out of tree in build/ (Release, Ninja).
# Extra arguments go to cmake, e.g. -DINCAL_NATIVE=ON.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$root/build" -j "$(nproc)"
