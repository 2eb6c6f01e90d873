// The calibration certificate: the weighting functions against SPE 67616's
// closed forms, the field-QC sigmas against their closed form and the
// published range, honest sigmas of the residual term estimates, and
// simulated tools that pass or fail the right term.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "certificate/certificate.h"
#include "certificate/certificate_html.h"
#include "certificate/certificate_json.h"
#include "certificate/certificate_pdf.h"
#include "certificate/propagation.h"
#include "certificate/residual_terms.h"
#include "fit/fit.h"
#include "outputs/fit_outputs.h"
#include "test_support.h"

namespace incal {
namespace {

const PluginRegistry& Plugins() {
  static const PluginRegistry r(test::PluginDirs({INCAL_TEST_PLUGIN_DIR}));
  return r;
}

const SensorTerm& Term(const char* name) { return *FindSensorTerm(name); }

// SPE 67616's weighting functions (dI/de, dA/de) for the bias and scale
// terms, in its labelling (Gx = -G sinI sin tf, Gy = -G sinI cos tf).
std::pair<double, double> Published(const std::string& term, double I, double A, double t, double dip, double G,
                                    double B) {
  const double sI = std::sin(I), cI = std::cos(I), sA = std::sin(A), cA = std::cos(A), st = std::sin(t),
               ct = std::cos(t), tD = std::tan(dip), cD = std::cos(dip);
  if (term == "ABX") return {-cI * st / G, ((cI * sA * st - cA * ct) * tD + cI / sI * ct) / G};
  if (term == "ABY") return {-cI * ct / G, ((cI * sA * ct + cA * st) * tD - cI / sI * st) / G};
  if (term == "ABZ") return {-sI / G, tD * sI * sA / G};
  if (term == "ASX") return {cI * sI * st * st, -(tD * sI * (cI * sA * st - cA * ct) + cI * ct) * st};
  if (term == "ASY") return {cI * sI * ct * ct, -(tD * sI * (cI * sA * ct + cA * st) - cI * st) * ct};
  if (term == "ASZ") return {-sI * cI, tD * sI * cI * sA};
  if (term == "MBX") return {0, (cA * ct - cI * sA * st) / (B * cD)};
  if (term == "MBY") return {0, -(cA * st + cI * sA * ct) / (B * cD)};
  if (term == "MBZ") return {0, -sI * sA / (B * cD)};
  return {NAN, NAN};
}

TEST(Certificate, WeightingFunctionsMatchThePublishedClosedForms) {
  // Gravity in m/s2, so a bias in m/s2 is one in the corrected unit.
  ReferenceField field;
  field.gravity = 9.80665, field.field_nT = 50000, field.dip_deg = 60;
  const StandAngles attitudes[] = {{30, 45, 60}, {60, 200, 120}, {85, 300, 250}, {15, 100, 10}, {120, 10, 330}};
  for (const StandAngles& at : attitudes)
    for (const char* name : {"ABX", "ABY", "ABZ", "ASX", "ASY", "ASZ", "MBX", "MBY", "MBZ"}) {
      const TermWeights w = WeightsOf(Term(name), at, field, 1.0);
      const auto [di, da] = Published(name, Deg2Rad(at.inc_deg), Deg2Rad(at.azi_deg), Deg2Rad(at.tf_deg),
                                      Deg2Rad(field.dip_deg), field.gravity, field.field_nT);
      const double scale = std::fabs(di) + std::fabs(da);
      SCOPED_TRACE(std::string(name) + " at inc " + std::to_string(at.inc_deg) + ", tf " + std::to_string(at.tf_deg) +
                   ", azi " + std::to_string(at.azi_deg));
      EXPECT_NEAR(w.inc, di, 1e-6 * scale + 1e-12);
      ASSERT_TRUE(w.azi.has_value());
      EXPECT_NEAR(*w.azi, da, 1e-6 * scale + 1e-12);
    }
}

// sigma(|G|)^2 = sum_k (bias_k w_k)^2 + (scale_k G w_k^2)^2, w the unit
// vector of gravity in tool axes (Ekseth et al.); the same for |B|.
TEST(Certificate, FieldQcSigmasMatchTheirClosedFormAndThePublishedRange) {
  ReferenceField field;
  field.gravity = 1.0, field.field_nT = 50000, field.dip_deg = 60;
  const double conv = 1.0 / 9.80665;
  TermMagnitudes code;
  for (const char* n : {"ABX", "ABY", "ABZ"}) code.emplace_back(&Term(n), 0.004);
  for (const char* n : {"ASX", "ASY", "ASZ"}) code.emplace_back(&Term(n), 0.0005);
  for (const char* n : {"MBX", "MBY", "MBZ"}) code.emplace_back(&Term(n), 70.0);
  for (const char* n : {"MSX", "MSY", "MSZ"}) code.emplace_back(&Term(n), 0.0016);
  double g_lo = 1e9, g_hi = 0, b_lo = 1e9, b_hi = 0;
  for (double inc = 0; inc <= 180; inc += 3)
    for (double tf = 0; tf < 360; tf += 5)
      for (double azi : {0.0, 37.0, 90.0, 211.0}) {
        const StandAngles at{inc, tf, azi};
        const FieldSigmas s = FieldQcSigmas(code, at, field, conv);
        const Eigen::Vector3d w = ForwardGravity(at, field).normalized(), u = ForwardMagnetic(at, field).normalized();
        double g2 = 0, b2 = 0;
        for (int k = 0; k < 3; ++k) {
          g2 += std::pow(0.004 * w[k], 2) + std::pow(0.0005 * 9.80665 * w[k] * w[k], 2);
          b2 += std::pow(70 * u[k], 2) + std::pow(0.0016 * 50000 * u[k] * u[k], 2);
        }
        EXPECT_NEAR(s.g_total, std::sqrt(g2), 1e-6 * std::sqrt(g2));
        EXPECT_NEAR(s.b_total, std::sqrt(b2), 1e-6 * std::sqrt(b2));
        g_lo = std::min(g_lo, 3 * s.g_total), g_hi = std::max(g_hi, 3 * s.g_total);
        b_lo = std::min(b_lo, 3 * s.b_total), b_hi = std::max(b_hi, 3 * s.b_total);
      }
  // Published 3-sigma ranges over orientation: 0.0147-0.0190 m/s2, 252-319 nT.
  EXPECT_NEAR(g_hi, 0.0190, 0.00005);
  EXPECT_NEAR(g_lo, 0.0147, 0.0002);  // the grid comes near, not onto, (1,1,1)/sqrt(3)
  EXPECT_NEAR(b_hi, 319, 0.5);
  EXPECT_NEAR(b_lo, 252, 3);
}

// Known residual errors and noise on a stand's reference vectors: the
// estimates' z-scores over 25 tools have the spread their sigmas claim.
TEST(Certificate, ResidualTermSigmasAreHonest) {
  ReferenceField field;
  const double conv = 1.0 / 9.80665, noise_g = 1e-4, noise_b = 20;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  std::vector<double> z;
  for (int tool = 0; tool < 25; ++tool) {
    std::vector<double> truth;
    for (const SensorTerm& t : AllSensorTerms()) {
      const double size = t.kind == TermKind::kBias ? (t.triad == Triad::kGravity ? 0.002 : 40)
                          : t.kind == TermKind::kScale ? 3e-4 : 0.01;
      truth.push_back(size * n01(rng));
    }
    ValidationVectors v;
    for (double inc : {10, 30, 50, 70, 90, 110})
      for (double tf : {0, 90, 180, 270})
        for (double azi : {0, 120, 240}) {
          const StandAngles at{inc, tf, azi};
          Eigen::Vector3d g = ForwardGravity(at, field), b = ForwardMagnetic(at, field);
          v.g_ref.push_back(g), v.b_ref.push_back(b);
          for (size_t k = 0; k < truth.size(); ++k) PerturbReading(AllSensorTerms()[k], truth[k], conv, &g, &b);
          for (int i = 0; i < 3; ++i) g[i] += noise_g * n01(rng), b[i] += noise_b * n01(rng);
          v.g.push_back(g), v.b.push_back(b);
        }
    const ResidualTerms r = EstimateResidualTerms(v, true, true, conv);
    ASSERT_EQ(r.terms.size(), truth.size());
    for (size_t k = 0; k < truth.size(); ++k) {
      ASSERT_TRUE(r.terms[k].estimate.has_value()) << r.terms[k].term->name;
      z.push_back((*r.terms[k].estimate - truth[k]) / *r.terms[k].sigma);
    }
    EXPECT_NEAR(r.triads[0].rms_unexplained / noise_g, 1.0, 0.2);
    EXPECT_NEAR(r.triads[1].rms_unexplained / noise_b, 1.0, 0.2);
  }
  double mean = 0, ss = 0;
  for (double x : z) mean += x / z.size();
  for (double x : z) ss += (x - mean) * (x - mean);
  const double sd = std::sqrt(ss / (z.size() - 1));
  EXPECT_GT(sd, 0.85);
  EXPECT_LT(sd, 1.15);
  EXPECT_LT(std::fabs(mean), 3 / std::sqrt(static_cast<double>(z.size())));
}

// A stand from one attitude family cannot separate every term: those are
// reported as not separable, not as numbers.
TEST(Certificate, TermsTheStationsCannotSeparateAreReportedSo) {
  ReferenceField field;
  ValidationVectors v;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  for (double tf = 0; tf < 360; tf += 30) {  // vertical only: Gz never changes
    const StandAngles at{0, tf, 0};
    Eigen::Vector3d g = ForwardGravity(at, field), b = ForwardMagnetic(at, field);
    v.g_ref.push_back(g), v.b_ref.push_back(b);
    for (int i = 0; i < 3; ++i) g[i] += 1e-4 * n01(rng);
    v.g.push_back(g), v.b.push_back(b);
  }
  const ResidualTerms r = EstimateResidualTerms(v, true, false, 1.0 / 9.80665);
  for (const TermEstimate& e : r.terms) {
    const std::string n = e.term->name;
    if (n == "ABZ" || n == "ASZ" || n == "ASX" || n == "ASY") {
      EXPECT_FALSE(e.estimate.has_value()) << n;
    }
  }
}

FitConfig CertifiedFit(const SimulationConfig& sc) {
  FitConfig fc = test::FitConfigFor(sc);
  fc.holdout.kind = HoldoutSpec::kFraction;
  fc.holdout.fraction = 0.25;
  fc.certificate.enabled = true;
  fc.certificate.toolcode = INCAL_SOURCE_DIR "/configs/toolcodes/iscwsa-mwd-rev5.yaml";
  return fc;
}

TEST(Certificate, AToolFittedWithItsOwnModelPasses) {
  const SimulationConfig sc = test::StandConfig("linear21", {}, 21);
  const Simulation sim = Simulate(sc, Plugins());
  const FitResult r = Fit(CertifiedFit(sc), Plugins(), std::make_shared<Dataset>(sim.data));
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  const Certificate c = Certify(r, ToCoefficientsFile(r).ToYaml(), Plugins());
  EXPECT_TRUE(c.pass()) << (c.failed.empty() ? "" : c.failed.front());
  EXPECT_EQ(c.terms.size(), 15u);
  EXPECT_EQ(CertificateExitCode(r, c), kExitSuccess);
  ASSERT_FALSE(c.tool_uncertainty.empty());
  for (size_t i = 0; i < c.tool_uncertainty.size(); ++i)  // a passing tool stays inside its budget
    EXPECT_LT(c.tool_uncertainty[i].inc_sigma_deg, c.budget_uncertainty[i].inc_sigma_deg);
}

// A magnetometer X bias the fit may not remove (held at nominal): the
// certificate fails MBX, by the injected amount, and nothing else.
TEST(Certificate, AnErrorTheModelCannotRemoveFailsItsTerm) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 22);
  sc.values["B_Bx"] = 300.0;  // nT, in linear21's corrected units
  const Simulation sim = Simulate(sc, Plugins());
  FitConfig fc = CertifiedFit(sc);
  fc.fixed = {"B_Bx"};
  const FitResult r = Fit(fc, Plugins(), std::make_shared<Dataset>(sim.data));
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  const Certificate c = Certify(r, ToCoefficientsFile(r).ToYaml(), Plugins());
  EXPECT_FALSE(c.pass());
  EXPECT_EQ(CertificateExitCode(r, c), kExitCertificateFailed);
  for (const CertificateTerm& t : c.terms) {
    if (std::string(t.term->name) == "MBX") {
      EXPECT_EQ(t.verdict, TermVerdict::kFail);
      ASSERT_TRUE(t.estimate.has_value());
      EXPECT_NEAR(*t.estimate, -300.0, 4 * *t.sigma);  // the fit reads 300 nT too little on X
    } else {
      EXPECT_EQ(t.verdict, TermVerdict::kPass) << t.term->name;
    }
  }
  ASSERT_FALSE(c.failed.empty());
  EXPECT_EQ(c.failed.front().rfind("MBX: bound", 0), 0u) << c.failed.front();
  const std::string json = CertificateJson(c, r);
  EXPECT_NE(json.find("\"verdict\": \"fail\""), std::string::npos);
}

