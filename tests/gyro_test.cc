// The rate triad (issue 27): linear21's rate coefficients (analytic
// Jacobian against central differences and the Jet path), the motion
// residual's Jacobian, truth and sigmas on simulated tumbles, the Xsens
// recording side by side with imu_tk, and the bad input the issue names.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "base/errors.h"
#include "fit/fit.h"
#include "fit/rate_series_fit.h"
#include "fit/static_fit.h"
#include "geometry/rate_integration.h"
#include "jobs/tumble_series.h"
#include "problem/rate_motion_problem.h"
#include "test_support.h"

namespace incal {
namespace {

std::shared_ptr<Model> RateModel(const OptionList& extra = {}) {
  OptionList options = {{"rate", "true"}};
  options.insert(options.end(), extra.begin(), extra.end());
  return std::make_shared<Model>(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "linear21", "model.plugin"), options,
                                 "model.options");
}

size_t Index(const Model& m, const std::string& name) {
  const auto& n = m.parameter_names();
  return static_cast<size_t>(std::find(n.begin(), n.end(), name) - n.begin());
}

// A gyro as the Xsens one: about 4800 counts per rad/s, biases near 32768
// counts, misalignments of a few hundredths; the accelerometer likewise.
std::vector<double> Truth(const Model& m, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<double> p = m.Nominal(1.0 / 414.0, 1.0);
  for (const char* a : {"x", "y", "z"}) {
    p[Index(m, std::string("K_G") + a)] *= 1 + 0.005 * n01(rng);
    p[Index(m, std::string("B_G") + a)] = -p[Index(m, std::string("K_G") + a)] * (32768 + 400 * n01(rng));
    const double k = (1 + 0.005 * n01(rng)) / 4800.0;
    p[Index(m, std::string("K_W") + a)] = k;
    p[Index(m, std::string("B_W") + a)] = -k * (32768 + 300 * n01(rng));
  }
  for (const char* q : {"Qg1", "Qg2", "Qg3"}) p[Index(m, q)] = 0.01 * n01(rng);
  for (int i = 1; i <= 6; ++i) p[Index(m, "Qw" + std::to_string(i))] = 0.02 * n01(rng);
  return p;
}

TEST(RateTriad, Linear21sRateTriadIsTheIdentityAtNominalAndItsJacobianIsRight) {
  const auto analytic = RateModel(), jet = RateModel({{"jacobian", "jet"}});
  ASSERT_TRUE(analytic->UsesTriad(INCAL_TRIAD_RATE));
  ASSERT_EQ(analytic->num_parameters(), 33u);
  const std::vector<size_t>& cols = analytic->columns(INCAL_TRIAD_RATE);
  ASSERT_EQ(cols.size(), 12u);
  for (size_t c : cols) EXPECT_EQ(analytic->group(c), INCAL_GROUP_RATE) << analytic->parameter_names()[c];
  // Without the option, the model is the 21 of today.
  const Model plain(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "linear21", "model.plugin"), {}, "model.options");
  EXPECT_EQ(plain.num_parameters(), 21u);
  EXPECT_FALSE(plain.UsesTriad(INCAL_TRIAD_RATE));

  const std::vector<double> raw = {0.3, -1.2, 2.5, 4000, -2000, 12000};
  std::vector<double> out(6);
  std::vector<double> nominal = analytic->Nominal(1.0, 1.0);
  incal_model_eval q = RateEvalRequest(2, raw.data(), out.data());
  q.params = nominal.data();
  analytic->Evaluate(q);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(out[i], raw[i]);

