// incal._incal: the library API for Python (docs/python.md). The package
// incal/__init__.py wraps it with numpy and pandas: inputs are checked and
// converted there, and everything here is the same Fit(), Apply() and
// Simulate() as the command line, on the same plugins.
#include <dlfcn.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "base/errors.h"
#include "base/number_text.h"
#include "certificate/certificate.h"
#include "certificate/certificate_json.h"
#include "fit/fit.h"
#include "fit/static_fit.h"
#include "io/yaml_util.h"
#include "export/export.h"
#include "history/drift.h"
#include "history/history_db.h"
#include "jobs/apply.h"
#include "jobs/bench.h"
#include "jobs/bench_outputs.h"
#include "jobs/compare.h"
#include "jobs/compare_outputs.h"
#include "jobs/design.h"
#include "jobs/design_outputs.h"
#include "jobs/simulate.h"
#include "outputs/fit_outputs.h"
#include "outputs/station_columns.h"
#include "plugin_host/model.h"

namespace py = pybind11;

namespace incal {
namespace {

// Plugins beside this module: build/python/incal -> build/lib/incal/plugins;
// <prefix>/lib/python3/dist-packages/incal -> <prefix>/lib/incal/plugins.
std::vector<std::string> ModulePluginDirs() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&ModulePluginDirs), &info) == 0 || info.dli_fname == nullptr) return {};
  const std::filesystem::path here = std::filesystem::path(info.dli_fname).parent_path();
  std::vector<std::string> dirs;
  for (const auto& d : {here / "../../lib/incal/plugins", here / "../../../incal/plugins"})
    if (std::filesystem::is_directory(d)) dirs.push_back(std::filesystem::canonical(d).string());
  return dirs;
}

const PluginRegistry& Registry(const std::vector<std::string>& extra) {
  // One registry per distinct plugin path, kept for the process (plugins stay loaded).
  static std::mutex mutex;
  static std::map<std::vector<std::string>, std::unique_ptr<PluginRegistry>> registries;
  std::lock_guard<std::mutex> lock(mutex);
  auto& r = registries[extra];
  if (!r) {
    std::vector<std::string> dirs = extra;
    for (const auto& d : ModulePluginDirs()) dirs.push_back(d);
    r = std::make_unique<PluginRegistry>(PluginRegistry::SearchPath(dirs));
  }
  return *r;
}

// A config from YAML text (the package passes dicts as JSON, which is YAML)
// or a file, with --set style overrides.
FitConfig MakeFitConfig(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  if (text.empty()) return LoadFitConfig(path, overrides);
  YAML::Node root = YamlReader::Parse(text, path);
  YamlReader::ApplyOverrides(root, overrides);
  return FitConfigFromYaml(root, path, overrides);
}

