"""incal from Python: the same fits as the command line, from numpy and pandas.

    import incal
    r = incal.fit("stand.csv", "configs/fit.yaml")            # or a DataFrame / dict, a config dict
    r.coefficients                                             # DataFrame: name, value, sigma, unit, ...
    r.write("out/linear21")                                    # the files `incal fit` writes

Every call runs incal's C++ library (the same Fit(), plugins and numbers as
`incal fit`); docs/python.md describes the API. Errors are ConfigError,
DataError, PluginError or OutputError, all subclasses of incal.Error.
"""
import copy
import json
import os

import numpy as np

from . import _incal
from ._incal import ConfigError, DataError, Error, OutputError, PluginError

__all__ = ["fit", "apply", "export", "history", "simulate", "plugins", "compare", "design", "bench", "FitResult",
           "Error", "ConfigError", "DataError", "PluginError", "OutputError"]

def _pandas():
    import pandas  # only when a DataFrame is asked for
    return pandas


def _plain(value):
    """json.dumps' fallback: numpy scalars and arrays as the Python numbers and lists they hold."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise ConfigError(f"config: a value of type {type(value).__name__} ({value!r}); expected numbers, text, "
                      "lists or dicts")


def _dumps(value):
    return json.dumps(value, default=_plain)


def _sets(overrides):
    """Keyword overrides as --set strings."""
    return [f"{k}={_dumps(v)}" for k, v in overrides.items()]


def _config(config, overrides):
    """(yaml text, path for messages and relative paths, --set overrides)."""
    sets = _sets(overrides)
    if isinstance(config, (str, os.PathLike)):
        return "", os.fspath(config), sets
    if not isinstance(config, dict):
        raise ConfigError(f"config: expected a dict of the fit config's keys or a YAML path; got {type(config).__name__}")
    return _dumps(config), os.path.join(os.getcwd(), "(python config)"), sets


def _source(data):
    """What messages call data passed in (not a file: no file name applies)."""
    return "the DataFrame" if hasattr(data, "columns") and hasattr(data, "to_numpy") else "the dict"


def _columns(data):
    """A DataFrame or a dict of arrays as float64 columns (no copy where the
    layout allows), the station ids (or None) and the number of rows. A column that is not numeric is
    passed as its dtype's name: the library refuses it, naming it, if the fit
    uses it (extra columns are ignored, as in a CSV). NaN in a column the fit
    uses is refused there too."""
    if hasattr(data, "columns") and hasattr(data, "to_numpy"):  # a DataFrame
        items = {str(c): data[c].to_numpy() for c in data.columns}
    elif isinstance(data, dict):
        items = {str(k): np.asarray(v) for k, v in data.items()}
    else:
        raise DataError(f"data: expected a pandas DataFrame, a dict of numpy arrays or a CSV path; got "
                        f"{type(data).__name__}")
    source = _source(data)
    columns, n = {}, None
    for name, values in items.items():
        if values.ndim != 1:
            raise DataError(f"{source}: column '{name}': expected one dimension; got shape {values.shape}")
        if n is None:
            n = len(values)
        elif len(values) != n:
            raise DataError(f"{source}: column '{name}': {len(values)} rows; expected {n} as in the other columns")
        if name == "station":
            continue
        columns[name] = (np.ascontiguousarray(values, dtype=np.float64) if values.dtype.kind in "iuf"
                         else str(values.dtype))
    if n is None or n == 0:
        raise DataError(f"{source}: no rows")
    return columns, items.get("station"), n


def _frame(columns):
    """A DataFrame from the library's columns (numpy arrays and lists of str), in their order.
    tf_azi_excluded is 0/1 as in the CSV: integers where no row lacks it."""
    excluded = columns.get("tf_azi_excluded")
    if excluded is not None and not np.isnan(excluded).any():
        columns["tf_azi_excluded"] = excluded.astype(np.int64)
    return _pandas().DataFrame(columns, copy=False)


class FitResult:
    """One fit: what `incal fit` reports, as Python objects."""

    def __init__(self, native):
        self._native = native
        self._report = None

    @property
    def status(self):
        """converged, not_converged or failed."""
        return self._native.status

    @property
    def message(self):
        return self._native.message

    @property
    def exit_code(self):
        """What `incal fit` would exit with: 0, 1 when not usable, 7 when the tool fails its certificate."""
        return self._native.exit_code

    @property
    def certificate(self):
        """certificate.json as a dict when the config has a certificate section (docs/certificate.md), else None."""
        return self._native.certificate()

    def to_dict(self):
        """report.json, as a dict (the same document `incal fit` writes; its numbers are the doubles
        themselves, where the file prints 12 significant digits)."""
        if self._report is None:
            self._report = self._native.report()
        return copy.deepcopy(self._report)  # a copy the caller may change

    @property
    def coefficients(self):
        """DataFrame: name, group, kind, unit, value, sigma, value_over_sigma, fixed, weak, weak_reason."""
        rows = self.to_dict()["coefficients"]
        df = _pandas().DataFrame(rows)
        if "weak_reason" not in df:
            df["weak_reason"] = ""
        return df

    @property
    def covariance(self):
        """(names, matrix): the covariance of the free coefficients (empty when rank-deficient)."""
        return list(self._native.free_names), self._native.covariance()

    @property
    def correlation(self):
        """(names, matrix): the correlation of the free coefficients."""
        names, c = self.covariance
        if c.size == 0:
            return names, c
        d = np.sqrt(np.diag(c))
        return names, c / np.outer(d, d)

    @property
    def stations(self):
        """DataFrame with the columns of stations.csv, one row per station (the doubles themselves;
        NaN where the CSV leaves a cell empty)."""
        return _frame(self._native.stations())

    @property
    def angles(self):
        """{before, after}: {fit, holdout}: {inc, tf, azi}: statistics (deg)."""
        return self.to_dict()["angles"]

    @property
    def identifiability(self):
        return self.to_dict()["identifiability"]

    @property
    def cost_history(self):
        """[(iteration, cost)] after each accepted step."""
        return [tuple(h) for h in self.to_dict()["cost_history"]]

    @property
    def timings(self):
        """{fit, total} in milliseconds."""
        return self.to_dict()["time_ms"]

    def summary(self):
        """The text `incal fit` prints."""
        return self._native.summary()

    def write(self, directory):
        """Writes coefficients.yaml, report.json, stations.csv and report.html, and the certificate's files with a
        certificate section (one atomic set), as `incal fit`."""
        self._native.write(os.fspath(directory))

    def __repr__(self):
        return f"<incal.FitResult {self.status}: {self.message}>"


def fit(data, config, plugin_path=(), **overrides):
    """Fits a dataset.

    data: a pandas DataFrame or a dict of numpy arrays with the dataset's columns (gx gy gz, bx by bz, wx wy wz,
    inc tf azi, station, temp, t; dataset.columns renames apply), a CSV path, or None for the
    config's dataset.path.
    config: a dict with the fit config's keys, or a YAML path.
    overrides: like --set, e.g. solver={"plugin": "ceres-lm"} or **{"model.fixed": ["Qr6"]}.
    """
    text, path, sets = _config(config, overrides)
    if data is None or isinstance(data, (str, os.PathLike)):
        if data is not None:
            sets.append("dataset.path=" + os.path.abspath(os.fspath(data)))  # a path, as on the command line
        return FitResult(_incal._fit(text, path, sets, None, None, 0, "", list(plugin_path)))
    if text:  # a dict config needs no dataset.path when the data is given
        d = json.loads(text)
        d.setdefault("dataset", {}).setdefault("path", "(python data)")
        text = _dumps(d)
    columns, station, rows = _columns(data)
    return FitResult(_incal._fit(text, path, sets, columns, station, rows, _source(data), list(plugin_path)))


def apply(coefficients, data, force=False, plugin_path=()):
    """Corrected vectors and angles for every row of a CSV (DataFrame, as `incal apply` writes)."""
    columns, warnings = _incal._apply(os.fspath(coefficients), os.fspath(data), force, list(plugin_path))
    for w in warnings:
        import warnings as _w
        _w.warn(w)
    return _frame(columns)


def export(coefficients, format, data=None, float32=False, approximate=False, force=False, plugin_path=()):
    """A calibration in another program's form, as `incal export` writes it (docs/export.md):
    the text for json, csv, imu_tk and ardupilot; for c, {file name: text} of the header, the
    source and the test main. Warnings (--force) are warned."""
    files, notes, warnings = _incal._export(os.fspath(coefficients), str(format),
                                            "" if data is None else os.fspath(data), bool(float32),
                                            bool(approximate), bool(force), list(plugin_path))
    import warnings as _w
    for w in warnings:
        _w.warn(w)
    return dict(files) if format == "c" else next(iter(files.values()))


def history(db, serial=None, since=None, k=4.0, trend=3, overdue_days=365):
    """The calibration history (docs/history.md) as two DataFrames: (calibrations, coefficients).
    calibrations: a row per calibration in time order per tool (serial, calibrated_at, status,
    model, manifest_sha256, output_dir, dev_rms, rb_rms, azim_rms, certificate, overdue);
    coefficients: a row per calibration and coefficient with its value and sigma, and its change
    since the tool's previous calibration (change, change_sigma, drift, trend) as `incal history`
    judges them."""
    calibrations, coefficients = _incal._history(os.fspath(db), serial or "", since or "", float(k), int(trend),
                                                 int(overdue_days))
    pd = _pandas()
    return pd.DataFrame(list(calibrations)), pd.DataFrame(list(coefficients))


def simulate(config, seed=None, plugin_path=(), **overrides):
    """A simulated stand: (DataFrame of the dataset's columns, {coefficient: true value})."""
    text, path, sets = _config(config, overrides)
    if seed is not None:
        sets.append(f"seed={int(seed)}")
    columns, truth = _incal._simulate(text, path, sets, list(plugin_path))
    return _frame(columns), dict(truth)


def plugins(plugin_path=()):
    """The model and solver plugins: name, kind, description, options, file and (models) coefficients."""
    return _incal._plugins(list(plugin_path))


def compare(config, jobs=1, plugin_path=(), **overrides):
    """Runs `incal compare` on a compare config (YAML path); returns comparison.json as a dict
    (its numbers the doubles themselves)."""
    sets = _sets(overrides)
    return _incal._compare(os.fspath(config), sets, int(jobs), list(plugin_path))


def design(config, compare=None, out=None, jobs=1, plugin_path=(), **overrides):
    """Runs `incal design` on a design config (YAML path): the fewest stand positions that meet its
    target. Returns design.json as a dict (its numbers the doubles themselves); with `out`, also
    writes schedule.csv, design.json and design.html there. `compare`: an existing schedule (CSV)
    to predict beside it."""
    sets = _sets(overrides)
    return _incal._design(os.fspath(config), sets, os.path.abspath(os.fspath(compare)) if compare else "",
                          os.path.abspath(os.fspath(out)) if out else "", int(jobs), list(plugin_path))


def bench(suite, quick=False, jobs=1, plugin_path=(), **overrides):
    """Runs `incal bench` on a suite (YAML path); returns bench.json as a dict (its numbers the
    doubles themselves)."""
    sets = _sets(overrides)
    return _incal._bench(os.fspath(suite), sets, bool(quick), int(jobs), list(plugin_path))