  std::mt19937_64 rng(7);
  const std::vector<double> p = Truth(*analytic, rng);
  const size_t C = cols.size();
  std::vector<double> ja(6 * C), jj(6 * C), o2(6);
  for (auto* m : {analytic.get(), jet.get()}) {
    incal_model_eval r = RateEvalRequest(2, raw.data(), out.data(), m == analytic.get() ? ja.data() : jj.data());
    r.params = p.data();
    m->Evaluate(r);
  }
  for (size_t k = 0; k < C; ++k) {
    std::vector<double> plus = p, minus = p;
    const double h = 1e-6 * std::max(1e-3, std::fabs(p[cols[k]]));
    plus[cols[k]] += h, minus[cols[k]] -= h;
    std::vector<double> op(6), om(6);
    for (auto [pp, oo] : {std::pair{&plus, &op}, std::pair{&minus, &om}}) {
      incal_model_eval r = RateEvalRequest(2, raw.data(), oo->data());
      r.params = pp->data();
      analytic->Evaluate(r);
    }
    for (int row = 0; row < 6; ++row) {
      const double fd = (op[row] - om[row]) / (2 * h);
      EXPECT_NEAR(ja[row * C + k], fd, 1e-6 * (std::fabs(fd) + 1)) << analytic->parameter_names()[cols[k]] << " row " << row;
      EXPECT_NEAR(ja[row * C + k], jj[row * C + k], 1e-12 * (std::fabs(fd) + 1)) << "jet";
    }
  }
}

// A simulated tumble's motions, for the residual's Jacobian.
struct Tumble {
  std::shared_ptr<Model> model = RateModel();
  std::vector<double> truth;
  Dataset series;
  explicit Tumble(unsigned long seed, TumbleSpec spec = {}) {
    std::mt19937_64 rng(seed);
    truth = Truth(*model, rng);
    series = SimulateTumble(*model, truth, spec, rng, "tumble");
  }
};

TEST(RateTriad, TheMotionResidualsJacobianMatchesCentralDifferences) {
  TumbleSpec spec;
  spec.poses = 4, spec.init_s = 2;
  const Tumble tb(3, spec);
  // Motions from the simulated schedule: still samples are where the rate is 0 in truth.
  const size_t still0 = 200, motion = 400, still = 300;
  std::vector<RateMotion> motions;
  std::vector<double> g(3 * tb.series.size());
  incal_model_eval q = TriadEvalRequest(INCAL_TRIAD_GRAVITY, tb.series.size(), tb.series.raw_g.data(), g.data());
  q.params = tb.truth.data();
  tb.model->Evaluate(q);
  for (size_t k = 0; k < spec.poses; ++k) {
    RateMotion m;
    m.first = still0 - 1 + k * (motion - 1 + still);
    m.last = m.first + motion;
    m.down_from = Eigen::Vector3d(&g[3 * m.first]).normalized();
    m.down_to = Eigen::Vector3d(&g[3 * m.last]).normalized();
    motions.push_back(m);
  }
  ParameterMap map = ParameterMap::AllFree(tb.truth);
  const std::vector<size_t>& cols = tb.model->columns(INCAL_TRIAD_RATE);
  for (size_t i = 0; i < tb.truth.size(); ++i)
    if (std::find(cols.begin(), cols.end(), i) == cols.end()) map.Fix(i);
  const RateMotionProblem problem(*tb.model, tb.series.time.data(), tb.series.raw_w.data(), motions, map);
  std::vector<double> x = map.ToFree(tb.truth);
  for (double& v : x) v *= 1.01;  // away from the solution
  const size_t P = x.size(), R = problem.num_residuals();
  std::vector<double> r(R), J(R * P);
  problem.Block(x.data(), 0, motions.size(), r.data(), J.data());
  // A scale or bias moves every rate of the motion (the corrected rate is
  // the small difference of K raw and B, raw ~ 32768): relative steps of
  // 1e-6 keep the truncation error (~h^2) near 1e-10 of the column, and
  // the integration's rounding (~1e-14 in r) as small; 1e-5 rad for angles.
  for (size_t k = 0; k < P; ++k) {
    std::vector<double> xp = x, xm = x, rp(R), rm(R);
    const int kind = tb.model->kind(cols[k]);
    const double h = kind == INCAL_KIND_ANGLE ? 1e-5 : 1e-6 * std::fabs(x[k]);
    xp[k] += h, xm[k] -= h;
    problem.Block(xp.data(), 0, motions.size(), rp.data(), nullptr);
    problem.Block(xm.data(), 0, motions.size(), rm.data(), nullptr);
    double column = 0, worst = 0;
    for (size_t i = 0; i < R; ++i) column = std::max(column, std::fabs(J[i * P + k]));
    for (size_t i = 0; i < R; ++i) worst = std::max(worst, std::fabs(J[i * P + k] - (rp[i] - rm[i]) / (2 * h)));
    EXPECT_LT(worst, 1e-6 * column) << "column " << k << " (largest entry " << column << ")";
  }
}

}  // namespace
}  // namespace incal

