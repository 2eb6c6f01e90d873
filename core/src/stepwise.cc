#include "incal/stepwise.h"

#include "incal/errors.h"

namespace incal {

std::vector<std::vector<size_t>> StepwiseSteps(const Model& model, const CoefficientTable& t, const std::string& cfg) {
  std::vector<std::vector<size_t>> steps;
  for (int group : {INCAL_GROUP_GRAVITY, INCAL_GROUP_MAGNETIC})
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<size_t> step;
      bool has_scale = false;
      for (size_t i = 0; i < t.names.size(); ++i) {
        const int k = t.kinds[i];
        if (t.groups[i] != group || t.axes[i] != axis) continue;
        if (k != INCAL_KIND_SCALE && k != INCAL_KIND_BIAS && k != INCAL_KIND_NONLINEAR) continue;
        step.push_back(i);
        has_scale |= k == INCAL_KIND_SCALE;
      }
      const bool uses = model.UsesTriad(group == INCAL_GROUP_GRAVITY ? INCAL_TRIAD_GRAVITY : INCAL_TRIAD_MAGNETIC);
      if (uses && !has_scale)
        throw ConfigError(cfg + ": strategy: stepwise needs a per-axis scale coefficient for every sensor; model '" +
                          model.name() + "' has none for the " + GroupName(group) + " " + "xyz"[axis] +
                          " axis (a full matrix cannot be fitted sensor by sensor; use strategy: joint)");
      if (!step.empty()) steps.push_back(step);
    }
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<size_t> step;
    for (size_t i = 0; i < t.names.size(); ++i) {
      const bool angle = t.kinds[i] == INCAL_KIND_ANGLE;
      if ((pass == 0 && angle && t.groups[i] == INCAL_GROUP_GRAVITY) ||
          (pass == 1 && angle && t.groups[i] == INCAL_GROUP_MAGNETIC) ||
          (pass == 2 && t.groups[i] == INCAL_GROUP_ALIGNMENT))
        step.push_back(i);
    }
    if (!step.empty()) steps.push_back(step);
  }
  std::vector<bool> covered(t.names.size(), false);
  for (const auto& st : steps)
    for (size_t i : st) covered[i] = true;
  for (size_t i = 0; i < covered.size(); ++i)
    if (!covered[i])
      throw ConfigError(cfg + ": strategy: stepwise has no step for coefficient '" + t.names[i] + "' of model '" +
                        model.name() + "'; use strategy: joint");
  return steps;
}

}  // namespace incal