// certificate.validation: kfold judges the tool on every station, each one
// from the fit of the fold that left it out: the fit itself holds none out.
TEST(Certificate, PooledOutOfFoldStationsJudgeEveryStation) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 24);
  sc.values["B_Bx"] = 300.0;
  const Simulation sim = Simulate(sc, Plugins());
  const auto data = std::make_shared<Dataset>(sim.data);
  FitConfig fc = CertifiedFit(sc);
  fc.holdout = HoldoutSpec();  // every station fitted
  fc.certificate.validation.kind = ValidationKind::kKFold;
  fc.certificate.validation.k = 4;
  const FitResult r = Fit(fc, Plugins(), data);
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  const Certificate c = Certify(r, ToCoefficientsFile(r).ToYaml(), Plugins());
  EXPECT_TRUE(c.pass()) << (c.failed.empty() ? "" : c.failed.front());
  EXPECT_EQ(c.validation_stations, data->size());
  EXPECT_EQ(c.validation, "kfold, 4 folds");
  fc.fixed = {"B_Bx"};  // the same tool, its X bias left in: every fold's fit misses it
  const FitResult held = Fit(fc, Plugins(), data);
  const Certificate f = Certify(held, ToCoefficientsFile(held).ToYaml(), Plugins());
  EXPECT_FALSE(f.pass());
  for (const CertificateTerm& t : f.terms)
    if (std::string(t.term->name) == "MBX") {
      EXPECT_NEAR(*t.estimate, -300.0, 4 * *t.sigma);
    }
  ASSERT_FALSE(f.failed.empty());
  EXPECT_EQ(f.failed.front().rfind("MBX: bound", 0), 0u) << f.failed.front();
}

