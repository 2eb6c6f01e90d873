#!/usr/bin/env python3
"""Two builds of incal compared run for run, so that both see the same load
(this VM's speed drifts by a quarter within minutes):

    python3 benchmarks/ab.py ROUNDS BUILD_A BUILD_B   # e.g. 9 /tmp/old/build build

Each round runs, for each build in turn: `incal fit` of 100 000 stations into
a new output folder and replacing the previous set, and `incal batch` of 480
datasets of 192 stations on 2 jobs. Prints the best and the median of each,
with numpy.loadtxt's best on the same CSV when numpy is there.
"""
import os, shutil, subprocess, sys, tempfile, time

rounds, builds = int(sys.argv[1]), sys.argv[2:]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
work = tempfile.mkdtemp(prefix="incal-ab-")
incal = [os.path.join(os.path.abspath(b), "bin", "incal") for b in builds]


def run(cmd):
    t = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, _ = os.wait4(p.pid, 0)
    if status != 0:
        sys.exit("failed: " + " ".join(cmd))
    return time.perf_counter() - t


def simulate(out, *extra):
    run([incal[0], "simulate", *extra, "--out", out])


try:
    os.chdir(work)
    simulate("s", os.path.join(root, "configs/simulate.yaml"), "--set", "schedule.kind=random",
             "--set", "schedule.count=100000")
    fit = "dataset: {path: %s}\nreference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\n" \
          "model: {plugin: linear21}\nsolver: {plugin: gauss-newton}\nevaluation: {holdout: {every: 5}}\n"
    open("fit.yaml", "w").write(fit % "s/stand.csv")
    os.mkdir("fleet")
    for i in range(1, 41):
        simulate("t%d" % i, os.path.join(root, "configs/fleet-tool.yaml"), "--seed", str(i),
                 "--set", "schedule.azimuth_deg=[0,90,180,270]")
        for r in range(1, 13):
            shutil.copy("t%d/stand.csv" % i, "fleet/t%d_%d.csv" % (r, i))
    open("fleetfit.yaml", "w").write(fit % "fleet/t1_1.csv")
    open("batch.yaml", "w").write("base: fleetfit.yaml\ndatasets: {glob: fleet/*.csv}\n")
    times = {}
    for _ in range(rounds):
        for k, b in enumerate(incal):
            shutil.rmtree("fit%d" % k, ignore_errors=True)
            times.setdefault((k, "fit, new folder"), []).append(run([b, "fit", "fit.yaml", "--out", "fit%d" % k, "--quiet"]))
            times.setdefault((k, "fit, replacing"), []).append(run([b, "fit", "fit.yaml", "--out", "fit%d" % k, "--quiet"]))
            shutil.rmtree("batch%d" % k, ignore_errors=True)
            times.setdefault((k, "batch, 2 jobs"), []).append(
                run([b, "batch", "batch.yaml", "--out", "batch%d" % k, "--jobs", "2", "--quiet"]))
    best = None
    try:
        import numpy as np
        for _ in range(5):
            t = time.perf_counter()
            np.loadtxt("s/stand.csv", delimiter=",", skiprows=1, usecols=range(1, 10))
            best = min(best or 1e9, time.perf_counter() - t)
        print("numpy.loadtxt of the 100 000-station CSV: best %.3f s" % best)
    except ImportError:
        pass
    for (k, what), t in sorted(times.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        t = sorted(t)
        extra = " (%.0f fits/s)" % (480 / t[0]) if what.startswith("batch") else \
                (" (%.2fx numpy)" % (t[0] / best) if best else "")
        print("%-16s %-40s best %.3f s%s, median %.3f s" % (what, builds[k], t[0], extra, t[len(t) // 2]))
finally:
    shutil.rmtree(work, ignore_errors=True)
