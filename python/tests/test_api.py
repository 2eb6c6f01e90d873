"""The Python API against the command line: the same numbers, the same errors."""
import concurrent.futures
import json
import os
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest

import incal

SOURCE = os.environ["INCAL_SOURCE_DIR"]
CLI = os.environ["INCAL_CLI"]
CONFIG = os.path.join(SOURCE, "configs", "fit.yaml")
EXAMPLE = os.path.join(SOURCE, "data", "example", "stand.csv")
REFERENCE = {"gravity": 1.0, "field_nT": 50000.0, "dip_deg": 60.0}


def example_frame():
    # round_trip: the same doubles as incal's (correctly rounded) CSV reader
    return pd.read_csv(EXAMPLE, float_precision="round_trip", dtype={"station": str})


@pytest.fixture(scope="module")
def cli_fit(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "out"
    subprocess.run([CLI, "fit", CONFIG, "--out", str(out), "--quiet"], check=True, capture_output=True)
    with open(out / "report.json") as f:
        return out, json.load(f)


def without_times(report):
    report = dict(report)
    report.pop("time_ms")
    return report


def test_fit_of_the_bundled_example_equals_incal_fit_to_the_last_bit(cli_fit, tmp_path):
    out, report = cli_fit
    r = incal.fit(EXAMPLE, CONFIG)
    assert r.status == "converged" and r.exit_code == 0
    mine = r.to_dict()
    assert [c["value"] for c in mine["coefficients"]] == [c["value"] for c in report["coefficients"]]
    assert [c["sigma"] for c in mine["coefficients"]] == [c["sigma"] for c in report["coefficients"]]
    assert without_times(mine) == without_times(report)  # every statistic, as report.json has it
    r.write(tmp_path / "py")
    with open(tmp_path / "py" / "report.json") as f:
        assert json.load(f) == r.to_dict()  # to_dict() is report.json
    for name in ["coefficients.yaml", "stations.csv"]:
        assert (tmp_path / "py" / name).read_bytes() == (out / name).read_bytes(), name
    # The Python views of the same result.
    coefficients = r.coefficients
    assert list(coefficients["name"])[:3] == ["K_Gx", "K_Gy", "K_Gz"]
    assert coefficients["value"].tolist() == [c["value"] for c in report["coefficients"]]
    names, cov = r.covariance
    assert len(names) == 21 and cov.shape == (21, 21)
    assert np.allclose(np.sqrt(np.diag(cov)), coefficients["sigma"].to_numpy(), rtol=1e-12)
    _, corr = r.correlation
    assert np.allclose(np.diag(corr), 1.0)
    stations = r.stations
    assert list(stations.columns) == pd.read_csv(out / "stations.csv").columns.tolist()
    assert len(stations) == 224
    assert r.angles["after"]["holdout"]["azi"]["rms"] == report["angles"]["after"]["holdout"]["azi"]["rms"]
    assert r.cost_history[-1][1] == report["cost_history"][-1][1]
    assert set(r.timings) == {"fit", "total"}


def test_dataframe_and_dict_inputs_equal_csv_input():
    by_csv = incal.fit(EXAMPLE, CONFIG).to_dict()
    df = example_frame()
    by_frame = incal.fit(df, CONFIG).to_dict()
    by_dict = incal.fit({c: df[c].to_numpy() for c in df.columns}, CONFIG).to_dict()
    for other in (by_frame, by_dict):
        assert [c["value"] for c in other["coefficients"]] == [c["value"] for c in by_csv["coefficients"]]
        assert [c["sigma"] for c in other["coefficients"]] == [c["sigma"] for c in by_csv["coefficients"]]
        assert other["angles"] == by_csv["angles"]
    # A config as a dict, with keyword overrides like --set.
    config = {"dataset": {"axes": "iscwsa"}, "reference": REFERENCE, "model": {"plugin": "linear21"},
              "evaluation": {"holdout": {"every": 5}}}
    by_keys = incal.fit(df, config).to_dict()
    assert [c["value"] for c in by_keys["coefficients"]] == [c["value"] for c in by_csv["coefficients"]]
    ceres = incal.fit(df, config, solver={"plugin": "ceres-lm"})
    assert ceres.to_dict()["solver"] == "ceres-lm" and ceres.status == "converged"


def test_bad_data_raises_data_error_naming_the_column():
    df = example_frame()
    with pytest.raises(incal.DataError, match="bz"):
        incal.fit(df.drop(columns=["bz"]), CONFIG)
    nan = df.copy()
    nan.loc[3, "gx"] = np.nan
    with pytest.raises(incal.DataError, match="column 'gx': row 3"):
        incal.fit(nan, CONFIG)
    text = df.copy()
    text["gy"] = text["gy"].astype(str)
    with pytest.raises(incal.DataError, match="column 'gy': dtype object"):
        incal.fit(text, CONFIG)
    ragged = {c: df[c].to_numpy() for c in df.columns}
    ragged["gz"] = ragged["gz"][:-1]
    with pytest.raises(incal.DataError, match="column 'gz': 223 rows"):
        incal.fit(ragged, CONFIG)
    with pytest.raises(incal.DataError, match="shape"):
        incal.fit({"gx": np.zeros((3, 2))}, CONFIG)
    assert issubclass(incal.DataError, incal.Error)


def test_bad_config_raises_config_error_with_the_suggestion():
    config = {"reference": REFERENCE, "model": {"plugin": "linear21"}, "solvr": {"plugin": "gauss-newton"}}
    with pytest.raises(incal.ConfigError, match="did you mean 'solver'"):
        incal.fit(example_frame(), config)
    with pytest.raises(incal.ConfigError, match="max_iteratons"):
        incal.fit(example_frame(), CONFIG, solver={"plugin": "gauss-newton", "options": {"max_iteratons": 3}})
    with pytest.raises(incal.ConfigError, match="no-such-model"):
        incal.fit(example_frame(), CONFIG, model={"plugin": "no-such-model"})


def test_four_threads_give_the_results_of_four_sequential_fits_at_the_same_time():
    frames = [incal.simulate(os.path.join(SOURCE, "configs", "simulate.yaml"), seed=s,
                             schedule={"kind": "random", "count": 20000})[0] for s in (1, 2, 3, 4)]
    t0 = time.perf_counter()
    sequential = [incal.fit(f, CONFIG).to_dict() for f in frames]
    t_sequential = time.perf_counter() - t0

    spans = [None] * 4

    def run(i):
        start = time.perf_counter()
        r = incal.fit(frames[i], CONFIG).to_dict()
        spans[i] = (start, time.perf_counter())
        return r

    t0 = time.perf_counter()
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(run, range(4)))
    t_parallel = time.perf_counter() - t0
    for a, b in zip(sequential, parallel):
        assert [c["value"] for c in a["coefficients"]] == [c["value"] for c in b["coefficients"]]
    # The fits ran at once (the GIL is released while they run): every fit
    # started before any had finished. A held GIL would serialise them.
    assert max(s for s, _ in spans) < min(e for _, e in spans), spans
    print(f"four fits of 20 000 stations: sequential {t_sequential:.3f} s, four threads {t_parallel:.3f} s")


