#!/usr/bin/env bash
# The sanitizer jobs: the whole test suite built with AddressSanitizer +
# UndefinedBehaviorSanitizer (build-asan/), and the concurrency tests with
# ThreadSanitizer (build-tsan/). Any report fails the run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc)"
configure() {  # dir sanitizers
  cmake -S "$root" -B "$root/$1" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DINCAL_SANITIZE="$2" \
    -DINCAL_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$root/$1" -j "$jobs"
}
# handle_segv=0: the plugin probe test makes a child process fault on
# purpose and checks that the parent sees the signal.
export ASAN_OPTIONS="detect_leaks=1:handle_segv=0:abort_on_error=0:exitcode=86"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizer/lsan.supp"
configure build-asan "address,undefined"
ctest --test-dir "$root/build-asan" --output-on-failure -j "$jobs"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tests/sanitizer/tsan.supp"
configure build-tsan "thread"
ctest --test-dir "$root/build-tsan" --output-on-failure -j "$jobs" -R "Concurrency|ConcurrentFits|Compare\.|Batch\.|Bench\.|ApplyStream\.|Design\.|RateBadInput\."