// A cubic response the founding model cannot describe: its scatter stays in
// what no term explains, far above the noise, so no term can be shown
// within its tolerance and the certificate fails; the same tool fitted with
// the model it was made with passes.
TEST(Certificate, AResponseTheModelCannotDescribeFailsAndItsOwnModelPasses) {
  SimulationConfig sc = test::StandConfig("polynomial", {{"order", "3"}}, 5);
  sc.draw.nonlinear_ppm = 3000;
  const Simulation sim = Simulate(sc, Plugins());
  const auto data = std::make_shared<Dataset>(sim.data);
  FitConfig linear = CertifiedFit(sc);
  linear.model.plugin = "linear21";
  linear.model.options = {};
  const FitResult lr = Fit(linear, Plugins(), data);
  ASSERT_EQ(lr.status, FitStatus::kConverged) << lr.status_message;
  const Certificate lc = Certify(lr, ToCoefficientsFile(lr).ToYaml(), Plugins());
  EXPECT_FALSE(lc.pass());
  ASSERT_EQ(lc.triads.size(), 2u);
  EXPECT_GT(lc.triads[0].rms_unexplained, 5 * sc.noise_g);
  EXPECT_GT(lc.triads[1].rms_unexplained, 3 * sc.noise_b);
  ASSERT_FALSE(lc.notes.empty());
  EXPECT_NE(lc.notes.front().find("does not describe these sensors"), std::string::npos) << lc.notes.front();
  const FitResult pr = Fit(CertifiedFit(sc), Plugins(), data);
  ASSERT_EQ(pr.status, FitStatus::kConverged) << pr.status_message;
  const Certificate pc = Certify(pr, ToCoefficientsFile(pr).ToYaml(), Plugins());
  EXPECT_TRUE(pc.pass()) << (pc.failed.empty() ? "" : pc.failed.front());
  EXPECT_NEAR(pc.triads[0].rms_unexplained / sc.noise_g, 1.0, 0.25);
  EXPECT_TRUE(pc.notes.empty());
}

}  // namespace
}  // namespace incal

