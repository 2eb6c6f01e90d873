#include "export/c_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace incal {

namespace {

constexpr double kVectorLimitDouble = 1e-12;  // relative, what the double test main checks
constexpr double kAngleLimitDouble = 1e-9;    // degrees

// A floating literal that reads back as v (double) or as float(v).
std::string Literal(double v, bool single) {
  char buf[40];
  std::snprintf(buf, sizeof buf, single ? "%.9g" : "%.17g", single ? static_cast<double>(static_cast<float>(v)) : v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return single ? s + "f" : s;
}

std::string List(const std::vector<double>& v, bool single) {
  std::string s = "{";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Literal(v[i], single);
  return s + "}";
}

// One triad's values (poly[0..power], matrix, bias) for each temperature power.
std::vector<std::vector<double>> TriadTerms(const NormalFormTerms& terms, int triad) {
  std::vector<std::vector<double>> out;
  for (const incal_normal_form& nf : terms.by_power) {
    const incal_normal_form_triad& t = nf.triad[triad];
    std::vector<double> v;
    for (uint32_t k = 0; k <= terms.by_power[0].triad[triad].power; ++k) v.insert(v.end(), t.poly[k], t.poly[k] + 3);
    v.insert(v.end(), t.matrix, t.matrix + 9);
    v.insert(v.end(), t.bias, t.bias + 3);
    out.push_back(v);
  }
  return out;
}

std::string Table(const std::string& name, const std::vector<std::vector<double>>& rows, bool single) {
  std::string s = "static const incal_real " + name + "[" + std::to_string(rows.size()) + "][" +
                  std::to_string(rows[0].size()) + "] = {\n";
  for (const auto& r : rows) s += "    " + List(r, single) + ",\n";
  return s + "};\n";
}

std::string Signature(const ExportSource& s) {
  std::string p;
  if (s.gravity) p += "const incal_real raw_g[3], ";
  if (s.magnetic) p += "const incal_real raw_b[3], ";
  if (s.terms.temperature_order() > 0) p += "incal_real temperature_c, ";
  if (s.gravity) p += "incal_real g[3], ";
  if (s.magnetic) p += "incal_real b[3], ";
  return "void incal_correct(" + p.substr(0, p.size() - 2) + ")";
}

std::string AnglesSignature(const ExportSource& s) {
  return std::string("int incal_angles(const incal_real g[3], ") + (s.magnetic ? "const incal_real b[3], " : "") +
         "incal_survey_angles* out)";
}

std::string Header(const ExportSource& s, bool single, const SinglePrecisionError& e) {
  std::string h = "/*\n" + ProvenanceLines(s, single ? "c --float" : "c", " * ");
  h += " *\n * Raw readings in, corrected vectors out, as the tool reports them (the data's\n"
       " * columns; the fit's axis mapping is applied inside). docs/export.md states the\n"
       " * equations; incal_calibration.c holds the coefficients.\n";
  if (single) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  " *\n * float32: worst difference from incal's double evaluation over the fit's %zu stations:\n"
                  " *   gravity %.3g relative, field %.3g relative;\n"
                  " *   inclination %.3g deg, toolface %.3g deg, azimuth %.3g deg\n"
                  " *   (toolface and azimuth at inclinations of %g deg and more).\n",
                  s.stations.size(), e.gravity_relative, e.field_relative, e.inc_deg, e.tf_deg, e.azi_deg,
                  s.coefficients.min_inclination_deg);
    h += buf;
  }
  h += " */\n#ifndef INCAL_CALIBRATION_H_\n#define INCAL_CALIBRATION_H_\n\n";
  h += std::string("typedef ") + (single ? "float" : "double") + " incal_real;\n\n";
  h += "/* Corrected gravity g (" + std::string(s.gravity ? "the reference gravity's unit" : "absent") +
       ") and field b (" + (s.magnetic ? "nT" : "absent") + ")" +
       (s.terms.temperature_order() > 0 ? ", at the tool's temperature in degrees C" : "") + ". */\n";
  h += Signature(s) + ";\n";
  if (s.gravity) {
    h += "\n/* Inclination, toolface (gravity) and azimuth (true: the declination is added), degrees.\n"
         " * tf_defined and azi_defined are 0 where the tool is vertical. Returns 0. */\n"
         "typedef struct {\n  incal_real inc_deg, tf_deg, azi_deg;\n  int tf_defined, azi_defined;\n"
         "} incal_survey_angles;\n";
    h += AnglesSignature(s) + ";\n";
  }
  return h + "\n#endif /* INCAL_CALIBRATION_H_ */\n";
}

