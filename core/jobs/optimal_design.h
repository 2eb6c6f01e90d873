// The choice of stand positions (docs/design.md, "The criterion"): greedy
// addition of the candidate that most improves the criterion, then
// exchange (swap a chosen position for an unused one while the criterion
// improves), on the linearised information of StandInformation.
//
// Criteria, over the covariance C = M^-1 of a schedule's information M:
// - kWorstSigma: sum_j (sigma_j / t_j)^32 over the coefficients with a
//   target t_j, a smooth stand-in for the worst sigma/target (the 32-norm
//   of the ratios: the targets bound every sigma). D-optimality (det M)
//   is blind to which coefficient stays poor and A-optimality (the sum of
//   the ratios squared) lets one lag behind while the others improve.
// - kAzimuth: trace(C H), H the sum over the candidates of the AZIM
//   gradients' outer products: the predicted AZIM variance averaged over
//   the candidates (L-optimality).
// A small prior (1e-6 in units of the targets, a prior sigma of 1000
// targets) keeps C finite while the first positions cannot yet determine
// every coefficient, so those are ranked too; it is negligible once they
// can. Adding a position of block A (rows x coefficients) with weight w
// changes C by -B^T S^-1 B, B = A C, S = I/w + A C A^T: ranking a candidate
// costs a rows x rows solve, not a factorisation.
#ifndef INCAL_JOBS_OPTIMAL_DESIGN_H_
#define INCAL_JOBS_OPTIMAL_DESIGN_H_

#include <vector>

#include <Eigen/Core>

#include "jobs/stand_information.h"

namespace incal {

enum class DesignCriterion { kWorstSigma, kAzimuth };

class DesignSearch {
 public:
  // weight: readings per position; scale: per free coefficient, its target
  // sigma (infinity: not part of kWorstSigma); jobs: threads ranking the
  // candidates (the choice does not depend on it: ties go to the lower index).
  DesignSearch(const StandInformation& candidates, double weight, const std::vector<double>& scale,
               DesignCriterion criterion, int jobs = 1);

  // Adds the best unused candidate; false when every candidate is used.
  bool AddBest();
  const std::vector<size_t>& chosen() const { return chosen_; }
  // `positions` improved by exchange (same count, each candidate once).
  std::vector<size_t> Exchange(std::vector<size_t> positions) const;
  // `positions` without the one whose loss the criterion feels least.
  std::vector<size_t> Drop(std::vector<size_t> positions) const;

 private:
  Eigen::MatrixXd ScaledInformation(const std::vector<size_t>& positions) const;
  // The criterion of information m itself.
  double Score(const Eigen::MatrixXd& m) const;
  // The criterion after adding each candidate to information m.
  std::vector<double> Scores(const Eigen::MatrixXd& m) const;

  std::vector<Eigen::MatrixXd> blocks_;  // columns scaled to the targets
  std::vector<bool> counted_;            // per coefficient, in kWorstSigma
  Eigen::MatrixXd azimuth_weight_;       // H, scaled, for kAzimuth
  double weight_;
  DesignCriterion criterion_;
  int jobs_;
  std::vector<size_t> chosen_;
  std::vector<bool> used_;
  Eigen::MatrixXd information_;  // scaled, with the prior
};

}  // namespace incal

#endif  // INCAL_JOBS_OPTIMAL_DESIGN_H_