namespace incal {
namespace {

std::string Shell(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

// certificate.html prints on one page of A4 and of Letter: for the founding
// model, for a polynomial one of 48 coefficients, and for a tool that fails
// most terms (a cubic response fitted with linear21, with its notes); the
// PDF's text holds the verdict, the record and the terms.
TEST(CertificatePdf, TheCertificateIsOnePageOnA4AndLetter) {
  if (FindChromium().empty() || Shell("command -v pdfinfo pdftotext").empty())
    GTEST_SKIP() << "Chromium or poppler-utils is not installed (scripts/install-deps.sh installs them)";
  struct Case {
    std::string name, truth;
    OptionList truth_options;
    std::string fitted;
    OptionList fitted_options;
    const char* verdict;
  };
  const Case cases[] = {{"linear21", "linear21", {}, "linear21", {}, "PASS"},
                        {"48 coefficients", "linear21", {}, "polynomial", {{"order", "5"}, {"matrix", "full"}}, "PASS"},
                        {"failing", "polynomial", {{"order", "3"}}, "linear21", {}, "FAIL"}};
  for (const Case& k : cases) {
    SimulationConfig sc = test::StandConfig(k.truth, k.truth_options, 23);
    if (k.verdict == std::string("FAIL")) sc.draw.nonlinear_ppm = 3000;
    const Simulation sim = Simulate(sc, Plugins());
    FitConfig fc = CertifiedFit(sc);
    fc.model.plugin = k.fitted;
    fc.model.options = k.fitted_options;
    fc.allow_weak = true;
    fc.tool.serial = "MWD-0412";
    const FitResult r = Fit(fc, Plugins(), std::make_shared<Dataset>(sim.data));
    ASSERT_EQ(r.status, FitStatus::kConverged) << k.name << ": " << r.status_message;
    const std::string html = CertificateHtml(Certify(r, ToCoefficientsFile(r).ToYaml(), Plugins()), r);
    for (const std::string size : {"A4", "letter"}) {
      SCOPED_TRACE(k.name + " on " + size);
      std::string sized = html;
      const size_t at = sized.find("@page{");
      ASSERT_NE(at, std::string::npos);
      sized.insert(at + 6, "size:" + size + ";");
      const std::optional<std::string> pdf = PrintToPdf(sized);
      ASSERT_TRUE(pdf.has_value());
      test::TempDir dir("certificate-pdf");
      test::WriteFile(dir / "c.pdf", *pdf);
      const std::string info = Shell("pdfinfo '" + (dir / "c.pdf") + "'");
      EXPECT_NE(info.find("Pages:           1\n"), std::string::npos) << info;
      const std::string text = Shell("pdftotext '" + (dir / "c.pdf") + "' -");
      for (const char* f : {"Calibration certificate", k.verdict, "MWD-0412", "MBX", "ASZ", "Field-QC bands"})
        EXPECT_NE(text.find(f), std::string::npos) << f << " in:\n" << text;
    }
  }
}

}  // namespace
}  // namespace incal