std::string AxisTables(const ExportSource& s, bool single) {
  int source[3] = {0, 1, 2};
  double sign[3] = {1, 1, 1};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (s.axes(i, j) != 0) source[i] = j, sign[i] = s.axes(i, j);
  return "/* Axis mapping the fit used: tool[i] = kAxisSign[i] * raw[kAxisSource[i]]. */\n"
         "static const int kAxisSource[3] = {" +
         std::to_string(source[0]) + ", " + std::to_string(source[1]) + ", " + std::to_string(source[2]) +
         "};\nstatic const incal_real kAxisSign[3] = " + List({sign[0], sign[1], sign[2]}, single) + ";\n";
}

const char* kFunctions = R"(
/* A term at temperature offset d: c[0] + c[stride] d + c[2 stride] d^2 ... */
static incal_real at_temperature(const incal_real* c, int stride, incal_real d) {
  incal_real v = c[0], p = 1;
  int k;
  for (k = 1; k <= INCAL_TEMPERATURE_ORDER; ++k) {
    p = p * d;
    v = v + c[k * stride] * p;
  }
  return v;
}

/* u_i = sum_k poly[k][i] x_i^k; v = matrix u + bias. t: poly, matrix, bias. */
static void correct_triad(const incal_real* t, int power, const incal_real x[3], incal_real v[3]) {
  const incal_real* m = t + 3 * (power + 1);
  const incal_real* bias = m + 9;
  incal_real u[3];
  int i, k;
  for (i = 0; i < 3; ++i) {
    incal_real sum = t[i], xk = 1;
    for (k = 1; k <= power; ++k) {
      xk = xk * x[i];
      sum = sum + t[3 * k + i] * xk;
    }
    u[i] = sum;
  }
  for (i = 0; i < 3; ++i) v[i] = m[3 * i] * u[0] + m[3 * i + 1] * u[1] + m[3 * i + 2] * u[2] + bias[i];
}

static void to_tool_axes(const incal_real raw[3], incal_real tool[3]) {
  int i;
  for (i = 0; i < 3; ++i) tool[i] = kAxisSign[i] * raw[kAxisSource[i]];
}

static void terms_at(const incal_real* c, int n, incal_real d, incal_real* out) {
  int i;
  for (i = 0; i < n; ++i) out[i] = at_temperature(c + i, n, d);
}
)";

const char* kAlignmentFunction = R"(
/* F = A v: S = [[0, q4, -q5], [-q4, 0, q6], [q5, -q6, 0]], A = I + S or exp(S). */
static void align(const incal_real q[3], const incal_real v[3], incal_real f[3]) {
#if INCAL_ALIGNMENT_EXACT
  const incal_real w[3] = {-q[2], -q[1], -q[0]};
  const incal_real t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  incal_real a, b, c1[3], c2[3];
  int i;
  if (t2 < (incal_real)1e-8) {
    a = (incal_real)1 - t2 / (incal_real)6 + t2 * t2 / (incal_real)120;
    b = (incal_real)0.5 - t2 / (incal_real)24 + t2 * t2 / (incal_real)720;
  } else {
    const incal_real t = INCAL_SQRT(t2);
    a = INCAL_SIN(t) / t;
    b = ((incal_real)1 - INCAL_COS(t)) / t2;
  }
  c1[0] = w[1] * v[2] - w[2] * v[1];
  c1[1] = w[2] * v[0] - w[0] * v[2];
  c1[2] = w[0] * v[1] - w[1] * v[0];
  c2[0] = w[1] * c1[2] - w[2] * c1[1];
  c2[1] = w[2] * c1[0] - w[0] * c1[2];
  c2[2] = w[0] * c1[1] - w[1] * c1[0];
  for (i = 0; i < 3; ++i) f[i] = v[i] + a * c1[i] + b * c2[i];
#else
  f[0] = v[0] + q[0] * v[1] - q[1] * v[2];
  f[1] = -q[0] * v[0] + v[1] + q[2] * v[2];
  f[2] = q[1] * v[0] - q[2] * v[1] + v[2];
#endif
}
)";

const char* kAnglesBody = R"(
static incal_real wrap360(incal_real deg) {
  incal_real w = INCAL_FMOD(deg, (incal_real)360);
  if (w < 0) w = w + (incal_real)360;
  if (w >= (incal_real)360) w = 0;
  return w + (incal_real)0;
}

