#include "jobs/optimal_design.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/parallel_for.h"

namespace incal {
namespace {

constexpr double kPrior = 1e-6;  // scaled information of the prior, per coefficient
constexpr double kPower = 16;  // (sigma/target)^32 = (variance ratio)^16
constexpr int kMaxExchangePasses = 20;

// log sum_j v_j^kPower over the counted j, without overflow.
double LogPowerSum(const Eigen::VectorXd& v, const std::vector<bool>& counted) {
  double top = -std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < v.size(); ++j)
    if (counted[j]) top = std::max(top, kPower * std::log(std::max(v[j], 1e-300)));
  double s = 0;
  for (Eigen::Index j = 0; j < v.size(); ++j)
    if (counted[j]) s += std::exp(kPower * std::log(std::max(v[j], 1e-300)) - top);
  return top + std::log(s);
}

}  // namespace

DesignSearch::DesignSearch(const StandInformation& candidates, double weight, const std::vector<double>& scale,
                           DesignCriterion criterion, int jobs)
    : weight_(weight), criterion_(criterion), jobs_(jobs), used_(candidates.size(), false) {
  Eigen::VectorXd s(static_cast<Eigen::Index>(scale.size()));
  for (size_t j = 0; j < scale.size(); ++j) {
    counted_.push_back(std::isfinite(scale[j]));
    s[static_cast<Eigen::Index>(j)] = std::isfinite(scale[j]) ? scale[j] : 1.0;
  }
  blocks_.reserve(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) blocks_.push_back(candidates.Block(i) * s.asDiagonal());
  if (criterion == DesignCriterion::kAzimuth) {
    azimuth_weight_ = s.asDiagonal() * candidates.AzimuthWeight() * s.asDiagonal();  // C = D C' D
  }
  information_ = ScaledInformation({});
}

Eigen::MatrixXd DesignSearch::ScaledInformation(const std::vector<size_t>& positions) const {
  const Eigen::Index p = blocks_.empty() ? 0 : blocks_[0].cols();
  Eigen::MatrixXd m = kPrior * Eigen::MatrixXd::Identity(p, p);
  for (size_t i : positions) m.noalias() += weight_ * blocks_[i].transpose() * blocks_[i];
  return m;
}

double DesignSearch::Score(const Eigen::MatrixXd& m) const {
  const Eigen::MatrixXd c = m.llt().solve(Eigen::MatrixXd::Identity(m.rows(), m.cols()));
  return criterion_ == DesignCriterion::kAzimuth ? (c * azimuth_weight_).trace() : LogPowerSum(c.diagonal(), counted_);
}

std::vector<size_t> DesignSearch::Drop(std::vector<size_t> positions) const {
  const Eigen::MatrixXd m = ScaledInformation(positions);
  size_t best = 0;
  double best_score = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < positions.size(); ++k) {
    const double score = Score(m - weight_ * blocks_[positions[k]].transpose() * blocks_[positions[k]]);
    if (score < best_score) best = k, best_score = score;
  }
  positions.erase(positions.begin() + static_cast<long>(best));
  return positions;
}

std::vector<double> DesignSearch::Scores(const Eigen::MatrixXd& m) const {
  const Eigen::Index p = m.rows();
  const Eigen::MatrixXd c = m.llt().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::VectorXd diagonal = c.diagonal();
  const double trace = criterion_ == DesignCriterion::kAzimuth ? (c * azimuth_weight_).trace() : 0.0;
  std::vector<double> scores(blocks_.size());
  ParallelForChunks(jobs_, blocks_.size(), 64, [&](size_t, size_t first, size_t last) {
    for (size_t i = first; i < last; ++i) {
      const Eigen::MatrixXd b = blocks_[i] * c;  // A C
      Eigen::MatrixXd s = b * blocks_[i].transpose();
      s.diagonal().array() += 1.0 / weight_;
      const Eigen::MatrixXd x = s.llt().solve(b);  // S^-1 A C
      if (criterion_ == DesignCriterion::kAzimuth) {
        scores[i] = trace - ((x * azimuth_weight_).array() * b.array()).sum();
      } else {
        const Eigen::VectorXd after = diagonal - (x.array() * b.array()).colwise().sum().transpose().matrix();
        scores[i] = LogPowerSum(after, counted_);
      }
    }
  });
  return scores;
}

bool DesignSearch::AddBest() {
  const std::vector<double> scores = Scores(information_);
  size_t best = blocks_.size();
  for (size_t i = 0; i < blocks_.size(); ++i)
    if (!used_[i] && (best == blocks_.size() || scores[i] < scores[best])) best = i;
  if (best == blocks_.size()) return false;
  used_[best] = true;
  chosen_.push_back(best);
  information_.noalias() += weight_ * blocks_[best].transpose() * blocks_[best];
  return true;
}

std::vector<size_t> DesignSearch::Exchange(std::vector<size_t> positions) const {
  std::vector<bool> used(blocks_.size(), false);
  for (size_t i : positions) used[i] = true;
  Eigen::MatrixXd m = ScaledInformation(positions);
  for (int pass = 0; pass < kMaxExchangePasses; ++pass) {
    bool swapped = false;
    for (size_t& k : positions) {
      const Eigen::MatrixXd without = m - weight_ * blocks_[k].transpose() * blocks_[k];
      const std::vector<double> scores = Scores(without);
      size_t best = k;
      for (size_t i = 0; i < blocks_.size(); ++i)
        if (!used[i] && scores[i] < scores[best] - 1e-9 * (1.0 + std::fabs(scores[best]))) best = i;
      if (best == k) continue;
      used[k] = false, used[best] = true;
      k = best;
      m = without + weight_ * blocks_[best].transpose() * blocks_[best];
      swapped = true;
    }
    if (!swapped) break;
  }
  return positions;
}

}  // namespace incal