namespace incal {
namespace {

FitConfig TumbleFitConfig(const std::string& bias, double gravity = 9.80665) {
  const std::string yaml = "dataset: {path: tumble.csv, static: {window_s: 1.0, threshold: auto, init_s: 50, "
                           "min_interval_s: 1.0, min_intervals: 12, rate_bias: " + bias + "}}\n"
                           "reference: {gravity: " + std::to_string(gravity) + "}\n"
                           "model: {plugin: linear21, options: {rate: true}}\n"
                           "solver: {plugin: gauss-newton, options: {max_iterations: 100}}\n"
                           "objective: {kind: invariant}\nevaluation: {holdout: none}\noutput: {dir: out}\n";
  FitConfig c = FitConfigFromYaml(YAML::Load(yaml), "tumble.yaml");
  c.threads = 1;
  return c;
}

// Over 24 simulated tumbles (30 poses, MEMS-like noise), the rate
// coefficients' errors over their reported sigmas: mean near 0 and
// standard deviation within the 0.85-1.15, pooled over the 12
// rate coefficients of each tool. With the initial period's bias, B's
// sigma carries that mean's own error (and the scales' and angles' carry
// what it moves them by). Seeds are fixed: the same draw on every run.
TEST(RateTriad, TumblesGiveTheTruthWithinTheirSigmas) {
  for (const std::string bias : {"initial_period", "fitted"}) {
    const FitConfig config = TumbleFitConfig(bias);
    std::vector<double> z;
    double worst = 0;
    for (unsigned long tool = 0; tool < 24; ++tool) {
      const Tumble tb(100 + tool);
      const FitResult r = FitTimeSeries(config, test::BuildPlugins(), tb.series);
      ASSERT_TRUE(r.rate_series) << tool;
      ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
      for (const CoefficientReport& c : r.coefficients) {
        if (c.group != CoefficientGroup::kRate) continue;
        ASSERT_TRUE(c.sigma) << c.name;
        z.push_back((c.value - tb.truth[Index(*tb.model, c.name)]) / *c.sigma);
        worst = std::max(worst, std::fabs(z.back()));
      }
    }
    double mean = 0, var = 0;
    for (double v : z) mean += v / z.size();
    for (double v : z) var += (v - mean) * (v - mean) / (z.size() - 1);
    std::printf("rate_bias %s: %zu z-scores, mean %.3f, std %.3f, largest |z| %.2f\n", bias.c_str(), z.size(), mean,
                std::sqrt(var), worst);
    EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(static_cast<double>(z.size()))) << bias;
    EXPECT_GT(std::sqrt(var), 0.85) << bias;
    EXPECT_LT(std::sqrt(var), 1.15) << bias;
  }
}

}  // namespace
}  // namespace incal

