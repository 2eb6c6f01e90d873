"""The Python API against the command line: the same numbers, the same errors."""
import concurrent.futures
import json
import os
import re
import subprocess
import sys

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


# What differs from run to run (wall-clock figures) or between the CLI and Python (how it was run).
TIMES = {"time_ms", "seconds", "speed", "median_ms", "fits_per_s", "date", "command", "machine", "commit"}


def without_times(doc):
    """A document without its run-specific figures."""
    if isinstance(doc, dict):
        return {k: without_times(v) for k, v in doc.items() if k not in TIMES}
    if isinstance(doc, list):
        return [without_times(v) for v in doc]
    return doc


def as_printed(doc, digits=12):
    """A document with every float as a JSON file prints it (%.12g)."""
    if isinstance(doc, dict):
        return {k: as_printed(v, digits) for k, v in doc.items()}
    if isinstance(doc, list):
        return [as_printed(v, digits) for v in doc]
    if isinstance(doc, float):
        return float(f"{doc:.{digits}g}")
    return doc


def yaml_parameters(path):
    """{name: (value, sigma)} from coefficients.yaml, whose numbers have 17 digits (round trip)."""
    out = {}
    for m in re.finditer(r"\{name: ([^,]+), value: ([^,]+), sigma: ([^,]+),", path.read_text()):
        out[m.group(1)] = (float(m.group(2)), None if m.group(3) == "null" else float(m.group(3)))
    return out


def stations_as_printed(frame):
    """stations.csv's text from the stations DataFrame: each number at the CSV's precision."""
    def precision(column):
        if column in ("Gx", "Gy", "Gz", "Bx", "By", "Bz", "g_total", "b_total"):
            return 10
        return 4 if column.startswith("res_") else 9

    lines = [",".join(frame.columns)]
    columns = [(c, frame[c].tolist()) for c in frame.columns]
    for i in range(len(frame)):
        cells = []
        for c, values in columns:
            v = values[i]
            if isinstance(v, str):
                cells.append(v)
            elif c == "tf_azi_excluded":
                cells.append("" if v != v else str(int(v)))
            else:
                cells.append("" if v != v else f"{v:.{precision(c)}g}")
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


def test_fit_of_the_bundled_example_equals_incal_fit_to_the_last_bit(cli_fit, tmp_path):
    out, report = cli_fit
    r = incal.fit(EXAMPLE, CONFIG)
    assert r.status == "converged" and r.exit_code == 0
    mine = r.to_dict()
    # Numbers cross as float64, never through text: the coefficients are
    # coefficients.yaml's (17 digits) to the bit, and the report printed at
    # report.json's 12 digits is report.json.
    parameters = yaml_parameters(out / "coefficients.yaml")
    coefficients = r.coefficients
    assert len(parameters) == 21
    for name, value, sigma in zip(coefficients["name"], coefficients["value"], coefficients["sigma"]):
        assert (value, sigma) == parameters[name], name
    assert as_printed(without_times(mine)) == without_times(report)  # every statistic
    assert mine["coefficients"][0]["value"] != float(f"{mine['coefficients'][0]['value']:.12g}")  # not rounded
    r.write(tmp_path / "py")
    with open(tmp_path / "py" / "report.json") as f:
        assert without_times(json.load(f)) == as_printed(without_times(r.to_dict()))
    for name in ["coefficients.yaml", "stations.csv"]:
        assert (tmp_path / "py" / name).read_bytes() == (out / name).read_bytes(), name
    # The Python views of the same result.
    assert list(coefficients["name"])[:3] == ["K_Gx", "K_Gy", "K_Gz"]
    names, cov = r.covariance
    assert len(names) == 21 and cov.shape == (21, 21)
    assert (np.sqrt(np.diag(cov)) == coefficients["sigma"].to_numpy()).all()
    _, corr = r.correlation
    assert np.allclose(np.diag(corr), 1.0)
    stations = r.stations
    assert len(stations) == 224 and stations["inc"].dtype == np.float64
    assert stations_as_printed(stations) == (out / "stations.csv").read_text()
    assert r.cost_history[-1][1] == mine["cost_history"][-1][1]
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
    # Data passed in are named as what they are: not the config's dataset.path, which was not read.
    df = example_frame()
    with pytest.raises(incal.DataError, match=r"^the DataFrame: missing column of bx, by, bz$"):
        incal.fit(df.drop(columns=["bz"]), CONFIG)
    with pytest.raises(incal.DataError, match=r"^the dict: missing column of bx, by, bz$"):
        incal.fit({c: df[c].to_numpy() for c in df.columns if c != "bz"}, CONFIG)
    nan = df.copy()
    nan.loc[3, "gx"] = np.nan
    with pytest.raises(incal.DataError, match=r"^the DataFrame: row 3: column 'gx': nan is not a finite number"):
        incal.fit(nan, CONFIG)
    text = df.copy()
    text["gy"] = text["gy"].astype(str)
    with pytest.raises(incal.DataError, match="^the DataFrame: column 'gy': dtype object"):
        incal.fit(text, CONFIG)
    ragged = {c: df[c].to_numpy() for c in df.columns}
    ragged["gz"] = ragged["gz"][:-1]
    with pytest.raises(incal.DataError, match="^the dict: column 'gz': 223 rows"):
        incal.fit(ragged, CONFIG)
    with pytest.raises(incal.DataError, match="shape"):
        incal.fit({"gx": np.zeros((3, 2))}, CONFIG)
    # A station the checks refuse is named by its row too (0-based, as df.iloc counts).
    typo = df.copy()
    typo.loc[7, "bx"] *= 1e6
    with pytest.raises(incal.DataError, match=r"^the DataFrame: row 7: columns bx, by, bz"):
        incal.fit(typo, CONFIG)
    assert issubclass(incal.DataError, incal.Error)


