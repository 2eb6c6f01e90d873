#include "fit/invariant_gauge.h"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include "base/number_text.h"

namespace incal {
namespace {

// Stations the gauge is found from: the fit stations, thinned to at most
// this many (a rotation is expressible by a model or not; a few thousand
// stations decide it as well as a million).
constexpr size_t kMaxStations = 2000;

// The corrected vectors V of the gauge's stations and their derivative J
// over the free coefficients, rows relative to each triad's total so that a
// rotation's components on the two triads' coefficients weigh alike.
struct GaugeLinearisation {
  std::vector<int> triads;
  std::vector<size_t> stations;
  Eigen::MatrixXd J;
  std::vector<Eigen::Vector3d> V;  // per triad, per station
};

GaugeLinearisation Linearise(const FitSetup& setup, const std::vector<double>& p) {
  const Model& model = *setup.model;
  const Dataset& d = *setup.data;
  const ParameterMap& map = setup.map;
  const TemperatureTerms* temperature = setup.temperature.get();
  const int order = temperature ? temperature->order() : 0;
  const size_t P = model.num_parameters();
  GaugeLinearisation L;
  for (int t : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC})
    if (model.UsesTriad(t)) L.triads.push_back(t);
  const size_t stride = (setup.fit_stations.size() + kMaxStations - 1) / kMaxStations;
  for (size_t i = 0; i < setup.fit_stations.size(); i += std::max<size_t>(1, stride))
    L.stations.push_back(setup.fit_stations[i]);
  const size_t n = L.stations.size(), rows = 3 * n * L.triads.size(), F = map.num_free;
  if (n == 0 || F == 0) return L;
  L.J = Eigen::MatrixXd::Zero(rows, F);
  L.V.resize(n * L.triads.size());
  std::vector<double> out_g(3 * n), out_b(3 * n), jac_g(3 * n * model.columns(0).size()),
      jac_b(3 * n * model.columns(1).size()), gathered_g(3 * n), gathered_b(3 * n), scratch;
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      if (model.UsesTriad(INCAL_TRIAD_GRAVITY)) gathered_g[3 * i + k] = d.raw_g[3 * L.stations[i] + k];
      if (model.UsesTriad(INCAL_TRIAD_MAGNETIC)) gathered_b[3 * i + k] = d.raw_b[3 * L.stations[i] + k];
    }
  const incal_model_eval req = EvalRequest(n, model.UsesTriad(INCAL_TRIAD_GRAVITY) ? gathered_g.data() : nullptr,
                                           model.UsesTriad(INCAL_TRIAD_MAGNETIC) ? gathered_b.data() : nullptr,
                                           out_g.data(), out_b.data(), jac_g.data(), jac_b.data());
  EvaluateBatch(model, p.data(), temperature, L.stations.data(), 0, req, &scratch);
  const ReferenceField& ref = setup.config->reference;
  for (size_t ti = 0; ti < L.triads.size(); ++ti) {
    const int t = L.triads[ti];
    const double w = 1.0 / (t == INCAL_TRIAD_GRAVITY ? ref.gravity : ref.field_nT);
    const std::vector<size_t>& cols = model.columns(t);
    const double* out = t == INCAL_TRIAD_GRAVITY ? out_g.data() : out_b.data();
    const double* jac = t == INCAL_TRIAD_GRAVITY ? jac_g.data() : jac_b.data();
    for (size_t i = 0; i < n; ++i) {
      L.V[ti * n + i] = w * Eigen::Vector3d(out[3 * i], out[3 * i + 1], out[3 * i + 2]);
      const double dT = temperature ? temperature->dT(L.stations[i]) : 0.0;
      for (int k = 0; k < 3; ++k) {
        const size_t row = 3 * (ti * n + i) + k;
        for (size_t c = 0; c < cols.size(); ++c) {
          double power = 1.0;
          for (int j = 0; j <= order; ++j, power *= dT) {
            const int f = map.free_index[cols[c] + j * P];
            if (f >= 0) L.J(row, f) += w * jac[(3 * i + k) * cols.size() + c] * power;
          }
        }
      }
    }
  }
  return L;
}

