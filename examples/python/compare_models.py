#!/usr/bin/env python3
"""Compare correction models in Python: simulate a stand, fit linear21,
full-matrix and a cubic polynomial with held-out stations, print a table and
save the held-out DEV/RB/AZIM error histograms (docs/python.md).

    PYTHONPATH=build/python python3 examples/python/compare_models.py --out errors.png
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt

import incal

HERE = os.path.dirname(os.path.abspath(__file__))
SIMULATE = os.path.join(HERE, "..", "..", "configs", "simulate.yaml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="model-errors.png", help="the figure (PNG)")
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args()

    # A stand of 300 random attitudes with sensors whose response is slightly cubic.
    data, truth = incal.simulate(SIMULATE, seed=args.seed, model={"plugin": "polynomial", "options": {"order": 3}},
                                 schedule={"kind": "random", "count": 300},
                                 truth={"draw": {"nonlinear_ppm": 300}})
    config = {"reference": {"gravity": 1.0, "field_nT": 50000.0, "dip_deg": 60.0},
              "solver": {"plugin": "gauss-newton"},
              "evaluation": {"holdout": {"fraction": 0.25, "seed": 1}}}
    models = {"linear21": {"plugin": "linear21"},
              "full-matrix": {"plugin": "full-matrix"},
              "polynomial order 3": {"plugin": "polynomial", "options": {"order": 3}}}
    results = {name: incal.fit(data, config, model=m) for name, m in models.items()}

    print(f"{'model':<20} {'status':<10} {'coeffs':>6}  held-out rms (deg):  DEV      RB       AZIM")
    for name, r in results.items():
        h = r.angles["after"]["holdout"]
        print(f"{name:<20} {r.status:<10} {len(r.coefficients):>6}  {'':<20}"
              f"{h['inc']['rms']:.4f}   {h['tf']['rms']:.4f}   {h['azi']['rms']:.4f}")

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.5))
    for ax, (column, label) in zip(axes, [("d_inc", "DEV"), ("d_tf", "RB"), ("d_azi", "AZIM")]):
        for name, r in results.items():
            s = r.stations
            held = s[s["split"] == "holdout"][column].dropna()
            ax.hist(held, bins=25, histtype="step", label=name)
        ax.set_title(f"held-out {label} error")
        ax.set_xlabel("deg")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