def test_numpy_scalars_in_a_config_dict_are_numbers():
    config = {"dataset": {"axes": "iscwsa"}, "model": {"plugin": "linear21"},
              "reference": {"gravity": np.float32(1.0), "field_nT": np.float64(50000.0), "dip_deg": np.int64(60)},
              "evaluation": {"holdout": {"every": np.int64(5)}}}
    r = incal.fit(example_frame(), config, solver={"options": {"max_iterations": np.int32(50)}})
    assert r.status == "converged"
    assert r.to_dict()["reference"]["dip_deg"] == 60.0
    with pytest.raises(incal.ConfigError, match="type object"):
        incal.fit(example_frame(), dict(config, tool={"serial": object()}))


def test_yaml_alias_cycles_and_bombs_are_config_errors_not_a_dead_interpreter(tmp_path):
    cycle = tmp_path / "cycle.yaml"
    cycle.write_text("x: &a [*a]\n")
    with pytest.raises(incal.ConfigError, match="cycle"):
        incal.fit(example_frame(), cycle)
    bomb = tmp_path / "bomb.yaml"
    levels = ["a0: &a0 [" + ", ".join(["x"] * 10) + "]"]
    levels += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 9)]
    bomb.write_text("\n".join(levels) + "\n")
    with pytest.raises(incal.ConfigError, match="alias bomb"):
        incal.simulate(bomb)


def test_bad_config_raises_config_error_with_the_suggestion():
    config = {"reference": REFERENCE, "model": {"plugin": "linear21"}, "solvr": {"plugin": "gauss-newton"}}
    with pytest.raises(incal.ConfigError, match="did you mean 'solver'"):
        incal.fit(example_frame(), config)
    with pytest.raises(incal.ConfigError, match="max_iteratons"):
        incal.fit(example_frame(), CONFIG, solver={"plugin": "gauss-newton", "options": {"max_iteratons": 3}})
    with pytest.raises(incal.ConfigError, match="no-such-model"):
        incal.fit(example_frame(), CONFIG, model={"plugin": "no-such-model"})


def test_four_threads_fit_without_the_gil_and_give_the_sequential_results():
    frames = [incal.simulate(os.path.join(SOURCE, "configs", "simulate.yaml"), seed=s,
                             schedule={"kind": "random", "count": 20000})[0] for s in (1, 2, 3, 4)]
    sequential = [incal.fit(f, CONFIG).to_dict() for f in frames]
    calls_before, with_gil_before = incal._incal._stop_hook_calls()
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(lambda f: incal.fit(f, CONFIG).to_dict(), frames))
    calls, with_gil = incal._incal._stop_hook_calls()
    for a, b in zip(sequential, parallel):
        assert [c["value"] for c in a["coefficients"]] == [c["value"] for c in b["coefficients"]]
    # The library asks its stop hook before each stage and after each solver
    # iteration, from the thread running the fit, and records whether that
    # thread holds the GIL (PyGILState_Check): it never does, so other
    # Python threads run meanwhile. No clock is involved.
    assert calls - calls_before >= 4 * 3
    assert with_gil == with_gil_before


