#include "problem/least_squares_problem.h"

#include <algorithm>
#include <cstring>

#include <Eigen/Core>

#include "base/parallel_for.h"
#include "problem/normal_equations_kernel.h"

namespace incal {
namespace {
// Stations per model call: large enough that the plugin boundary costs
// nothing measurable, small enough that scratch space stays in cache.
constexpr size_t kBatch = 256;
// Stations per chunk of the normal equations: the unit of their parallel
// sum, fixed so that the sums are the same on any number of threads.
constexpr size_t kChunk = 32 * kBatch;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace

ParameterMap ParameterMap::AllFree(const std::vector<double>& p) {
  ParameterMap m;
  m.base = p;
  m.free_index.resize(p.size());
  for (size_t i = 0; i < p.size(); ++i) m.free_index[i] = static_cast<int>(i);
  m.num_free = p.size();
  return m;
}

void ParameterMap::Fix(size_t coefficient) {
  if (free_index[coefficient] < 0) return;
  free_index[coefficient] = -1;
  num_free = 0;
  for (auto& f : free_index)
    if (f >= 0) f = static_cast<int>(num_free++);
}

std::vector<double> ParameterMap::ToFree(const std::vector<double>& p) const {
  std::vector<double> x(num_free);
  for (size_t i = 0; i < p.size(); ++i)
    if (free_index[i] >= 0) x[free_index[i]] = p[i];
  return x;
}

std::vector<double> ParameterMap::ToFull(const double* x) const {
  std::vector<double> p = base;
  for (size_t i = 0; i < p.size(); ++i)
    if (free_index[i] >= 0) p[i] = x[free_index[i]];
  return p;
}

LeastSquaresProblem::LeastSquaresProblem(const Dataset& data, const Model& model, const Objective& objective,
                                         std::vector<size_t> stations, ParameterMap map,
                                         const TemperatureTerms* temperature)
    : data_(data),
      model_(model),
      objective_(objective),
      temperature_(temperature),
      stations_(std::move(stations)),
      map_(std::move(map)) {
  // The objective's reference coefficients follow the model's (expanded) ones.
  model_size_ = map_.base.size() - objective_.reference_parameters().size();
  for (const auto& g : objective_.groups()) {
    group_offset_.push_back(num_residuals_);
    num_residuals_ += g.rows_per_station * stations_.size();
    std::vector<size_t> cols;
    for (int t : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC})
      if (g.triads & INCAL_TRIAD_BIT(t)) cols.insert(cols.end(), model_.columns(t).begin(), model_.columns(t).end());
    if (temperature_) {  // the same columns for each temperature block
      const size_t base = cols.size(), P = temperature_->base_parameters();
      for (int k = 1; k <= temperature_->order(); ++k)
        for (size_t c = 0; c < base; ++c) cols.push_back(cols[c] + k * P);
    }
    for (size_t e : g.reference_columns) cols.push_back(model_size_ + e);
    group_columns_.push_back(cols);
  }
  group_offset_.push_back(num_residuals_);
}

namespace {

// Per-thread scratch reused across calls: evaluation stays reentrant (each
// thread has its own) without allocating and faulting in fresh pages on
// every solver iteration.
struct Scratch {
  std::vector<double> raw_g, raw_b, out_g, out_b, jac_g, jac_b, r, jac, params, jac_t;
  static void Grow(std::vector<double>& v, size_t n) {
    if (v.size() < n) v.resize(n);
  }
  // Room for batches of nb stations: cg, cb model columns per triad, at
  // most max_rows residuals and max_cols columns per station and group.
  void Reserve(size_t nb, size_t cg, size_t cb, size_t max_rows, size_t max_cols, bool jacobian, bool temperature) {
    for (auto* v : {&raw_g, &raw_b, &out_g, &out_b}) Grow(*v, 3 * nb);
    Grow(r, max_rows * nb);
    if (!jacobian) return;
    Grow(jac_g, 3 * nb * cg);
    Grow(jac_b, 3 * nb * cb);
    Grow(jac, max_rows * nb * max_cols);
    if (temperature) Grow(jac_t, max_rows * nb * max_cols);
  }
};
thread_local Scratch t_scratch;

// A group's Jacobian rows [J, J dT, J dT^2, ..., reference columns] from the
// objective's [J, reference columns], for n stations of `rows` rows each.
inline void ExpandTemperatureColumns(const TemperatureTerms& t, const size_t* idx, size_t n, size_t rows,
                                     size_t base, size_t extra, const double* jac, double* out) {
  for (size_t i = 0; i < n; ++i) {
    const double d = t.dT(idx[i]);
    for (size_t row = 0; row < rows; ++row) {
      const double* in = jac + (i * rows + row) * (base + extra);
      double power = 1.0;
      for (int k = 0; k <= t.order(); ++k, power *= d)
        for (size_t c = 0; c < base; ++c) *out++ = in[c] * power;
      for (size_t c = 0; c < extra; ++c) *out++ = in[base + c];
    }
  }
}

}  // namespace

template <class Body>
void LeastSquaresProblem::ForEachBatch(const double* x, bool with_jacobian, Body body, size_t begin,
                                       size_t end) const {
  if (end == 0) end = stations_.size();
  const std::vector<double> p = map_.ToFull(x);
  const bool use_g = model_.UsesTriad(INCAL_TRIAD_GRAVITY), use_b = model_.UsesTriad(INCAL_TRIAD_MAGNETIC);
  const size_t cg = use_g ? model_.columns(INCAL_TRIAD_GRAVITY).size() : 0;
  const size_t cb = use_b ? model_.columns(INCAL_TRIAD_MAGNETIC).size() : 0;
  const size_t nb = std::min(kBatch, end - begin);
  size_t max_rows = 0, max_cols = 0;
  for (size_t k = 0; k < group_columns_.size(); ++k) {
    max_rows = std::max<size_t>(max_rows, objective_.groups()[k].rows_per_station);
    max_cols = std::max(max_cols, group_columns_[k].size());
  }
  Scratch& sc = t_scratch;
  sc.Reserve(nb, cg, cb, max_rows, max_cols, with_jacobian, temperature_ != nullptr);
  double *raw_g = sc.raw_g.data(), *raw_b = sc.raw_b.data(), *out_g = sc.out_g.data(), *out_b = sc.out_b.data();
  double *jac_g = sc.jac_g.data(), *jac_b = sc.jac_b.data(), *r = sc.r.data(), *jac = sc.jac.data();

  for (size_t first = begin; first < end; first += kBatch) {
    const size_t n = std::min(kBatch, end - first);
    const size_t* idx = stations_.data() + first;
    // A run of consecutive stations is passed in place; others are gathered.
    const bool contiguous = idx[n - 1] - idx[0] == n - 1;
    if (!contiguous)
      for (size_t i = 0; i < n; ++i) {
        if (use_g) std::copy_n(&data_.raw_g[3 * idx[i]], 3, raw_g + 3 * i);
        if (use_b) std::copy_n(&data_.raw_b[3 * idx[i]], 3, raw_b + 3 * i);
      }
    const incal_model_eval req = EvalRequest(n, !use_g ? nullptr : contiguous ? &data_.raw_g[3 * idx[0]] : raw_g,
                                             !use_b ? nullptr : contiguous ? &data_.raw_b[3 * idx[0]] : raw_b, out_g,
                                             out_b, with_jacobian ? jac_g : nullptr, with_jacobian ? jac_b : nullptr);
    EvaluateBatch(model_, p.data(), temperature_, idx, 0, req, &sc.params);
    ModelBatch mb{n, req.out_g, req.out_b, req.jac_g, req.jac_b, cg, cb, p.data() + model_size_};
    for (size_t k = 0; k < group_columns_.size(); ++k) {
      objective_.Evaluate(k, idx, mb, r, with_jacobian ? jac : nullptr);
      const double* jk = with_jacobian ? jac : nullptr;
      if (with_jacobian && temperature_) {
        const size_t extra = objective_.groups()[k].reference_columns.size();
        const size_t base = (group_columns_[k].size() - extra) / (temperature_->order() + 1);
        ExpandTemperatureColumns(*temperature_, idx, n, objective_.groups()[k].rows_per_station, base, extra, jac,
                                 sc.jac_t.data());
        jk = sc.jac_t.data();
      }
      body(k, first, n, r, jk);
    }
  }
}

// Over all stations a station block has exactly the problem's layout.
void LeastSquaresProblem::Residuals(const double* x, double* r) const {
  StationBlock(x, 0, stations_.size(), r, nullptr);
}

void LeastSquaresProblem::Jacobian(const double* x, double* r, double* jac) const {
  StationBlock(x, 0, stations_.size(), r, jac);
}

size_t LeastSquaresProblem::residuals_per_station() const {
  size_t rows = 0;
  for (const auto& g : objective_.groups()) rows += g.rows_per_station;
  return rows;
}

void LeastSquaresProblem::StationBlock(const double* x, size_t first, size_t count, double* r, double* jac) const {
  const size_t P = map_.num_free;
  if (jac) std::fill_n(jac, residuals_per_station() * count * P, 0.0);
  std::vector<size_t> block_offset(group_columns_.size());
  for (size_t k = 1; k < block_offset.size(); ++k)
    block_offset[k] = block_offset[k - 1] + objective_.groups()[k - 1].rows_per_station * count;
  ForEachBatch(
      x, jac != nullptr,
      [&](size_t k, size_t batch_first, size_t n, const double* rb, const double* jb) {
        const size_t rows = objective_.groups()[k].rows_per_station;
        const size_t row0 = block_offset[k] + rows * (batch_first - first);
        if (r) std::copy_n(rb, rows * n, r + row0);
        if (!jac) return;
        const std::vector<size_t>& cols = group_columns_[k];
        for (size_t i = 0; i < rows * n; ++i)
          for (size_t c = 0; c < cols.size(); ++c) {
            const int f = map_.free_index[cols[c]];
            if (f >= 0) jac[(row0 + i) * P + f] = jb[i * cols.size() + c];
          }
      },
      first, first + count);
}

namespace {

// Per-group sums of J^T J, J^T r, r^T r and rows, over each group's own
// columns (compact: a group touches only some coefficients).
struct GroupSums {
  std::vector<Eigen::MatrixXd> A;
  std::vector<Eigen::VectorXd> b;
  std::vector<double> rss;
  std::vector<size_t> rows;