#define INCAL_DEG(r) ((r) * (incal_real)180 / (incal_real)3.14159265358979323846)
)";

std::string AnglesFunction(const ExportSource& s, bool single) {
  std::string f = AnglesSignature(s) + " {\n";
  f += "  const incal_real gxy = INCAL_HYPOT(g[0], g[1]);\n"
       "  const incal_real G = INCAL_SQRT(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);\n"
       "  out->inc_deg = INCAL_DEG(INCAL_ATAN2(gxy, g[2]));\n"
       "  out->tf_defined = G > 0 && gxy / G >= (incal_real)1e-9;\n"
       "  out->tf_deg = out->tf_defined ? wrap360(INCAL_DEG(INCAL_ATAN2(-g[0], -g[1]))) : 0;\n";
  if (s.magnetic) {
    f += "  out->azi_defined = out->tf_defined;\n  out->azi_deg = 0;\n  if (out->azi_defined) {\n"
         "    const incal_real y = G * (g[0] * b[1] - g[1] * b[0]);\n"
         "    const incal_real x = b[2] * (g[0] * g[0] + g[1] * g[1]) - g[2] * (g[0] * b[0] + g[1] * b[1]);\n"
         "    out->azi_deg = wrap360(INCAL_DEG(INCAL_ATAN2(y, x)));\n";
    if (s.coefficients.reference.declination_deg != 0)
      f += "    out->azi_deg = wrap360(out->azi_deg + " + Literal(s.coefficients.reference.declination_deg, single) +
           "); /* declination */\n";
    f += "  }\n";
  } else {
    f += "  out->azi_defined = 0;\n  out->azi_deg = 0;\n";
  }
  return f + "  return 0;\n}\n";
}

std::string CorrectFunction(const ExportSource& s) {
  const bool temp = s.terms.temperature_order() > 0;
  std::string f = Signature(s) + " {\n  incal_real x[3];\n";
  f += temp ? "  const incal_real d = temperature_c - kReferenceC;\n" : "  const incal_real d = 0;\n";
  if (s.gravity)
    f += "  incal_real tg[sizeof kGravity[0] / sizeof kGravity[0][0]];\n"
         "  terms_at(kGravity[0], (int)(sizeof tg / sizeof tg[0]), d, tg);\n"
         "  to_tool_axes(raw_g, x);\n  correct_triad(tg, " +
         std::to_string(s.terms.by_power[0].triad[0].power) + ", x, g);\n";
  if (s.magnetic)
    f += "  {\n    incal_real tb[sizeof kMagnetic[0] / sizeof kMagnetic[0][0]], q[3], v[3];\n"
         "    terms_at(kMagnetic[0], (int)(sizeof tb / sizeof tb[0]), d, tb);\n"
         "    terms_at(kAlignment[0], 3, d, q);\n"
         "    to_tool_axes(raw_b, x);\n    correct_triad(tb, " +
         std::to_string(s.terms.by_power[0].triad[1].power) + ", x, v);\n    align(q, v, b);\n  }\n";
  return f + "}\n";
}

std::string Source(const ExportSource& s, bool single) {
  const uint32_t form = s.terms.by_power[0].alignment_form;
  std::string c = "/*\n" + ProvenanceLines(s, single ? "c --float" : "c", " * ") + " */\n";
  c += "#include \"incal_calibration.h\"\n\n#include <math.h>\n\n";
  const char* fns[][2] = {{"SQRT", "sqrt"}, {"SIN", "sin"}, {"COS", "cos"}, {"ATAN2", "atan2"}, {"HYPOT", "hypot"},
                          {"FMOD", "fmod"}};
  for (const auto& fn : fns) c += std::string("#define INCAL_") + fn[0] + " " + fn[1] + (single ? "f" : "") + "\n";
  c += "#define INCAL_TEMPERATURE_ORDER " + std::to_string(s.terms.temperature_order()) + "\n";
  c += "#define INCAL_ALIGNMENT_EXACT " + std::to_string(form == INCAL_ALIGNMENT_EXACT ? 1 : 0) + "\n\n";
  if (s.terms.temperature_order() > 0)
    c += "static const incal_real kReferenceC = " + Literal(s.terms.reference_c, single) + "; /* degrees C */\n";
  c += "/* The normal form's terms, row k multiplying (T - kReferenceC)^k: per triad poly[0..power][3]\n"
       " * (u_i = sum_k poly[k][i] x_i^k), matrix[9] (row-major), bias[3]; then q4, q5, q6 (radians). */\n";
  if (s.gravity) c += Table("kGravity", TriadTerms(s.terms, INCAL_TRIAD_GRAVITY), single);
  if (s.magnetic) {
    c += Table("kMagnetic", TriadTerms(s.terms, INCAL_TRIAD_MAGNETIC), single);
    std::vector<std::vector<double>> q;
    for (const auto& nf : s.terms.by_power)
      q.push_back(form == INCAL_ALIGNMENT_NONE ? std::vector<double>{0, 0, 0}
                                               : std::vector<double>(nf.alignment, nf.alignment + 3));
    c += Table("kAlignment", q, single);
  }
  c += AxisTables(s, single) + kFunctions;
  if (s.magnetic) c += kAlignmentFunction;
  c += "\n" + CorrectFunction(s);
  if (s.gravity) c += std::string(kAnglesBody) + "\n" + AnglesFunction(s, single);
  return c;
}