def test_ctrl_c_stops_a_fit_between_iterations_with_keyboard_interrupt():
    frame = incal.simulate(os.path.join(SOURCE, "configs", "simulate.yaml"), seed=7,
                           schedule={"kind": "random", "count": 20000})[0]
    incal._incal._raise_sigint_at_hook_call(2)  # a Ctrl-C after the first solver iteration
    try:
        with pytest.raises(KeyboardInterrupt):
            incal.fit(frame, CONFIG)
    finally:
        incal._incal._raise_sigint_at_hook_call(0)
    assert incal.fit(frame, CONFIG).status == "converged"  # the next fit runs as usual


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


def test_compare_returns_comparison_json_as_doubles(tmp_path):
    config = os.path.join(SOURCE, "configs", "compare.yaml")
    c = incal.compare(config, jobs=2, **{"validation.k": 3})
    variants = c["variants"]
    assert len(variants) >= 3 and variants[0]["rank"] == 1
    assert {"name", "summary", "folds", "coefficients"} <= set(variants[0])
    subprocess.run([CLI, "compare", config, "--out", str(tmp_path / "cmp"), "--jobs", "2", "--set", "validation.k=3",
                    "--quiet"], check=True, capture_output=True)
    with open(tmp_path / "cmp" / "comparison.json") as f:
        written = json.load(f)
    written.pop("config", None), c.pop("config", None)
    assert as_printed(without_times(c)) == without_times(written)


def test_design_returns_design_json_as_doubles_and_writes_what_the_cli_writes(tmp_path):
    config = os.path.join(SOURCE, "configs", "design.yaml")
    example = os.path.join(SOURCE, "data", "example", "stand.csv")
    d = incal.design(config, compare=example, out=tmp_path / "py", jobs=2)
    assert d["positions"] == 7 and d["meets_target"] is True
    assert len(d["coefficients"]) == 21 and d["compared"]["positions"] == 224
    subprocess.run([CLI, "design", config, "--compare", example, "--out", str(tmp_path / "cli"), "--jobs", "1"],
                   check=True, capture_output=True)
    for name in ("schedule.csv", "design.json"):
        with open(tmp_path / "py" / name) as a, open(tmp_path / "cli" / name) as b:
            pa, pb = a.read(), b.read()
        if name == "design.json":
            pa, pb = without_times(json.loads(pa)), without_times(json.loads(pb))
            pa.pop("config"), pb.pop("config")
            pb["compared"].pop("path"), pa["compared"].pop("path")
        assert pa == pb, name
    with open(tmp_path / "cli" / "design.json") as f:
        written = without_times(json.load(f))
    for doc in (d, written):
        doc.pop("config", None), doc["compared"].pop("path", None)
    assert as_printed(without_times(d)) == written
    with pytest.raises(incal.ConfigError, match="stand.azimuths"):
        incal.design(config, **{"stand.azimuths": 3})


def test_bench_returns_bench_json_as_doubles(tmp_path):
    suite = os.path.join(SOURCE, "benchmarks", "suite.yaml")
    b = incal.bench(suite, quick=True, jobs=2)
    assert b["quick"] and len(b["cells"]) > 10
    cell = next(c for c in b["cells"] if c["scenario"] == "full-stand" and c["contestant"] == "linear21/gauss-newton")
    assert cell["converged"] == cell["tools"]
    subprocess.run([CLI, "bench", suite, "--quick", "--jobs", "2", "--out", str(tmp_path / "bench"), "--quiet"],
                   check=True, capture_output=True)
    with open(tmp_path / "bench" / "bench.json") as f:
        written = json.load(f)
    assert as_printed(without_times(b)) == without_times(written)


def test_the_example_script_runs_and_writes_its_figure(tmp_path):
    figure = tmp_path / "errors.png"
    run = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python", "compare_models.py"),
                          "--out", str(figure)], capture_output=True, text=True, env=dict(os.environ))
    assert run.returncode == 0, run.stderr
    assert "linear21" in run.stdout and "polynomial" in run.stdout
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_certificate_is_the_one_incal_fit_writes(tmp_path, monkeypatch):
    monkeypatch.setenv("INCAL_CHROMIUM", "")  # no PDF: not what this tests
    toolcode = os.path.join(SOURCE, "configs", "toolcodes", "iscwsa-mwd-rev5.yaml")
    out = tmp_path / "cli"
    subprocess.run([CLI, "fit", CONFIG, "--out", str(out), "--quiet", "--set", "certificate.toolcode=" + toolcode],
                   check=True, capture_output=True)
    r = incal.fit(EXAMPLE, CONFIG, **{"certificate.toolcode": toolcode})
    c = r.certificate
    assert c["verdict"] == "pass" and r.exit_code == 0
    with open(out / "certificate.json") as f:
        written = json.load(f)
    assert as_printed(without_times(c)) == without_times(written)
    r.write(tmp_path / "py")
    assert (tmp_path / "py" / "certificate.html").exists()
    assert incal.fit(EXAMPLE, CONFIG).certificate is None
    strict = tmp_path / "strict.yaml"
    strict.write_text("name: strict\nterms:\n  MBX: {sigma: 70, tolerance: 0.01}\n")
    failed = incal.fit(EXAMPLE, CONFIG, **{"certificate.toolcode": str(strict)})
    assert failed.exit_code == 7 and failed.certificate["verdict"] == "fail"
    assert failed.certificate["failed"][0].startswith("MBX: bound")