  static GroupSums Zero(const std::vector<std::vector<size_t>>& group_columns) {
    const size_t K = group_columns.size();
    GroupSums z{std::vector<Eigen::MatrixXd>(K), std::vector<Eigen::VectorXd>(K), std::vector<double>(K, 0.0),
                std::vector<size_t>(K, 0)};
    for (size_t k = 0; k < K; ++k) {
      z.A[k] = Eigen::MatrixXd::Zero(group_columns[k].size(), group_columns[k].size());
      z.b[k] = Eigen::VectorXd::Zero(group_columns[k].size());
    }
    return z;
  }
  void Add(const GroupSums& o) {
    for (size_t k = 0; k < A.size(); ++k) {
      A[k] += o.A[k];
      b[k] += o.b[k];
      rss[k] += o.rss[k];
      rows[k] += o.rows[k];
    }
  }
};

// The compact sums scattered to the free coefficients' rows and columns.
std::vector<GroupNormalEquations> ScatterToFree(const GroupSums& total,
                                                const std::vector<std::vector<size_t>>& group_columns,
                                                const ParameterMap& map) {
  const size_t P = map.num_free;
  std::vector<GroupNormalEquations> out(group_columns.size());
  for (size_t k = 0; k < out.size(); ++k) out[k].rss = total.rss[k], out[k].rows = total.rows[k];
  for (size_t k = 0; k < out.size(); ++k) {
    const std::vector<size_t>& cols = group_columns[k];
    const Eigen::MatrixXd& full = total.A[k];
    out[k].jtj = Eigen::MatrixXd::Zero(P, P);
    out[k].jtr = Eigen::VectorXd::Zero(P);
    for (size_t i = 0; i < cols.size(); ++i) {
      const int fi = map.free_index[cols[i]];
      if (fi < 0) continue;
      out[k].jtr[fi] = total.b[k][i];
      for (size_t j = 0; j < cols.size(); ++j) {
        const int fj = map.free_index[cols[j]];
        if (fj >= 0) out[k].jtj(fi, fj) = full(i, j);
      }
    }
  }
  return out;
}

}  // namespace

std::vector<GroupNormalEquations> LeastSquaresProblem::NormalEquationsByGroup(const double* x) const {
  const size_t P = map_.num_free;
  {
    std::lock_guard<std::mutex> lock(last_mutex_);
    if (last_x_.size() == P && std::memcmp(last_x_.data(), x, P * sizeof(double)) == 0) return last_normal_equations_;
  }
  // Accumulate in each group's compact columns per chunk, in chunk order.
  const size_t chunks = ChunkCount(stations_.size(), kChunk);
  std::vector<GroupSums> part(chunks);
  ParallelForChunks(threads_, stations_.size(), kChunk, [&](size_t c, size_t first, size_t last) {
    GroupSums s = GroupSums::Zero(group_columns_);
    ForEachBatch(
        x, true,
        [&](size_t k, size_t, size_t m, const double* rb, const double* jb) {
          const size_t rows = objective_.groups()[k].rows_per_station * m;
          internal::AccumulateNormalEquations(jb, rb, rows, group_columns_[k].size(), s.A[k], s.b[k]);
          s.rss[k] += Eigen::Map<const Eigen::VectorXd>(rb, rows).squaredNorm();
          s.rows[k] += rows;
        },
        first, last);
    part[c] = std::move(s);
  });
  GroupSums total = chunks ? std::move(part[0]) : GroupSums::Zero(group_columns_);
  for (size_t c = 1; c < chunks; ++c) total.Add(part[c]);
  std::vector<GroupNormalEquations> out = ScatterToFree(total, group_columns_, map_);
  std::lock_guard<std::mutex> lock(last_mutex_);
  last_x_.assign(x, x + P);
  last_normal_equations_ = out;
  return out;
}

namespace {
template <class F>
int Guarded(void* c, F f) {
  auto* ctx = static_cast<SolveContext*>(c);
  try {
    f(*ctx->problem);
    return 0;
  } catch (const std::exception& e) {
    ctx->SetLastError(e.what());
    return 1;
  }
}
}  // namespace

incal_problem LeastSquaresProblem::CProblem(SolveContext* ctx) const {
  ctx->problem = this;
  incal_problem p{};
  p.context = ctx;
  p.num_parameters = map_.num_free;
  p.num_residuals = num_residuals_;
  p.residuals = [](void* c, const double* x, double* r) {
    return Guarded(c, [&](const LeastSquaresProblem& self) { self.Residuals(x, r); });
  };
  p.jacobian = [](void* c, const double* x, double* r, double* j) {
    return Guarded(c, [&](const LeastSquaresProblem& self) { self.Jacobian(x, r, j); });
  };
  p.normal_equations = [](void* c, const double* x, double* cost, double* jtj, double* jtr) {
    return Guarded(c, [&](const LeastSquaresProblem& self) {
      const size_t P = self.num_parameters();
      Eigen::Map<RowMatrix> A(jtj, P, P);
      Eigen::Map<Eigen::VectorXd> b(jtr, P);
      A.setZero();
      b.setZero();
      double rss = 0;
      for (const auto& g : self.NormalEquationsByGroup(x)) {
        A += g.jtj;
        b += g.jtr;
        rss += g.rss;
      }
      *cost = 0.5 * rss;
    });
  };
  p.num_stations = stations_.size();
  p.residuals_per_station = residuals_per_station();
  p.station_block = [](void* c, const double* x, size_t first, size_t count, double* r, double* j) {
    return Guarded(c, [&](const LeastSquaresProblem& self) { self.StationBlock(x, first, count, r, j); });
  };
  p.on_iteration = [](void* c, int iteration, double cost) {
    auto* ctx = static_cast<SolveContext*>(c);
    return ctx->on_iteration ? ctx->on_iteration(iteration, cost) : 0;
  };
  return p;
}

}  // namespace incal
