// The fit config (docs/formats.md, "Fit config"), read strictly.
#ifndef INCAL_FIT_CONFIG_H_
#define INCAL_FIT_CONFIG_H_

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "data/dataset.h"
#include "data/static_intervals.h"
#include "fit/fit_types.h"
#include "geometry/geometry.h"
#include "plugin_host/plugin_options.h"
#include "plugin_host/temperature_terms.h"
#include "problem/objective_spec.h"

namespace YAML {
class Node;
}

namespace incal {

// `solver.bounds`: a coefficient name or group -> [lower, upper].
struct BoundSpec {
  std::string target;
  double lower = 0, upper = 0;
};

struct HoldoutSpec {
  // kMask: set in code (compare's folds), not from YAML.
  enum Kind { kNone, kEvery, kFraction, kStations, kMask } kind = kNone;
  long every = 0;            // every k-th station (1-based positions k, 2k, ...)
  double fraction = 0.0;     // random fraction...
  unsigned long seed = 1;    // ...drawn with this seed
  std::vector<std::string> stations;  // by station id
  std::vector<bool> mask;             // per station, true = held out
};

enum class ValidationKind {
  kHoldout,                 // the base config's evaluation.holdout: one fold
  kKFold,                   // stations shuffled with `seed`, dealt into k folds
  kLeaveOneInclinationOut,  // one fold per stand inclination (within tolerance_deg)
  kLeaveToolfaceSectorOut,  // one fold per toolface sector of sector_deg
  kLeaveGroupOut,           // one fold per value of a text column (e.g. run)
  kNone,                    // one fit of every station, nothing held out
};

struct ValidationSpec {
  ValidationKind kind = ValidationKind::kHoldout;
  long k = 5;
  unsigned long seed = 1;
  double sector_deg = 90;
  double tolerance_deg = 0.5;
  std::string column;  // leave-group-out
  // Whether the validation leaves whole stand positions out: the kinds that
  // reveal extrapolation.
  bool LeavesPositionsOut() const {
    return kind == ValidationKind::kLeaveOneInclinationOut || kind == ValidationKind::kLeaveToolfaceSectorOut ||
           kind == ValidationKind::kLeaveGroupOut;
  }
};

// `model.weak_limits`: a coefficient whose sigma exceeds its limit is named
// as weak (the data do not determine it usefully), like a rank deficiency.
// Temperature terms are judged by their effect over the data's temperature
// span, sigma * max|T - T0|^k.
struct WeakLimits {
  double scale = 0.01;      // sigma of a scale (or matrix element) relative to the triad's nominal scale
  double bias = 0.01;       // sigma of a bias, as a fraction of the reference total of its triad
  double nonlinear = 0.01;  // sigma of a higher-order term (at full scale), as a fraction of the total
  double angle_deg = 0.2;   // sigma of an angle, degrees
};

// `tool:`: who and what was calibrated, carried into the outputs.
struct ToolMetadata {
  std::string serial, type, operator_name, stand, date;
  bool empty() const { return serial.empty() && type.empty() && operator_name.empty() && stand.empty() && date.empty(); }
  // (key, field) in file order: serial, type, operator, stand, date.
  std::vector<std::pair<const char*, std::string*>> Fields() {
    return {{"serial", &serial}, {"type", &type}, {"operator", &operator_name}, {"stand", &stand}, {"date", &date}};
  }
};

// certificate: judge the calibrated tool against a tool code
// (docs/certificate.md).
struct CertificateSpec {
  bool enabled = false;
  std::string toolcode;   // the tool code file (in a config file, relative to it)
  double bound = 0.95;    // one-sided confidence level of each term's upper bound
  double fraction = 1.0;  // of the tool code's 1 sigma that the bound may reach
  std::string location;   // the stand's, for the record
  // Which stations judge the tool: the fit's held-out ones (kind holdout),
  // or every fold's, each fitted without them, pooled.
  ValidationSpec validation;
};

struct FitConfig {
  std::string config_path;  // the file it came from, for messages
  DatasetSpec dataset;
  StaticSpec static_intervals;  // dataset.static
  ReferenceField reference;
  PluginChoice model;
  TemperatureSpec temperature;     // model.temperature
  std::vector<std::string> fixed;  // coefficient names or groups
  bool allow_weak = false;         // model.allow_weak / --allow-weak
  WeakLimits weak_limits;          // model.weak_limits
  PluginChoice solver;
  std::vector<BoundSpec> bounds;
  Strategy strategy = Strategy::kJoint;
  ObjectiveSpec objective;
  HoldoutSpec holdout;
  double min_inclination_deg = 5.0;
  // evaluation.max_normalised_residual: a station whose normalised residual
  // (|corrected - reference| in noise sigmas) exceeds it fails a fit
  // without a robust loss, and is reported as down-weighted with one. 0: no
  // limit. Noise alone never gets there (P(chi_3 > 10) = 2e-21); the margin
  // above 10 is for a model that does not describe the data, which stretches
  // its residuals' tail (docs/decisions.md, "Outlier stations").
  double max_normalised_residual = 25.0;
  std::string output_dir;  // resolved against the config's folder
  ToolMetadata tool;
  CertificateSpec certificate;
  // history.db: the calibration history database each complete output set
  // is recorded in (docs/history.md); empty: none.
  std::string history_db;
  // Library only (incal bench's poor-start scenario): each free coefficient's
  // start moved by this fraction of its size (scales relative, biases of the
  // reference total, angles in radians), with N(0, 1) draws from start_seed.
  double start_perturbation = 0;
  unsigned long start_seed = 0;
  // Not a YAML key (incal fit --jobs): threads for the per-station
  // evaluation after the fit. The numbers do not depend on it; the solve's
  // sums run on one thread, in one order.
  int threads = 1;
  // Library only: asked by the thread running the fit before each stage and
  // after each solver iteration; true stops the fit by throwing Interrupted
  // (errors.h), with nothing written. Python's Ctrl-C (docs/python.md).
  std::function<bool()> stop_requested;