def test_export_returns_what_the_cli_writes(cli_fit, tmp_path):
    out, _ = cli_fit
    coefficients = out / "coefficients.yaml"
    for fmt in ["json", "csv", "imu_tk"]:
        cli = subprocess.run([CLI, "export", str(coefficients), "--format", fmt], check=True,
                             capture_output=True, text=True, cwd=SOURCE).stdout
        assert incal.export(coefficients, fmt) == cli
    files = incal.export(coefficients, "c", data=EXAMPLE)
    assert sorted(files) == ["incal_calibration.c", "incal_calibration.h", "incal_calibration_test.c"]
    subprocess.run([CLI, "export", str(coefficients), "--format", "c", "--data", EXAMPLE, "--out",
                    str(tmp_path / "c")], check=True, capture_output=True)
    for name, text in files.items():
        assert (tmp_path / "c" / name).read_text() == text
    with pytest.raises(incal.Error, match="unknown export format 'jsn'.*json"):
        incal.export(coefficients, "jsn")


def test_history_returns_what_the_cli_flags(tmp_path):
    for month in (1, 2):
        subprocess.run([CLI, "fit", CONFIG, "--out", str(tmp_path / f"m{month}"), "--quiet", "--record",
                        str(tmp_path / "h.db"), "--set", "tool.serial=MWD-7", "--set", f"tool.date=2026-0{month}-01"],
                       check=True, capture_output=True)
    calibrations, coefficients = incal.history(tmp_path / "h.db")
    assert list(calibrations["calibrated_at"]) == ["2026-01-01", "2026-02-01"]
    assert list(calibrations["serial"]) == ["MWD-7", "MWD-7"]
    assert len(coefficients) == 42
    second = coefficients[coefficients["calibrated_at"] == "2026-02-01"]
    assert (second["change"] == 0).all() and not second["drift"].any()  # the same data twice
    with pytest.raises(incal.ConfigError, match="no such history database"):
        incal.history(tmp_path / "absent.db")


def test_a_gyro_time_series_fits_from_its_files_and_from_a_frame_as_the_cli_fits_it(tmp_path):
    # The Xsens recording's two files (dataset.rates), and the same samples as one DataFrame.
    config = os.path.join(SOURCE, "configs", "imu_tk_xsens_gyro.yaml")
    out = tmp_path / "cli"
    subprocess.run([CLI, "fit", config, "--out", str(out), "--quiet", "--jobs", "1"], check=True, capture_output=True)
    with open(out / "report.json") as f:
        cli = without_times(json.load(f))
    r = incal.fit(None, config)
    assert r.status == "converged"
    py = without_times(r.to_dict())
    assert as_printed(py["rate_series"]["motions"]) == cli["rate_series"]["motions"]  # the file: 12 digits
    rate = {c["name"]: c for c in py["coefficients"] if c["group"] == "rate"}
    assert len(rate) == 12 and all(c["sigma"] > 0 for c in rate.values())
    assert as_printed([c for c in py["coefficients"] if c["group"] == "rate"]) == [
        c for c in cli["coefficients"] if c["group"] == "rate"]
    data = os.path.join(SOURCE, "data", "imu_tk_xsens")
    acc = pd.read_csv(os.path.join(data, "xsens_acc.csv"), float_precision="round_trip")
    gyro = pd.read_csv(os.path.join(data, "xsens_gyro.csv"), float_precision="round_trip")
    frame = pd.DataFrame({"t": acc["t"], "ax": acc["ax"], "ay": acc["ay"], "az": acc["az"],
                          "wx": gyro["gx"], "wy": gyro["gy"], "wz": gyro["gz"]})
    f = incal.fit(frame, config)  # the frame holds the rates: dataset.rates is not read
    framed = {c["name"]: c["value"] for c in f.to_dict()["coefficients"] if c["group"] == "rate"}
    assert framed == {n: c["value"] for n, c in rate.items()}  # the same doubles, the same fit