// Columns given as float64 arrays (checked and converted by the package),
// read like a CSV: renames and the axis map of the config applied.
// `source` names the data in messages ("the DataFrame", "the dict"): not the
// config's dataset.path, which was not read.
// `station`: the station ids (any sequence; each made text with str()), or
// None for 1, 2, ...; `n` rows.
std::shared_ptr<Dataset> MakeDataset(const py::dict& columns, const py::object& station, size_t n,
                                     const FitConfig& config, const std::string& source) {
  auto d = std::make_shared<Dataset>();
  d->path = source;
  d->in_memory = true;
  std::vector<py::array_t<double, py::array::c_style>> held;  // alive while their data is read
  auto column = [&](const std::string& name) -> const double* {
    auto it = config.dataset.columns.find(name);
    const std::string key = it == config.dataset.columns.end() ? name : it->second;
    if (!columns.contains(key)) return nullptr;
    const py::object value = columns[key.c_str()];
    if (py::isinstance<py::str>(value))
      throw DataError(source + ": column '" + key + "': dtype " + value.cast<std::string>() + "; expected numbers");
    held.push_back(value.cast<py::array_t<double, py::array::c_style>>());
    const double* v = held.back().data();
    for (size_t i = 0; i < n; ++i)
      if (!std::isfinite(v[i]))
        throw DataError(source + ": row " + std::to_string(i) + ": column '" + key + "': " + FormatG(v[i], 9) +
                        " is not a finite number");
    return v;
  };
  // Straight into the dataset: a list of ids beside it would cost 40 bytes a row.
  d->station.reserve(n);
  if (station.is_none()) {
    for (size_t i = 0; i < n; ++i) d->station.push_back(std::to_string(i + 1));
  } else {
    for (const py::handle id : station) d->station.push_back(py::str(id).cast<std::string>());
    if (d->station.size() != n) throw DataError(source + ": column 'station': " + std::to_string(d->station.size()) +
                                                " rows; expected " + std::to_string(n) + " as in the other columns");
  }
  d->line.resize(n);
  for (size_t i = 0; i < n; ++i) d->line[i] = static_cast<uint32_t>(i);  // rows, 0-based
  auto triad = [&](const char* a, const char* b, const char* c, std::vector<double>* out) {
    const double *x = column(a), *y = column(b), *z = column(c);
    if (!x && !y && !z) return false;
    if (!x || !y || !z) throw DataError(d->path + ": missing column of " + a + ", " + b + ", " + c);
    out->resize(3 * n);
    for (size_t i = 0; i < n; ++i) {
      const double raw[3] = {x[i], y[i], z[i]};
      config.dataset.axes.Apply(raw, &(*out)[3 * i]);
    }
    return true;
  };
  d->has_gravity = triad("gx", "gy", "gz", &d->raw_g);
  d->has_magnetic = triad("bx", "by", "bz", &d->raw_b);
  d->has_rate = triad("wx", "wy", "wz", &d->raw_w);
  const double *inc = column("inc"), *tf = column("tf"), *azi = column("azi");
  if (inc || tf || azi) {
    if (!inc || !tf || !azi) throw DataError(d->path + ": missing column of inc, tf, azi");
    d->has_angles = true;
    d->angles.reserve(n);
    for (size_t i = 0; i < n; ++i) d->angles.push_back({inc[i], tf[i], azi[i]});
  }
  if (const double* t = column("temp")) d->has_temp = true, d->temp.assign(t, t + n);
  if (const double* t = column("t")) d->has_time = true, d->time.assign(t, t + n);
  return d;
}

// A JSON document built as Python objects as the writer goes, numbers as
// the doubles themselves (no text, and no tree of C++ values in between).
class PythonBuilder : public JsonSink {
 public:
  void BeginObject() override { Open(py::dict()); }
  void EndObject() override { Close(); }
  void BeginArray() override { Open(py::list()); }
  void EndArray() override { Close(); }
  void Key(std::string_view key) override { key_ = py::str(key.data(), key.size()); }
  void Number(double v) override { Put(py::float_(v)); }
  void Integer(long v) override { Put(py::int_(v)); }
  void Boolean(bool v) override { Put(py::bool_(v)); }
  void Text(const std::string& utf8) override { Put(py::str(utf8)); }
  void Null() override { Put(py::none()); }
  py::object Document() const { return root_; }

 private:
  void Put(py::object v) {
    if (open_.empty()) {
      root_ = std::move(v);
    } else if (py::isinstance<py::dict>(open_.back())) {
      open_.back()[key_] = std::move(v);
    } else {
      open_.back().cast<py::list>().append(std::move(v));
    }
  }
  void Open(py::object container) {
    Put(container);
    open_.push_back(std::move(container));
  }
  void Close() { open_.pop_back(); }
  py::object root_;
  std::vector<py::object> open_;
  py::str key_;
};

template <class Write>
py::object DocumentOf(Write write) {
  PythonBuilder builder;
  write(&builder);
  return builder.Document();
}