std::string TestMainBody(const ExportSource& s) {
  std::string c = R"(
static double rel3(const incal_real* got, const double* want) {
  double d = 0, n = 0;
  int i;
  for (i = 0; i < 3; ++i) {
    const double e = (double)got[i] - want[i];
    d += e * e;
    n += want[i] * want[i];
  }
  return n > 0 ? sqrt(d / n) : sqrt(d);
}

static double angle_diff(double a, double b) {
  double d = fmod(a - b, 360.0);
  if (d < -180.0) d += 360.0;
  if (d >= 180.0) d -= 360.0;
  return fabs(d);
}

static void worse(double* worst, double e) {
  if (e > *worst) *worst = e;
}

int main(void) {
  double worst[5] = {0, 0, 0, 0, 0};
  int i, j, ok;
  for (i = 0; i < N_VECTORS; ++i) {
    incal_real rg[3], rb[3], g[3] = {0, 0, 0}, b[3] = {0, 0, 0};
    for (j = 0; j < 3; ++j) {
      rg[j] = (incal_real)kRaw[i][j];
      rb[j] = (incal_real)kRaw[i][3 + j];
    }
)";
  std::string call = "    incal_correct(";
  if (s.gravity) call += "rg, ";
  if (s.magnetic) call += "rb, ";
  if (s.terms.temperature_order() > 0) call += "(incal_real)kRaw[i][6], ";
  if (s.gravity) call += "g, ";
  if (s.magnetic) call += "b, ";
  c += call.substr(0, call.size() - 2) + ");\n";
  if (!s.gravity) c += "    (void)rg;\n";
  if (!s.magnetic) c += "    (void)rb;\n";
  if (s.gravity) c += "    worse(&worst[0], rel3(g, kWant[i]));\n";
  if (s.magnetic) c += "    worse(&worst[1], rel3(b, kWant[i] + 3));\n";
  if (s.gravity) {
    c += std::string("    {\n      incal_survey_angles a;\n      incal_angles(g, ") + (s.magnetic ? "b, " : "") +
         "&a);\n"
         "      worse(&worst[2], angle_diff(a.inc_deg, kWant[i][6]));\n"
         "      if (kWant[i][9] != 0) worse(&worst[3], a.tf_defined ? angle_diff(a.tf_deg, kWant[i][7]) : 180.0);\n"
         "      if (kWant[i][10] != 0) worse(&worst[4], a.azi_defined ? angle_diff(a.azi_deg, kWant[i][8]) : 180.0);\n"
         "    }\n";
  } else {
    c += "    (void)angle_diff;\n";
  }
  c += R"(  }
  ok = worst[0] <= kLimitG && worst[1] <= kLimitB && worst[2] <= kLimitInc && worst[3] <= kLimitTf &&
       worst[4] <= kLimitAzi;
  printf("incal_calibration_test: %d vectors; worst differences from incal: gravity %.3g, field %.3g (relative); "
         "inc %.3g, tf %.3g, azi %.3g deg: %s\n",
         N_VECTORS, worst[0], worst[1], worst[2], worst[3], worst[4], ok ? "ok" : "FAILED");
  if (!ok)
    printf("limits: gravity %.3g, field %.3g; inc %.3g, tf %.3g, azi %.3g deg\n", kLimitG, kLimitB, kLimitInc,
           kLimitTf, kLimitAzi);
  return ok ? 0 : 1;
}
)";
  return c;
}