namespace incal {
namespace {

Eigen::Matrix3d RowMajor(const YAML::Node& n) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = n[i][j].as<double>();
  return m;
}

// imu_tk's Xsens recording at imu_tk's threshold (38 intervals, 37
// motions), both triads fitted by incal, side by side with imu_tk's
// gyroscope result (data/imu_tk_xsens/imu_tk_results.json).
// - On incal's motions and gravity directions, imu_tk's own gyroscope
//   coefficients (T K (raw - b), b the first 50 s) give a cost no lower
//   than incal's fit: the same residual, minimised.
// - incal's scales, in imu_tk's frame and convention (the gyro's matrix
//   turned into imu_tk's accelerometer frame, its diagonal taken into the
//   scales), within 0.5% of imu_tk's.
// The README's table prints from here (the misalignments converted into
// imu_tk's accelerometer frame, docs/gyroscopes.md).
TEST(RateTriad, TheXsensRecordingSideBySideWithImuTk) {
  const std::string dir = std::string(INCAL_SOURCE_DIR) + "/data/imu_tk_xsens/";
  const YAML::Node ref = YAML::LoadFile(dir + "imu_tk_results.json");
  FitConfig fc = LoadFitConfig(std::string(INCAL_SOURCE_DIR) + "/configs/imu_tk_xsens_gyro.yaml",
                               {"dataset.static.multipliers=[6]"});
  fc.threads = 1;
  const FitResult r = Fit(fc, test::BuildPlugins());
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  ASSERT_TRUE(r.rate_series);
  const RateSeriesResult& rs = *r.rate_series;
  ASSERT_EQ(rs.motions.size() + 1, ref["static_intervals"]["selected_intervals"].as<size_t>());
  const Model& m = *r.model;
  const std::vector<double>& p = r.assessment.final_params;

  // incal's gravity directions and motions, rebuilt from its result.
  const Dataset s = ReadDataset(fc.dataset, {});  // the series (r.data holds its intervals' stations)
  const std::vector<StaticInterval>& iv = r.static_detection->intervals;
  std::vector<double> mean(3 * iv.size(), 0.0), down(3 * iv.size());
  for (size_t k = 0; k < iv.size(); ++k)
    for (size_t j = iv[k].first; j <= iv[k].last; ++j)
      for (int i = 0; i < 3; ++i) mean[3 * k + i] += s.raw_g[3 * j + i] / static_cast<double>(iv[k].samples());
  incal_model_eval q = TriadEvalRequest(INCAL_TRIAD_GRAVITY, iv.size(), mean.data(), down.data());
  q.params = p.data();
  m.Evaluate(q);

  // imu_tk's gyroscope on them, turned into incal's accelerometer frame:
  // the two accelerometer calibrations fix different gauges (incal's x
  // axis, imu_tk's z axis; docs/invariant.md), so their frames differ by a
  // small rotation F, the orthogonal part of A_imu_tk A_incal^-1 (each A
  // the calibration's matrix on raw counts).
  const YAML::Node a = ref["accelerometer"], g = ref["gyroscope"];
  Eigen::Matrix3d A_imu = RowMajor(a["T_matrix_row_major"]), A_incal = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) A_imu.col(k) *= a["scale_m_s2_per_count"][k].as<double>();
  {
    const double e[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double z[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    double o[9], oz[9];
    for (auto [in, out] : {std::pair{e, o}, std::pair{z, oz}}) {
      incal_model_eval qa = TriadEvalRequest(INCAL_TRIAD_GRAVITY, 3, in, out);
      qa.params = p.data();
      m.Evaluate(qa);
    }
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) A_incal(i, j) = o[3 * j + i] - oz[3 * j + i];
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> fsvd(A_imu * A_incal.inverse(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d F = fsvd.matrixU() * fsvd.matrixV().transpose();
  const Eigen::Matrix3d T = F.transpose() * RowMajor(g["T_matrix_row_major"]);
  Eigen::Vector3d K, b;
  for (int k = 0; k < 3; ++k)
    K[k] = g["scale_rad_s_per_count"][k].as<double>(), b[k] = g["bias_counts_from_initial_static_interval"][k].as<double>();
  // With imu_tk's bias, and with incal's (the same rule, the mean of the
  // first 50 s, differs from imu_tk's printed one by up to 0.009 counts).
  Eigen::Vector3d b_incal;
  for (int k = 0; k < 3; ++k)
    b_incal[k] = -p[Index(m, std::string("B_W") + "xyz"[k])] / p[Index(m, std::string("K_W") + "xyz"[k])];
  auto cost_of = [&](const Eigen::Vector3d& bias, double* rms_deg) {
    std::vector<double> w(s.raw_w.size());
    for (size_t j = 0; j < s.size(); ++j)
      Eigen::Map<Eigen::Vector3d>(w.data() + 3 * j) = T * K.asDiagonal() * (Eigen::Vector3d(&s.raw_w[3 * j]) - bias);
    double cost = 0, ss_deg = 0;
    for (size_t k = 0; k + 1 < iv.size(); ++k) {
      const Eigen::Vector3d from = Eigen::Vector3d(&down[3 * k]).normalized(),
                            to = Eigen::Vector3d(&down[3 * k + 3]).normalized();
      const Eigen::Vector3d v = TurnedVector(s.time.data(), w.data(), iv[k].last, iv[k + 1].first, from);
      cost += 0.5 * (to - v).squaredNorm();
      const double deg = 2 * std::asin((to - v).norm() / 2) * 180 / M_PI;
      ss_deg += deg * deg;
    }
    *rms_deg = std::sqrt(ss_deg / static_cast<double>(iv.size() - 1));
    return cost;
  };
  double imu_tk_rms_deg = 0, same_bias_rms_deg = 0;
  const double imu_tk_cost = cost_of(b, &imu_tk_rms_deg), same_bias_cost = cost_of(b_incal, &same_bias_rms_deg);

  // incal's scales in imu_tk's convention: W = M diag(K_W) (raw - b) = T' diag(s) (raw - b)
  // with T' unit-diagonal, so s_i = M_ii K_Wi.
  const double unit[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::vector<double> eval_out(9);
  std::vector<double> p0 = p;
  for (const char* bn : {"B_Wx", "B_Wy", "B_Wz"}) p0[Index(m, bn)] = 0;
  incal_model_eval qm = RateEvalRequest(3, unit, eval_out.data());
  qm.params = p0.data();
  m.Evaluate(qm);  // column j of M diag(K): the corrected rate of a unit raw reading on axis j
  const double own_rms_deg = rs.rms_deg;
  std::printf("37 motions on incal's gravity directions: incal cost %.7g, end-of-motion RMS %.4f deg; imu_tk's "
              "coefficients %.7g, %.4f deg (with incal's bias %.7g, %.4f deg); imu_tk on its own directions: cost "
              "%.7g; the accelerometer frames %.4f deg apart\n",
              rs.cost_final, own_rms_deg, imu_tk_cost, imu_tk_rms_deg, same_bias_cost, same_bias_rms_deg,
              g["final_cost"].as<double>(), Eigen::AngleAxisd(F).angle() * 180 / M_PI);
  EXPECT_LE(rs.cost_final, same_bias_cost * (1 + 1e-9));
  EXPECT_LE(own_rms_deg, imu_tk_rms_deg * 1.001);  // imu_tk's own bias: equal to 4 digits
  // incal's gyro matrix M diag(K) in imu_tk's accelerometer frame and
  // convention: F M diag(K) = T' diag(s), T' unit-diagonal.
  Eigen::Matrix3d MK;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) MK(i, j) = eval_out[3 * j + i];
  const Eigen::Matrix3d FMK = F * MK;
  const Eigen::Vector3d s_frame = FMK.diagonal();
  const Eigen::Matrix3d Tp = FMK * s_frame.cwiseInverse().asDiagonal();
  std::printf("in imu_tk's frame: scale %.6e %.6e %.6e; mis_yz %.6f mis_zy %.6f mis_zx %.6f mis_xz %.6f mis_xy %.6f "
              "mis_yx %.6f (imu_tk %.6f %.6f %.6f %.6f %.6f %.6f); bias counts %.3f %.3f %.3f\n",
              s_frame[0], s_frame[1], s_frame[2], -Tp(0, 1), Tp(0, 2), -Tp(1, 2), Tp(1, 0), -Tp(2, 0), Tp(2, 1),
              g["mis_yz"].as<double>(), g["mis_zy"].as<double>(), g["mis_zx"].as<double>(), g["mis_xz"].as<double>(),
              g["mis_xy"].as<double>(), g["mis_yx"].as<double>(), b_incal[0], b_incal[1], b_incal[2]);
  for (int k = 0; k < 3; ++k) {
    const double s_incal = eval_out[3 * k + k];  // M_kk K_Wk
    std::printf("scale %c: incal %.6e rad/s per count (%.3f counts per rad/s), imu_tk %.6e: ratio %.5f\n", "xyz"[k],
                s_incal, 1 / s_incal, K[k], s_incal / K[k]);
    EXPECT_NEAR(s_frame[k] / K[k], 1.0, 0.005) << "xyz"[k];  // the 0.5%; measured 4e-5
  }
}

}  // namespace
}  // namespace incal

namespace incal {
namespace {

// The bad input issue 27 names (docs/reliability.md): each exit code, the
// place its message names, and no output written.
class RateBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    TumbleSpec spec;
    spec.poses = 14;
    const Tumble tb(11, spec);
    csv_ = TumbleCsv(tb.series);
  }
  // Writes the series (edited) and the config (edited), runs `incal fit`.
  test::CommandResult Run(const std::function<void(std::string*)>& edit_csv, const std::string& config_extra,
                          const std::string& set = "") {
    std::string csv = csv_;
    if (edit_csv) edit_csv(&csv);
    test::WriteFile(dir_ / "tumble.csv", csv);
    test::WriteFile(dir_ / "fit.yaml",
                    "dataset: {path: tumble.csv, static: {init_s: 50, min_intervals: 12" + config_extra + "}}\n"
                    "reference: {gravity: 9.80665}\nmodel: {plugin: linear21, options: {rate: true}}\n"
                    "solver: {plugin: gauss-newton}\nobjective: {kind: invariant}\nevaluation: {holdout: none}\n"
                    "output: {dir: out}\n");
    return test::RunIncal("fit fit.yaml " + set, dir_.path().string());
  }
  void ExpectNothingWritten() const { EXPECT_FALSE(std::filesystem::exists(dir_ / "out")); }
  // Field k (0-based) of file line n emptied.
  static std::string EmptyField(const std::string& csv, size_t n, size_t k) {
    std::stringstream in(csv);
    std::string l, out;
    for (size_t i = 1; std::getline(in, l); ++i) {
      if (i == n) {
        size_t start = 0;
        for (size_t j = 0; j < k; ++j) start = l.find(',', start) + 1;
        l.erase(start, l.find(',', start) - start);
      }
      out += l + "\n";
    }
    return out;
  }
  static std::string Lines(const std::string& csv, size_t from, size_t count) {
    std::stringstream in(csv);
    std::string l, out;
    for (size_t i = 1; std::getline(in, l); ++i)
      if (i < from || i >= from + count) out += l + "\n";
    return out;
  }
  std::string csv_;
  test::TempDir dir_{"rate-bad-input"};
};

TEST_F(RateBadInput, TheCleanSeriesFits) {
  const auto r = Run(nullptr, "");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rate triad: 14 motions"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "out/motions.csv"));
}

TEST_F(RateBadInput, RateColumnsOnOnlySomeRows) {
  const auto r = Run([](std::string* csv) { *csv = EmptyField(*csv, 5003, 4); }, "");  // wx of file line 5003
  EXPECT_EQ(r.exit_code, kExitData) << r.output;
  EXPECT_NE(r.output.find("tumble.csv:5003: column 'wx': empty field"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("every row"), std::string::npos) << r.output;
  ExpectNothingWritten();
}

TEST_F(RateBadInput, AMotionLongerThanTheIntegratorIsTrustedWith) {
  const auto r = Run(nullptr, ", max_motion_s: 2");
  EXPECT_EQ(r.exit_code, kExitData) << r.output;
  EXPECT_NE(r.output.find("tumble.csv:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dataset.static.max_motion_s"), std::string::npos) << r.output;
  ExpectNothingWritten();
}

TEST_F(RateBadInput, TurnsTooFastForTheSampleRate) {
  TumbleSpec spec;
  spec.poses = 14, spec.motion_s = 0.1;  // 45-135 deg in 10 samples: up to 0.37 rad a step
  const Tumble fast(12, spec);
  csv_ = TumbleCsv(fast.series);
  const auto r = Run(nullptr, "");
  EXPECT_EQ(r.exit_code, kExitData) << r.output;
  EXPECT_NE(r.output.find("rad in one sample step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tumble.csv:"), std::string::npos) << r.output;
  ExpectNothingWritten();
}

TEST_F(RateBadInput, ARatesFileThatDoesNotMatchTheSeries) {
  // The gyro in a file of its own: first with a row missing, then a time off.
  std::stringstream in(csv_);
  std::string l, acc, gyro;
  for (size_t i = 1; std::getline(in, l); ++i) {
    const size_t c4 = l.find(",", l.find(",", l.find(",", l.find(",") + 1) + 1) + 1);
    acc += l.substr(0, c4) + "\n";
    gyro += l.substr(0, l.find(",")) + l.substr(c4) + "\n";
  }
  csv_ = acc;
  test::WriteFile(dir_ / "gyro.csv", Lines(gyro, 100, 1));
  auto r = Run(nullptr, "}, rates: {path: gyro.csv");
  EXPECT_EQ(r.exit_code, kExitData) << r.output;
  EXPECT_NE(r.output.find("gyro.csv: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rows, but"), std::string::npos) << r.output;
  ExpectNothingWritten();

  std::string shifted = gyro;
  const size_t line100 = [&] {
    size_t pos = 0;
    for (int i = 1; i < 100; ++i) pos = shifted.find('\n', pos) + 1;
    return pos;
  }();
  shifted.replace(line100, shifted.find(',', line100) - line100, "1234.5");
  test::WriteFile(dir_ / "gyro.csv", shifted);
  r = Run(nullptr, "}, rates: {path: gyro.csv");
  EXPECT_EQ(r.exit_code, kExitData) << r.output;
  EXPECT_NE(r.output.find("gyro.csv:100: time 1234.5"), std::string::npos) << r.output;
  ExpectNothingWritten();

  test::WriteFile(dir_ / "gyro.csv", gyro);
  r = Run(nullptr, "}, rates: {path: gyro.csv");
  EXPECT_EQ(r.exit_code, 0) << r.output;  // the same series, joined, fits
  std::filesystem::remove_all(dir_ / "out");

  r = Run(nullptr, "}, rates: {columns: {wx: a}");
  EXPECT_EQ(r.exit_code, kExitUsage) << r.output;
  EXPECT_NE(r.output.find("dataset.rates.path"), std::string::npos) << r.output;
  ExpectNothingWritten();
}

}  // namespace
}  // namespace incal

namespace incal {
namespace {

// `incal simulate` with schedule kind tumble, its series fitted by the
// shipped configs: the rate coefficients within 4 sigma of the truth
// truth.yaml holds, and the CSV's columns what dataset.static reads.
TEST(RateTriad, SimulatedTumbleRoundTrip) {
  const test::TempDir dir("tumble-round-trip");
  const std::string src = INCAL_SOURCE_DIR;
  const auto sim = test::RunIncal("simulate " + src + "/configs/simulate_tumble.yaml --out " + dir.path().string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  EXPECT_NE(sim.output.find("samples of a tumble"), std::string::npos) << sim.output;
  EXPECT_EQ(test::ReadFile(dir / "tumble.csv").substr(0, 20), "t,gx,gy,gz,wx,wy,wz\n");
  const auto fit = test::RunIncal("fit " + src + "/configs/fit_tumble.yaml --set dataset.path=" + (dir / "tumble.csv") +
                                  " --out " + (dir / "fit") + " --quiet");
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  const YAML::Node truth = YAML::LoadFile(dir / "truth.yaml")["parameters"];
  const YAML::Node fitted = YAML::LoadFile(dir / "fit/coefficients.yaml")["parameters"];
  size_t rate = 0;
  for (const auto& c : fitted) {
    const std::string name = c["name"].as<std::string>();
    if (name.rfind("K_W", 0) != 0 && name.rfind("B_W", 0) != 0 && name.rfind("Qw", 0) != 0) continue;
    ++rate;
    EXPECT_LT(std::fabs(c["value"].as<double>() - truth[name].as<double>()), 4 * c["sigma"].as<double>()) << name;
  }
  EXPECT_EQ(rate, 12u);
}

TEST(RateTriad, ATumbleNeedsARateTriadAndTumbleKeysNeedATumble) {
  const test::TempDir dir("tumble-bad");
  const std::string src = INCAL_SOURCE_DIR;
  auto r = test::RunIncal("simulate " + src + "/configs/simulate_tumble.yaml --set model.options.rate=false --out " +
                          dir.path().string());
  EXPECT_EQ(r.exit_code, kExitUsage) << r.output;
  EXPECT_NE(r.output.find("schedule.kind: tumble needs a model of the accelerometer and the rate triad"), std::string::npos)
      << r.output;
  r = test::RunIncal("simulate " + src + "/configs/simulate.yaml --set schedule.poses=5 --out " + dir.path().string());
  EXPECT_EQ(r.exit_code, kExitUsage) << r.output;
  EXPECT_NE(r.output.find("schedule.poses: only kind tumble takes it"), std::string::npos) << r.output;
  EXPECT_TRUE(dir.Files().empty());
}

}  // namespace
}  // namespace incal

namespace incal {
namespace {

// model.fixed reaches the rate triad: a named rate coefficient is held at
// its start (an angle at zero) and reported fixed without a sigma; the
// group `rate` holds them all, and the rate triad is then not fitted.
TEST(RateTriad, ModelFixedHoldsRateCoefficients) {
  const std::string config = std::string(INCAL_SOURCE_DIR) + "/configs/imu_tk_xsens_gyro.yaml";
  FitConfig some = LoadFitConfig(config, {"model.fixed=[Qw4, Qw5, Qw6]"});
  some.threads = 1;
  const FitResult r = Fit(some, test::BuildPlugins());
  ASSERT_TRUE(r.rate_series);
  size_t held = 0, free = 0;
  for (const CoefficientReport& c : r.coefficients) {
    if (c.group != CoefficientGroup::kRate) continue;
    const bool named = c.name == "Qw4" || c.name == "Qw5" || c.name == "Qw6";
    EXPECT_EQ(c.fixed, named) << c.name;
    EXPECT_EQ(static_cast<bool>(c.sigma), !named) << c.name;
    if (named) {
      EXPECT_EQ(c.value, 0.0) << c.name;
    }
    (named ? held : free) += 1;
  }
  EXPECT_EQ(held, 3u);
  EXPECT_EQ(free, 9u);

  FitConfig all = LoadFitConfig(config, {"model.fixed=[rate]"});
  all.threads = 1;
  const FitResult none = Fit(all, test::BuildPlugins());
  EXPECT_FALSE(none.rate_series);
  for (const CoefficientReport& c : none.coefficients)
    if (c.group == CoefficientGroup::kRate) {
      EXPECT_TRUE(c.unused || c.fixed) << c.name;
    }
}

}  // namespace
}  // namespace incal