// A vector's doubles as a numpy array that owns them (no copy).
py::array_t<double> OwnedArray(std::vector<double>&& values) {
  auto* held = new std::vector<double>(std::move(values));
  py::capsule owner(held, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({held->size()}, {sizeof(double)}, held->data(), owner);
}

// StationsAsColumns as {name: array or list of str}, in stations.csv's order.
py::dict ColumnsToPython(StationColumns&& c) {
  py::dict d;
  d["station"] = py::cast(c.station);
  if (!c.split.empty()) d["split"] = py::cast(c.split);
  for (size_t k = 0; k < c.names.size(); ++k) d[py::str(c.names[k])] = OwnedArray(std::move(c.values[k]));
  return d;
}

// A simulated dataset as the CSV `incal simulate` writes holds it: each
// value rounded to the file's precision, so that fitting these columns and
// fitting the file give the same numbers.
py::dict SimulationToPython(const Dataset& data) {
  auto rounded = [](double v, int precision) {
    const std::string text = FormatG(v, precision);
    return std::strtod(text.c_str(), nullptr);
  };
  const size_t n = data.size();
  py::dict d;
  d["station"] = py::cast(data.station);
  auto column = [&](const char* name, auto value, int precision) {
    std::vector<double> v(n);
    for (size_t s = 0; s < n; ++s) v[s] = rounded(value(s), precision);
    d[name] = OwnedArray(std::move(v));
  };
  column("inc", [&](size_t s) { return data.angles[s].inc_deg; }, 10);
  column("tf", [&](size_t s) { return data.angles[s].tf_deg; }, 10);
  column("azi", [&](size_t s) { return data.angles[s].azi_deg; }, 10);
  if (data.has_temp) column("temp", [&](size_t s) { return data.temp[s]; }, 10);
  const char* names[2][3] = {{"gx", "gy", "gz"}, {"bx", "by", "bz"}};
  for (int t = 0; t < 2; ++t) {
    if (!(t == 0 ? data.has_gravity : data.has_magnetic)) continue;
    const std::vector<double>& raw = t == 0 ? data.raw_g : data.raw_b;
    for (int k = 0; k < 3; ++k) column(names[t][k], [&](size_t s) { return raw[3 * s + k]; }, 15);
  }
  return d;
}

// Runs f with the GIL released: other Python threads run meanwhile.
template <class F>
auto WithoutGil(F f) -> decltype(f()) {
  py::gil_scoped_release release;
  return f();
}

struct PyFit {
  std::shared_ptr<FitResult> result;
  const PluginRegistry* plugins = nullptr;  // Registry()'s, alive for the process
  // With a certificate section: judged once, when first asked for.
  mutable std::shared_ptr<const Certificate> certificate;
  const Certificate* Certified() const {
    if (!result->config.certificate.enabled) return nullptr;
    if (!certificate)
      certificate = std::make_shared<const Certificate>(Certify(*result, ToCoefficientsFile(*result).ToYaml(), *plugins));
    return certificate.get();
  }
};

// What the stop hook saw, for the tests: how often it ran and how often the
// thread running the fit held the GIL then (never, if fits release it).
std::atomic<long> g_hook_calls{0}, g_hook_calls_with_gil{0};
// Tests: raise SIGINT at the hook's N-th call (0: never), as a Ctrl-C would.
std::atomic<long> g_sigint_at_call{0};
unsigned long g_main_thread = 0;  // Python's main thread, where Ctrl-C arrives

// FitConfig::stop_requested for a fit run from Python: between solver
// iterations, the main thread takes the GIL for a moment to run Python's
// signal handlers, so Ctrl-C stops the fit; *pending keeps the
// KeyboardInterrupt for the caller. Other threads get no signals to check.
std::function<bool()> StopOnPythonSignal(std::shared_ptr<py::object> pending) {
  const bool main = PyThread_get_thread_ident() == g_main_thread;
  return [main, pending] {
    const long call = ++g_hook_calls;
    if (PyGILState_Check()) ++g_hook_calls_with_gil;
    if (call == g_sigint_at_call.load()) std::raise(SIGINT);
    if (!main) return false;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return false;
    py::error_already_set e;  // takes the KeyboardInterrupt out of the thread's state
    *pending = e.value();
    return true;
  };
}

PyFit RunFit(const std::string& config_text, const std::string& config_path, const std::vector<std::string>& overrides,
             const py::object& columns, const py::object& station, size_t rows, const std::string& source,
             const std::vector<std::string>& plugin_path) {
  FitConfig config = MakeFitConfig(config_text, config_path, overrides);
  const PluginRegistry& plugins = Registry(plugin_path);
  std::shared_ptr<Dataset> data;
  if (!columns.is_none()) data = MakeDataset(columns.cast<py::dict>(), station, rows, config, source);
  auto result = std::make_shared<FitResult>();
  auto pending = std::make_shared<py::object>();
  config.stop_requested = StopOnPythonSignal(pending);
  try {
    py::gil_scoped_release release;  // fits from several Python threads run in parallel
    if (!data)
      *result = Fit(config, plugins);
    else if (config.static_intervals.enabled)
      *result = FitTimeSeries(config, plugins, *data);
    else
      *result = Fit(config, plugins, data);
  } catch (const Interrupted&) {
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(pending->ptr())), pending->ptr());
    throw py::error_already_set();
  }
  result->config.stop_requested = nullptr;  // holds a Python object; the result does not need it
  PyFit fit;
  fit.result = result;
  fit.plugins = &plugins;
  return fit;
}

}  // namespace
}  // namespace incal