  // Not a YAML key: the --set strings applied to the file, so that a
  // message about a key they set names them (Where).
  std::vector<std::string> overrides;

  // What the YAML reader refuses, for configs built in code too: true when
  // valid, else false with *error a message naming the key. Fit() calls it.
  bool IsValid(std::string* error) const;
  // Where `key` (a dotted path) came from, for messages: "--set K=V: key"
  // when an override set it or a map above it, else "config_path: key".
  std::string Where(const std::string& key) const;
};

// Reads and validates a fit config; overrides are `a.b=value` (--set). A
// path given by an override (dataset.path, output.dir) is relative to the
// current directory, like a path on the command line; paths in the file are
// relative to the file.
FitConfig LoadFitConfig(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from a parsed document; `path` names it and anchors its paths.
// `overrides`: the --set strings already applied to it, which an error in
// their keys then names instead of the file.
FitConfig FitConfigFromYaml(const YAML::Node& root, const std::string& path,
                            const std::vector<std::string>& overrides = {});
// LoadFitConfig of a document parsed once (a batch's base) for one dataset:
// a copy of `root` with the overrides applied (YAML values, e.g. from a
// manifest's columns), then dataset.path set to `dataset` as text, and read.
// A file name is not YAML: "tool #3.csv" or "a: b.csv" must stay names.
FitConfig FitConfigForDataset(const YAML::Node& root, const std::string& path,
                              const std::vector<std::string>& overrides, const std::string& dataset);

// Reads `reference:` (shared with the simulate config and coefficients.yaml).
// require_all: gravity, field_nT and dip_deg must all be given (a
// simulation); otherwise each may be left out (ReferenceField::has_*).
class YamlReader;
ReferenceField ReadReference(const YamlReader& reader, const YAML::Node& node, const std::string& path,
                             bool require_all);
// Reads `model:` (shared with the design config) into c's model, its
// options, temperature terms, fixed coefficients and weak limits.
void ReadModelSection(const YamlReader& reader, const YAML::Node& node, FitConfig* c);
// Reads `tool:` (shared with coefficients.yaml); absent: empty.
ToolMetadata ReadTool(const YamlReader& reader, const YAML::Node& node, const std::string& path);
// Reads `dataset.axes`: a preset name or a signed permutation list.
AxisMap ReadAxes(const YamlReader& reader, const YAML::Node& node, const std::string& path);

}  // namespace incal

#endif  // INCAL_FIT_CONFIG_H_