// A rotation (times dT^j with temperature terms) the model can express.
struct GaugeDirection {
  Eigen::VectorXd scaled;  // in D-scaled free coefficients
  std::string what;
};

std::vector<GaugeDirection> GaugeDirections(const FitSetup& setup, const GaugeLinearisation& L) {
  const TemperatureTerms* temperature = setup.temperature.get();
  const int order = temperature ? temperature->order() : 0;
  const size_t n = L.stations.size();
  Eigen::VectorXd D = L.J.colwise().norm().transpose();
  for (Eigen::Index i = 0; i < D.size(); ++i) D[i] = D[i] > 0 ? D[i] : 1.0;
  const Eigen::MatrixXd Js = L.J * D.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Js);
  std::vector<GaugeDirection> gauge;
  const char* axis = "xyz";
  const std::string whose = L.triads.size() == 2 ? "both triads together (the dip sees only their relative rotation)"
                            : L.triads[0] == INCAL_TRIAD_GRAVITY ? "the gravity triad"
                                                                 : "the magnetic triad";
  for (int j = 0; j <= order; ++j)
    for (int a = 0; a < 3; ++a) {
      Eigen::VectorXd target(L.J.rows());
      for (size_t v = 0; v < L.V.size(); ++v) {
        const double dT = temperature ? temperature->dT(L.stations[v % n]) : 0.0;
        target.segment<3>(3 * v) = Eigen::Vector3d::Unit(a).cross(L.V[v]) * std::pow(dT, j);
      }
      if (!(target.norm() > 0)) continue;
      const Eigen::VectorXd dx = qr.solve(target);
      if (!((Js * dx - target).norm() < 1e-6 * target.norm())) continue;
      gauge.push_back({dx, std::string("rotation about ") + axis[a] + " of " + whose +
                               (j ? " (times dT" + (j > 1 ? "^" + std::to_string(j) : std::string()) + ")" : "")});
    }
  return gauge;
}

}  // namespace

void FixInvariantGauge(FitSetup* setup, FitResult* r) {
  const ParameterMap& map = setup->map;
  const std::vector<double>& p = setup->start.empty() ? r->prepared.initial : setup->start;
  const GaugeLinearisation L = Linearise(*setup, p);
  const size_t F = map.num_free;
  if (L.stations.empty() || F == 0) return;
  std::vector<GaugeDirection> gauge = GaugeDirections(*setup, L);

  // One coefficient held per direction, a rotational one where it can be;
  // later directions are first cleared of the components of the
  // coefficients already held.
  std::vector<size_t> free_to_full(F);
  for (size_t i = 0; i < map.free_index.size(); ++i)
    if (map.free_index[i] >= 0) free_to_full[map.free_index[i]] = i;
  std::vector<size_t> held;
  for (size_t g = 0; g < gauge.size(); ++g) {
    Eigen::VectorXd& v = gauge[g].scaled;
    const double top = v.cwiseAbs().maxCoeff();
    if (!(top > 0)) continue;
    long pick = -1;
    for (int pass = 0; pass < 2 && pick < 0; ++pass)
      for (size_t f = 0; f < F && pick < 0; ++f) {
        const int kind = setup->table.kinds[free_to_full[f]];
        const bool rotational = kind == INCAL_KIND_MATRIX || kind == INCAL_KIND_ANGLE;
        if ((pass == 0 && !rotational) || std::fabs(v[f]) < 0.5 * top) continue;
        pick = static_cast<long>(f);
      }
    for (size_t h = g + 1; h < gauge.size(); ++h) gauge[h].scaled -= gauge[h].scaled[pick] / v[pick] * v;
    held.push_back(free_to_full[pick]);
    r->prepared.gauge.push_back(gauge[g].what + ": " + setup->table.names[free_to_full[pick]] + " held at " +
                                FormatG(p[free_to_full[pick]], 6));
  }
  for (size_t i : held) {
    setup->map.base[i] = p[i];
    setup->map.Fix(i);
    r->prepared.gauge_fixed.push_back(setup->table.names[i]);
  }
}

}  // namespace incal
