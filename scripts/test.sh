#!/usr/bin/env bash
# Install dependencies, build, and run the whole test suite under ctest, then
# the sanitizer jobs (ASan + UBSan over the whole suite, TSan over the
# concurrency tests) and a bounded fuzzing run of every harness, with the
# docs check (scripts/check_docs.py) after the suite. This is what CI runs.
# INCAL_TEST_QUICK=1 runs the ctest suite and the docs check only.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)"
echo "== docs (scripts/check_docs.py: runnable blocks, config keys, --help flags)"
/usr/bin/python3 "$root/scripts/check_docs.py" --build "$root/build"
if [ "${INCAL_TEST_QUICK:-0}" != "1" ]; then
  echo "== sanitizers (scripts/sanitizers.sh)"
  bash "$root/scripts/sanitizers.sh"
  echo "== fuzzing (scripts/fuzz.sh, ${FUZZ_SECONDS:-20} s per harness)"
  bash "$root/scripts/fuzz.sh"
fi
