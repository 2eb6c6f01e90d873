#!/usr/bin/env bash
# Regenerates benchmarks/RESULTS.md and its result files for this machine:
#   bash scripts/bench-results.sh [MACHINE-NAME]
# It builds (Release), runs the speed benchmarks (3 repetitions, medians) and
# the benchmark suite (benchmarks/suite.yaml, one job so times are clean),
# and benchmarks/end_to_end.sh, keeps their results as
# benchmarks/results/MACHINE-{speed.json,suite.json,end-to-end.txt} and writes
# RESULTS.md from them. Takes several minutes on two cores; needs Debian's
# python3-numpy for the end-to-end reference figure.
set -euo pipefail
cd "$(dirname "$0")/.."
machine="${1:-$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //; s/([^)]*)//g; s/ \+/-/g; s/-CPU.*//; s/-Processor//' | tr 'A-Z' 'a-z')-$(nproc)cpu}"
bash scripts/build.sh
mkdir -p benchmarks/results out
speed="benchmarks/results/${machine}-speed.json"
suite="benchmarks/results/${machine}-suite.json"
build/bin/incal bench benchmarks/suite.yaml --jobs 1 --out out/bench-results --quiet
cp out/bench-results/bench.json "$suite"
build/bin/incal_benchmarks --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="$speed" --benchmark_out_format=json > /dev/null
end_to_end="benchmarks/results/${machine}-end-to-end.txt"
bash benchmarks/end_to_end.sh > "$end_to_end"
/usr/bin/python3 scripts/results_md.py "$speed" "$suite" out/bench-results/bench.md \
  "bash scripts/bench-results.sh ${machine}" "$end_to_end" > benchmarks/RESULTS.md
echo "wrote benchmarks/RESULTS.md, $speed, $suite"