PYBIND11_MODULE(_incal, m) {
  using namespace incal;
  m.doc() = "incal's library API (see the incal package)";
  static py::exception<Error> error(m, "Error");
  static py::exception<ConfigError> config_error(m, "ConfigError", error.ptr());
  static py::exception<DataError> data_error(m, "DataError", error.ptr());
  static py::exception<PluginError> plugin_error(m, "PluginError", error.ptr());
  static py::exception<OutputError> output_error(m, "OutputError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const UsageError& e) {
      config_error(e.what());
    } catch (const DataError& e) {
      data_error(e.what());
    } catch (const PluginError& e) {
      plugin_error(e.what());
    } catch (const OutputError& e) {
      output_error(e.what());
    } catch (const Error& e) {
      error(e.what());
    }
  });

  py::class_<PyFit>(m, "Fit")
      .def_property_readonly("status", [](const PyFit& f) { return std::string(ToString(f.result->status)); })
      .def_property_readonly("message", [](const PyFit& f) { return f.result->status_message; })
      .def_property_readonly("exit_code",
                             [](const PyFit& f) {
                               const Certificate* c = f.Certified();
                               return c ? CertificateExitCode(*f.result, *c) : f.result->ExitCode();
                             })
      .def("certificate",
           [](const PyFit& f) -> py::object {
             const Certificate* c = f.Certified();
             if (!c) return py::none();
             return py::module_::import("json").attr("loads")(CertificateJson(*c, *f.result));
           })
      .def("report_json", [](const PyFit& f) { return ReportJson(*f.result); })
      .def("report", [](const PyFit& f) { return DocumentOf([&](JsonSink* j) { ReportJson(*f.result, j); }); })
      .def("stations_csv",
           [](const PyFit& f) { return StationsCsv(*f.result->data, f.result->evaluation.after, f.result.get()); })
      .def("stations",
           [](const PyFit& f) {
             return ColumnsToPython(StationsAsColumns(*f.result->data, f.result->evaluation.after, f.result.get()));
           })
      .def("coefficients_yaml", [](const PyFit& f) { return ToCoefficientsFile(*f.result).ToYaml(); })
      .def("summary", [](const PyFit& f) { return SummaryText(*f.result); })
      .def("write",
           [](const PyFit& f, const std::string& dir) {
             const Certificate* c = f.Certified();
             WriteFitOutputs(*f.result, dir, Durability::kSyncEach, 1,
                             c ? CertificateFiles(*c, *f.result) : std::vector<OutputFile>{});
           })
      .def("covariance",
           [](const PyFit& f) {
             // Over the free coefficients, in free_names order (empty when rank-deficient).
             const Eigen::MatrixXd& c = f.result->assessment.uncertainty.covariance;
             py::array_t<double> a({c.rows(), c.cols()});
             auto v = a.mutable_unchecked<2>();
             for (Eigen::Index i = 0; i < c.rows(); ++i)
               for (Eigen::Index j = 0; j < c.cols(); ++j) v(i, j) = c(i, j);
             return a;
           })
      .def_property_readonly("free_names", [](const PyFit& f) { return f.result->assessment.free_names; });

  g_main_thread = py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
  m.def("_stop_hook_calls", [] { return py::make_tuple(g_hook_calls.load(), g_hook_calls_with_gil.load()); },
        "Tests: (calls of the stop hook, of them with the GIL held by the fitting thread).");
  m.def("_raise_sigint_at_hook_call", [](long n) { g_sigint_at_call = n > 0 ? g_hook_calls.load() + n : 0; },
        "Tests: raise SIGINT at the stop hook's n-th call from now on counting (0: never).");
  m.def("_fit", &RunFit, py::arg("config_text"), py::arg("config_path"), py::arg("overrides"), py::arg("columns"),
        py::arg("station"), py::arg("rows"), py::arg("source"), py::arg("plugin_path"));

  m.def("_apply", [](const std::string& coefficients, const std::string& data, bool force,
                     const std::vector<std::string>& plugin_path) {
    const ApplyResult r = WithoutGil([&] { return Apply(coefficients, data, Registry(plugin_path), force); });
    return py::make_tuple(ColumnsToPython(StationsAsColumns(*r.data, r.stations, nullptr)), r.warnings);
  });

  // (files {name: text}, notes, warnings): c gives three files, the others one.
  m.def("_export", [](const std::string& coefficients, const std::string& format, const std::string& data,
                      bool single, bool approximate, bool force, const std::vector<std::string>& plugin_path) {
    ExportOptions o;
    o.data_path = data;
    o.single_precision = single;
    o.approximate = approximate;
    o.force = force;
    const ExportResult r = WithoutGil([&] { return Export(coefficients, format, o, Registry(plugin_path)); });
    py::dict files;
    for (const auto& f : r.files) files[py::str(f.name)] = f.content;
    return py::make_tuple(files, r.notes, r.warnings);
  });

  // (calibrations, coefficients): rows as dicts, for DataFrames.
  m.def("_history", [](const std::string& db_path, const std::string& serial, const std::string& since, double k,
                       int trend, int overdue_days) {
    DriftOptions o;
    o.k_sigma = k;
    o.trend_calibrations = trend;
    o.overdue_days = overdue_days;
    const std::vector<ToolHistory> tools = WithoutGil([&] {
      const HistoryDb db(db_path, HistoryDb::Mode::kRead);
      return AnalyseDrift(db.Calibrations(serial, since), o);
    });
    auto opt = [](const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::object(py::none()); };
    py::list calibrations, coefficients;
    for (const ToolHistory& t : tools)
      for (size_t i = 0; i < t.calibrations.size(); ++i) {
        const CalibrationRecord& c = t.calibrations[i];
        py::dict row;
        row["serial"] = c.serial;
        row["calibrated_at"] = c.calibrated_at;
        row["status"] = c.status;
        row["model"] = c.model;
        row["manifest_sha256"] = c.manifest_sha256;
        row["output_dir"] = c.output_dir;
        row["dev_rms"] = opt(c.dev_rms);
        row["rb_rms"] = opt(c.rb_rms);
        row["azim_rms"] = opt(c.azim_rms);
        row["certificate"] = c.certificate;
        row["overdue"] = t.overdue && i + 1 == t.calibrations.size();
        calibrations.append(row);
        for (const auto& k : c.coefficients) {
          py::dict r;
          r["serial"] = c.serial;
          r["calibrated_at"] = c.calibrated_at;
          r["coefficient"] = k.name;
          r["value"] = k.value;
          r["sigma"] = opt(k.sigma);
          r["unit"] = k.unit;
          r["change"] = py::none();
          r["change_sigma"] = py::none();
          r["drift"] = false;
          r["trend"] = false;
          for (const auto& ch : t.changes[i])
            if (&t.Of(i, ch) == &k) {
              r["change"] = ch.change;
              r["change_sigma"] = opt(ch.sigma);
              r["drift"] = ch.drift;
              r["trend"] = ch.trend;
            }
          coefficients.append(r);
        }
      }
    return py::make_tuple(calibrations, coefficients);
  });

  m.def("_simulate", [](const std::string& text, const std::string& path, const std::vector<std::string>& overrides,
                        const std::vector<std::string>& plugin_path) {
    YAML::Node root = text.empty() ? YamlReader::LoadFile(path) : YamlReader::Parse(text, path);
    YamlReader::ApplyOverrides(root, overrides);
    const SimulationConfig config = SimulationConfigFromYaml(root, path);
    const Simulation sim = WithoutGil([&] { return Simulate(config, Registry(plugin_path)); });
    py::dict truth;
    for (size_t i = 0; i < sim.names.size(); ++i) truth[py::str(sim.names[i])] = sim.truth[i];
    return py::make_tuple(SimulationToPython(sim.data), truth);
  });

  m.def("_plugins", [](const std::vector<std::string>& plugin_path) {
    const PluginRegistry& reg = Registry(plugin_path);
    py::list out;
    for (incal_plugin_kind kind : {INCAL_PLUGIN_MODEL, INCAL_PLUGIN_SOLVER})
      for (const LoadedPlugin* lp : reg.List(kind)) {
        py::dict d;
        d["name"] = std::string(lp->plugin->name);
        d["kind"] = kind == INCAL_PLUGIN_MODEL ? "model" : "solver";
        d["description"] = std::string(lp->plugin->description);
        d["options"] = std::string(lp->plugin->options_help ? lp->plugin->options_help : "");
        d["file"] = lp->path;
        if (kind == INCAL_PLUGIN_MODEL) {
          Model model(*lp, {}, "defaults");
          py::list coefficients;
          for (size_t i = 0; i < model.num_parameters(); ++i) {
            py::dict c;
            c["name"] = model.parameter_names()[i];
            c["group"] = std::string(GroupName(model.group(i)));
            coefficients.append(c);
          }
          d["coefficients"] = coefficients;
        }
        out.append(d);
      }
    return out;
  });

  m.def("_bench", [](const std::string& path, const std::vector<std::string>& overrides, bool quick, int jobs,
                     const std::vector<std::string>& plugin_path) {
    const BenchSuite suite = LoadBenchSuite(path, overrides);
    BenchOptions options;
    options.jobs = jobs;
    options.quick = quick;
    options.command = "incal.bench(" + path + ")";
    const BenchResult r = WithoutGil([&] { return RunBench(suite, Registry(plugin_path), options); });
    return DocumentOf([&](JsonSink* j) { BenchJson(r, j); });
  });

  m.def("_design", [](const std::string& path, const std::vector<std::string>& overrides, const std::string& compare,
                      const std::string& out, int jobs, const std::vector<std::string>& plugin_path) {
    const DesignConfig config = LoadDesignConfig(path, overrides);
    DesignOptions options;
    options.compare_path = compare;
    options.jobs = jobs;
    const Design d = WithoutGil([&] {
      Design design = RunDesign(config, Registry(plugin_path), options);
      if (!out.empty()) WriteDesignOutputs(design, config, out);
      return design;
    });
    return DocumentOf([&](JsonSink* j) { DesignJson(d, config, j); });
  });

  m.def("_compare", [](const std::string& path, const std::vector<std::string>& overrides, int jobs,
                       const std::vector<std::string>& plugin_path) {
    const CompareConfig config = LoadCompareConfig(path, overrides);
    CompareOptions options;
    options.jobs = jobs;
    const Comparison c = WithoutGil([&] { return RunComparison(config, Registry(plugin_path), options); });
    return DocumentOf([&](JsonSink* j) { ComparisonJson(c, j); });
  });
}
