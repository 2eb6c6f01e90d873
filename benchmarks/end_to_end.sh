#!/usr/bin/env bash
# End-to-end figures for benchmarks/RESULTS.md ("End to end", "Batch"):
# `incal fit` of 10 000 and 100 000 stations with every output written
# (best of 7, into a new output folder and replacing the previous set),
# against numpy.loadtxt reading the same CSV in the same run; peak memory per
# station; `incal apply` of 1 000 000 rows; `incal batch` fits per second of
# 200-station datasets with 1 and 2 jobs; the reference-free fit of imu_tk's
# recording. Needs a Release build
# (scripts/build.sh); numpy (Debian python3-numpy) for the reference figure.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
incal="$root/build/bin/incal"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
wall_rss() { /usr/bin/time -f "%e %M" "$@" 2>&1 >/dev/null | tail -1; }  # seconds, KB
# The same with perf_counter's wall time: time(1) counts in 10 ms steps, a
# tenth of a batch's half second.
wall_rss_precise() {
  /usr/bin/python3 - "$@" <<'PY'
import os, subprocess, sys, time
t = time.perf_counter()
p = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL)
_, status, usage = os.wait4(p.pid, 0)
print("%.3f %d" % (time.perf_counter() - t, usage.ru_maxrss))
sys.exit(1 if status else 0)
PY
}

fit_config() {  # csv
  printf 'dataset: {path: %s}\nreference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\nmodel: {plugin: linear21}\nsolver: {plugin: gauss-newton}\nevaluation: {holdout: {every: 5}}\n' "$1"
}
# fit_times RUNS OUT_DIR CMD...: the best wall time (perf_counter, not
# time(1)'s 10 ms steps) of RUNS runs into a new output folder (removed
# before each run, outside the timing), the best of RUNS runs replacing the
# previous set (whose files the run unlinks), alternated so that both see
# the same load, and the largest peak RSS (KB).
fit_times() {
  /usr/bin/python3 - "$@" <<'PY'
import os, shutil, subprocess, sys, time
runs, out, cmd = int(sys.argv[1]), sys.argv[2], sys.argv[3:]
best, rss = {"fresh": 1e9, "replace": 1e9}, 0
for _ in range(runs):
    for mode in ("fresh", "replace"):
        if mode == "fresh": shutil.rmtree(out, ignore_errors=True)
        t = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
        _, status, usage = os.wait4(p.pid, 0)
        best[mode] = min(best[mode], time.perf_counter() - t)
        rss = max(rss, usage.ru_maxrss)
        if status != 0: sys.exit("failed: " + " ".join(cmd))
print("%.3f %.3f %d" % (best["fresh"], best["replace"], rss))
PY
}
numpy_best() {  # csv: numpy.loadtxt's best of 5
  /usr/bin/python3 -c "
import time, numpy as np
best = 1e9
for _ in range(5):
    t = time.perf_counter(); np.loadtxt('$1', delimiter=',', skiprows=1, usecols=range(1, 10)); best = min(best, time.perf_counter() - t)
print('%.3f' % best)"
}
echo "stations  csv_MB  numpy_loadtxt_s  incal_fit_s(new set)  ratio  incal_fit_s(replacing a set)  ratio  peak_rss_MB"
declare -A peak
for n in 10000 100000; do
  "$incal" simulate "$root/configs/simulate.yaml" --out "s$n" --set schedule.kind=random --set schedule.count=$n >/dev/null
  fit_config "s$n/stand.csv" > "fit$n.yaml"
  # numpy's best before and after incal's runs: the ratio is against its fastest.
  np="-"
  have_numpy=$(/usr/bin/python3 -c "import numpy" 2>/dev/null && echo 1 || echo 0)
  [ "$have_numpy" = 1 ] && np=$(numpy_best "s$n/stand.csv")
  read -r fresh replace rss < <(fit_times 7 "out$n" "$incal" fit "fit$n.yaml" --out "out$n" --quiet)
  [ "$have_numpy" = 1 ] && np=$(python3 -c "print(min($np, $(numpy_best "s$n/stand.csv")))")
  mb=$(python3 -c "import os; print('%.1f' % (os.path.getsize('s$n/stand.csv') / 1e6))")
  ratio() { [ "$np" = "-" ] && echo "-" || python3 -c "print('%.1f' % ($1 / $np))"; }
  echo "$n  $mb  $np  $fresh  $(ratio "$fresh")  $replace  $(ratio "$replace")  $((rss / 1024))"
  peak[$n]=$rss
done
echo "peak memory per station beyond a constant (10 000 -> 100 000): $(( (peak[100000] - peak[10000]) * 1024 / 90000 )) B"

echo
echo "apply of 1 000 000 rows"
"$incal" simulate "$root/configs/simulate.yaml" --out s1m --set schedule.kind=random --set schedule.count=1000000 >/dev/null
for j in 1 2; do
  best=1e9
  for _ in 1 2 3; do
    read -r t m < <(wall_rss "$incal" apply --coefficients out100000/coefficients.yaml --data s1m/stand.csv --out applied.csv --jobs $j)
    best=$(python3 -c "print(min($best, $t))")
  done
  python3 -c "import os; mb = os.path.getsize('s1m/stand.csv') / 1e6; print('  --jobs $j: %.0f MB in %s s (best of 3): %.0f MB/s, peak %d MB' % (mb, '$best', mb / $best, $m / 1024))"
done

echo
echo "batch of 480 datasets of 192 stations, all outputs"
mkdir -p fleet
for i in $(seq 1 40); do
  "$incal" simulate "$root/configs/fleet-tool.yaml" --seed $i --out "t$i" --set 'schedule.azimuth_deg=[0,90,180,270]' >/dev/null
  for r in $(seq 1 12); do cp "t$i/stand.csv" "fleet/t${r}_$i.csv"; done
done
fit_config fleet/t1_1.csv > fleetfit.yaml
printf 'base: fleetfit.yaml\ndatasets: {glob: fleet/*.csv}\n' > batch.yaml
for j in 1 2; do  # best of 3, each into a new output folder (a rerun would resume)
  best=1e9; m=0
  for _ in 1 2 3; do
    rm -rf "b$j"
    read -r t m < <(wall_rss_precise "$incal" batch batch.yaml --out "b$j" --jobs $j --quiet)
    best=$(python3 -c "print(min($best, $t))")
  done
  python3 -c "print('  --jobs $j: %.3f s (best of 3), %.0f fits/s, peak %d MB' % ($best, 480 / $best, $m / 1024))"
done

echo
echo "imu_tk's Xsens recording (51 175 samples): static detection and 9 candidate fits, every output"
best=1e9; rss=0
for _ in 1 2 3; do
  read -r t m < <(wall_rss "$incal" fit "$root/configs/imu_tk_xsens.yaml" --out imu --quiet)
  best=$(python3 -c "print(min($best, $t))"); rss=$m
done
echo "  best of 3: $best s wall, peak $((rss / 1024)) MB"

echo
echo "where a fit of 100 000 stations spends its time, stage by stage in one process (incal_pipeline_bench)"
"$root/build/bin/incal_pipeline_bench" 100000 5 | sed 's/^/  /'
