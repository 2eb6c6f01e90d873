#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang-14, ASan + UBSan) in build-fuzz/ and
# runs each for FUZZ_SECONDS (default 20) from the committed seed corpus
# (tests/fuzz/corpus/), failing on any crash, leak, sanitizer report or
# escaped exception. A longer run: FUZZ_SECONDS=1800 bash scripts/fuzz.sh
# (docs/reliability.md records the figures).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"
seconds="${FUZZ_SECONDS:-20}"
runs="${FUZZ_RUNS:--1}"          # FUZZ_RUNS=10000000: stop after that many executions instead
[ "$runs" != "-1" ] && seconds=0
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DINCAL_FUZZ=ON -DINCAL_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" >/dev/null
declare -A corpus=([csv]=csv [config]=config [coefficients]=coefficients [plugin_description]=plugin [number_text]=number)
status=0
for h in ${FUZZ_HARNESSES:-csv config coefficients plugin_description number_text}; do
  work="$build/corpus-$h"
  mkdir -p "$work"
  cp -n "$root/tests/fuzz/corpus/${corpus[$h]}/"* "$work/" 2>/dev/null || true
  log="$build/fuzz_$h.log"
  if ASAN_OPTIONS=detect_leaks=1 "$build/bin/fuzz_$h" -max_total_time="$seconds" -runs="$runs" -max_len=4096 \
      -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/crash-$h-" "$work" \
      >"$log" 2>&1; then
    execs=$(grep -E "stat::number_of_executed_units" "$log" | awk '{print $2}')
    took=$(grep -E "Done [0-9]+ runs in" "$log" | sed -E 's/.*in ([0-9]+) second.*/\1/')
    echo "fuzz $h: ${execs:-?} executions in ${took:-$seconds} s, no crash"
  else
    echo "fuzz $h: FAILED (log: $log)"; tail -40 "$log"; status=1
  fi
done
exit $status