def test_simulate_apply_and_plugins(tmp_path):
    data, truth = incal.simulate(os.path.join(SOURCE, "configs", "simulate.yaml"), seed=5)
    assert list(data.columns)[:4] == ["station", "inc", "tf", "azi"] and len(data) == 224
    assert len(truth) == 21 and "Qr6" in truth
    r = incal.fit(data, CONFIG)
    assert r.status == "converged"
    r.write(tmp_path / "out")
    data.to_csv(tmp_path / "stand.csv", index=False)
    applied = incal.apply(tmp_path / "out" / "coefficients.yaml", tmp_path / "stand.csv")
    fitted = r.stations
    assert (applied["Gx"].to_numpy() == fitted["Gx"].to_numpy()).all()
    models = {p["name"]: p for p in incal.plugins() if p["kind"] == "model"}
    assert len(models["linear21"]["coefficients"]) == 21
    assert {p["name"] for p in incal.plugins() if p["kind"] == "solver"} >= {"gauss-newton", "ceres-lm", "ipopt"}


def test_compare_returns_comparison_json():
    c = incal.compare(os.path.join(SOURCE, "configs", "compare.yaml"), jobs=2, **{"validation.k": 3})
    variants = c["variants"]
    assert len(variants) >= 3 and variants[0]["rank"] == 1
    assert {"name", "summary", "folds", "coefficients"} <= set(variants[0])


def test_bench_returns_bench_json():
    b = incal.bench(os.path.join(SOURCE, "benchmarks", "suite.yaml"), quick=True, jobs=2)
    assert b["quick"] and len(b["cells"]) > 10
    cell = next(c for c in b["cells"] if c["scenario"] == "full-stand" and c["contestant"] == "linear21/gauss-newton")
    assert cell["converged"] == cell["tools"]


def test_the_example_script_runs_and_writes_its_figure(tmp_path):
    figure = tmp_path / "errors.png"
    run = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python", "compare_models.py"),
                          "--out", str(figure)], capture_output=True, text=True, env=dict(os.environ))
    assert run.returncode == 0, run.stderr
    assert "linear21" in run.stdout and "polynomial" in run.stdout
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
