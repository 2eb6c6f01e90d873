// `incal design`: the fewest stand positions that determine a model's
// coefficients to a target (docs/design.md), chosen from what the stand can
// set, in the cheapest order to run them, with the predicted sigmas and
// angle errors and how they fall as positions are added.
//
//   incal::DesignConfig config = incal::LoadDesignConfig("configs/design.yaml");
//   incal::Design design = incal::RunDesign(config, plugins);
//   incal::WriteDesignOutputs(design, config.output_dir);
//
// Errors (nothing is written): ConfigError for a stand whose candidates
// cannot determine the model (naming the direction), a target no schedule
// of at most stand.max_positions positions meets (naming the coefficient
// and its best reachable sigma), a target naming an unknown or fixed
// coefficient; DataError for an unreadable candidates or --compare file.
#ifndef INCAL_JOBS_DESIGN_H_
#define INCAL_JOBS_DESIGN_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "jobs/design_config.h"
#include "jobs/stand_information.h"
#include "plugin_host/plugin_registry.h"

namespace incal {

// How far a prediction is from the target: the largest sigma / target over
// the targeted coefficients (or predicted validation AZIM RMS / target),
// and which coefficient that is (none for the AZIM target).
struct TargetGap {
  double ratio = 0;
  std::optional<size_t> coefficient;  // free index
  bool Met() const { return ratio <= 1.0; }
};

// One point of the curve: the greedy design's first `positions` positions.
struct DesignStep {
  size_t positions = 0;
  SchedulePrediction prediction;
  TargetGap gap;
};

// --compare: an existing schedule, its predictions and what a designed one
// needs for the same sigmas.
struct ComparedSchedule {
  std::string path;
  size_t positions = 0;  // rows (a repeated position counts each time)
  SchedulePrediction prediction;
  TargetGap gap;
  double change_cost = 0;                 // in the file's row order
  // Fewest designed positions with a worst sigma/target (or AZIM) at most
  // this schedule's, and with every sigma at most its (empty: not within
  // max_positions).
  std::optional<size_t> designed_for_worst, designed_for_every;
};

struct Design {
  std::vector<std::string> names, units;  // free coefficients
  std::vector<double> target_sigma;       // per free coefficient; infinity where none
  size_t candidates = 0, min_positions = 0, max_positions = 0;
  std::vector<size_t> order;              // candidate indices in run order
  std::vector<StandAngles> schedule;      // the same positions
  std::vector<double> schedule_temp_c;    // empty without temperatures
  SchedulePrediction prediction;
  TargetGap gap;
  size_t greedy_positions = 0;  // where the greedy sequence met the target (exchange may need fewer)
  double change_cost = 0;
  std::vector<DesignStep> curve;
  std::optional<ComparedSchedule> compared;
  double time_ms = 0;
};

struct DesignOptions {
  std::string compare_path;  // --compare SCHEDULE.csv
  int jobs = 1;
  // Called as the design goes (the candidates prepared, each position the
  // greedy search adds, the refinement, the comparison), from the calling
  // thread; null: none.
  std::function<void(const std::string& what)> progress;
};

Design RunDesign(const DesignConfig& config, const PluginRegistry& plugins, const DesignOptions& options = {});

}  // namespace incal

#endif  // INCAL_JOBS_DESIGN_H_