// What the generated code computes, operation for operation, in T (float
// for the float32 version): the basis of the error it states.
template <typename T>
struct LikeC {
  const ExportSource& s;
  std::vector<std::vector<double>> rows[2];
  std::vector<std::vector<double>> alignment;  // q4, q5, q6 per temperature power

  explicit LikeC(const ExportSource& src) : s(src) {
    for (int t = 0; t < 2; ++t) rows[t] = TriadTerms(s.terms, t);
    for (const auto& f : s.terms.by_power) alignment.emplace_back(f.alignment, f.alignment + 3);
  }
  T At(const std::vector<std::vector<double>>& r, size_t i, T d) const {
    T v = T(r[0][i]), p = T(1);
    for (size_t k = 1; k < r.size(); ++k) {
      p = p * d;
      v = v + T(r[k][i]) * p;
    }
    return v;
  }
  incal_normal_form_triad Triad(int t, T d) const {
    incal_normal_form_triad nt{};
    nt.power = s.terms.by_power[0].triad[t].power;
    size_t i = 0;
    for (uint32_t k = 0; k <= nt.power; ++k)
      for (int a = 0; a < 3; ++a) nt.poly[k][a] = At(rows[t], i++, d);
    for (double& m : nt.matrix) m = At(rows[t], i++, d);
    for (double& b : nt.bias) b = At(rows[t], i++, d);
    return nt;
  }
  void Correct(const ExportStation& st, T* g, T* b) const {
    const T d = s.terms.temperature_order() > 0 ? T(st.temperature_c) - T(s.terms.reference_c) : T(0);
    incal_normal_form nf{};
    nf.triad[0] = Triad(0, d);
    nf.triad[1] = Triad(1, d);
    nf.alignment_form = s.terms.by_power[0].alignment_form;
    for (int i = 0; i < 3; ++i)
      nf.alignment[i] = nf.alignment_form == INCAL_ALIGNMENT_NONE ? 0.0 : At(alignment, i, d);
    T rg[3], rb[3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (s.axes(i, j) != 0) {
          rg[i] = T(s.axes(i, j)) * T(st.raw_g[j]);
          rb[i] = T(s.axes(i, j)) * T(st.raw_b[j]);
        }
    ApplyNormalForm<T>(nf, s.gravity ? rg : nullptr, s.magnetic ? rb : nullptr, g, b);
  }
  static T Wrap360(T deg) {
    T w = std::fmod(deg, T(360));
    if (w < 0) w = w + T(360);
    if (w >= T(360)) w = 0;
    return w + T(0);
  }
  static T Deg(T r) { return r * T(180) / T(3.14159265358979323846); }
  // inc, tf, azi; tf and azi NaN where the code says undefined.
  void Angles(const T* g, const T* b, double* out) const {
    const T gxy = std::hypot(g[0], g[1]);
    const T G = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    out[0] = Deg(std::atan2(gxy, g[2]));
    const bool defined = G > 0 && gxy / G >= T(1e-9);
    out[1] = defined ? Wrap360(Deg(std::atan2(-g[0], -g[1]))) : NAN;
    out[2] = NAN;
    if (!s.magnetic || !defined) return;
    const T y = G * (g[0] * b[1] - g[1] * b[0]);
    const T x = b[2] * (g[0] * g[0] + g[1] * g[1]) - g[2] * (g[0] * b[0] + g[1] * b[1]);
    T azi = Wrap360(Deg(std::atan2(y, x)));
    if (s.coefficients.reference.declination_deg != 0)
      azi = Wrap360(azi + T(s.coefficients.reference.declination_deg));
    out[2] = azi;
  }
};

double Relative(const float* got, const Eigen::Vector3d& want) {
  const Eigen::Vector3d g(got[0], got[1], got[2]);
  return want.norm() > 0 ? (g - want).norm() / want.norm() : (g - want).norm();
}

double AngleDifference(double a, double b) { return std::abs(WrapDegrees180(a - b)); }

// Whether tf and azimuth count at this station (incal's statistics' rule).
bool CountsTfAzi(const ExportSource& s, const ExportStation& st) {
  return st.angles.tf_deg.has_value() && st.angles.inc_deg >= s.coefficients.min_inclination_deg;
}

SinglePrecisionError MeasureSinglePrecision(const ExportSource& s) {
  const LikeC<float> code(s);
  SinglePrecisionError e;
  for (const ExportStation& st : s.stations) {
    float g[3] = {0, 0, 0}, b[3] = {0, 0, 0};
    code.Correct(st, g, b);
    if (s.gravity) e.gravity_relative = std::max(e.gravity_relative, Relative(g, st.g));
    if (s.magnetic) e.field_relative = std::max(e.field_relative, Relative(b, st.b));
    if (!s.gravity) continue;
    double a[3];
    code.Angles(g, b, a);
    e.inc_deg = std::max(e.inc_deg, AngleDifference(a[0], st.angles.inc_deg));
    if (!CountsTfAzi(s, st)) continue;
    e.tf_deg = std::max(e.tf_deg, std::isnan(a[1]) ? 180.0 : AngleDifference(a[1], *st.angles.tf_deg));
    if (s.magnetic && st.angles.azi_deg)
      e.azi_deg = std::max(e.azi_deg, std::isnan(a[2]) ? 180.0 : AngleDifference(a[2], *st.angles.azi_deg));
  }
  return e;
}

// Every station, or an even spread of 1000 of a larger dataset.
std::vector<const ExportStation*> Vectors(const ExportSource& s) {
  std::vector<const ExportStation*> v;
  const size_t n = s.stations.size(), keep = std::min<size_t>(n, 1000);
  for (size_t i = 0; i < keep; ++i) v.push_back(&s.stations[i * n / keep]);
  return v;
}

std::string VectorTable(const char* name, const std::vector<const ExportStation*>& v,
                        const std::function<std::vector<double>(const ExportStation&)>& row) {
  std::string t = std::string("static const double ") + name + "[N_VECTORS][" +
                  std::to_string(row(*v[0]).size()) + "] = {\n";
  for (const ExportStation* st : v) t += "    " + List(row(*st), false) + ",\n";
  return t + "};\n";
}

std::string LimitLine(const char* name, double value) { return std::string("static const double ") + name + " = " + Literal(value, false) + ";\n"; }

std::string TestMain(const ExportSource& s, bool single, const SinglePrecisionError& e) {
  const std::vector<const ExportStation*> v = Vectors(s);
  // The limits a float32 build must meet are the errors stated in the
  // header, plus a millionth of them for the rounding of their printing.
  const double slack = 1 + 1e-6;
  std::string c = "/*\n" + ProvenanceLines(s, single ? "c --float" : "c", " * ") +
                  " *\n * Test vectors: raw in, corrected out, from incal's own evaluation (incal apply) of the\n"
                  " * fit's stations. Build: cc -std=c99 incal_calibration.c incal_calibration_test.c -lm\n */\n";
  c += "#include <math.h>\n#include <stdio.h>\n\n#include \"incal_calibration.h\"\n\n";
  c += "#define N_VECTORS " + std::to_string(v.size()) + "\n";
  c += LimitLine("kLimitG", single ? e.gravity_relative * slack : kVectorLimitDouble);
  c += LimitLine("kLimitB", single ? e.field_relative * slack : kVectorLimitDouble);
  c += LimitLine("kLimitInc", single ? e.inc_deg * slack : kAngleLimitDouble);
  c += LimitLine("kLimitTf", single ? e.tf_deg * slack : kAngleLimitDouble);
  c += LimitLine("kLimitAzi", single ? e.azi_deg * slack : kAngleLimitDouble);
  c += VectorTable("kRaw", v, [](const ExportStation& st) {
    return std::vector<double>{st.raw_g[0], st.raw_g[1], st.raw_g[2], st.raw_b[0], st.raw_b[1], st.raw_b[2],
                               st.temperature_c};
  });
  c += VectorTable("kWant", v, [&](const ExportStation& st) {
    const bool tf = CountsTfAzi(s, st), azi = tf && st.angles.azi_deg.has_value();
    return std::vector<double>{st.g[0], st.g[1], st.g[2], st.b[0], st.b[1], st.b[2], st.angles.inc_deg,
                               tf ? *st.angles.tf_deg : 0.0, azi ? *st.angles.azi_deg : 0.0, tf ? 1.0 : 0.0,
                               azi ? 1.0 : 0.0};
  });
  c += TestMainBody(s);
  return c;
}

}  // namespace

CExport ExportC(const ExportSource& s, bool single_precision) {
  CExport out;
  if (single_precision) out.single = MeasureSinglePrecision(s);
  out.files.emplace_back("incal_calibration.h", Header(s, single_precision, out.single));
  out.files.emplace_back("incal_calibration.c", Source(s, single_precision));
  out.files.emplace_back("incal_calibration_test.c", TestMain(s, single_precision, out.single));
  return out;
}

}  // namespace incal
