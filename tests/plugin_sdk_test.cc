// The plugin SDK's C glue: an exception of any type, thrown anywhere a
// plugin's C++ code may throw, comes back as an error return with a
// message; none crosses the C boundary (which would end the process).
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "incal/model_sdk.h"
#include "incal/solver_sdk.h"

namespace incal {
namespace {

struct NotAnException {};

// Throws whatever its option `throw` names.
void ThrowAsAsked(const sdk::Options& options) {
  const std::string what = options.GetChoice("throw", "nothing", {"nothing", "std", "int", "struct"});
  if (what == "std") throw std::runtime_error("a std exception");
  if (what == "int") throw 7;
  if (what == "struct") throw NotAnException{};
}

class ThrowingModel : public sdk::ModelBase {
 public:
  explicit ThrowingModel(const sdk::Options& options) {
    ThrowAsAsked(options);
    coefficients_.push_back({"k", INCAL_GROUP_GRAVITY, INCAL_KIND_SCALE, 0});
    // Not ascending: CheckTables refuses it after construction.
    columns_ = options.Has("bad_columns") ? std::vector<size_t>{0, 0} : std::vector<size_t>{0};
  }
  uint32_t Triads() const { return INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY); }
  const std::vector<sdk::Coefficient>& Coefficients() const { return coefficients_; }
  const std::vector<size_t>& Columns(int) const { return columns_; }
  void Nominal(double, double, double* params) const { params[0] = 1; }
  template <typename T>
  void Correct(int, const T* cols, const double* raw, T* out) const {
    for (int i = 0; i < 3; ++i) out[i] = cols[0] * raw[i];
  }

 private:
  std::vector<sdk::Coefficient> coefficients_;
  std::vector<size_t> columns_;
};

void ValidateThrowing(const sdk::Options& options) { ThrowAsAsked(options); }
void SolveThrowing(const incal_problem&, const sdk::Options& options, double*, incal_solve_summary*) {
  ThrowAsAsked(options);
}

const std::vector<std::pair<std::string, std::string>> kThrows = {
    {"std", "a std exception"}, {"int", "not derived from std::exception"}, {"struct", "not derived from std::exception"}};

TEST(PluginSdk, GuardTurnsAnyExceptionIntoAnErrorReturn) {
  for (const auto& [what, message] : kThrows) {
    char err[256] = "";
    const incal_option option{"throw", what.c_str()};
    EXPECT_EQ(sdk::Guard([&] { ThrowAsAsked(sdk::Options(&option, 1)); }, err, sizeof err), 1) << what;
    EXPECT_NE(std::string(err).find(message), std::string::npos) << what << ": " << err;
  }
  char err[8] = "x";
  EXPECT_EQ(sdk::Guard([] {}, err, sizeof err), 0);
  // A message longer than the buffer is cut and still terminated.
  EXPECT_EQ(sdk::Guard([] { throw std::runtime_error("a long message indeed"); }, err, sizeof err), 1);
  EXPECT_EQ(std::strlen(err), sizeof err - 1);
}

TEST(PluginSdk, ModelCreateReturnsNullForAnyException) {
  using Table = sdk::internal::ModelTable<ThrowingModel>;
  for (const auto& [what, message] : kThrows) {
    char err[256] = "";
    const incal_option option{"throw", what.c_str()};
    EXPECT_EQ(Table::Create(&option, 1, err, sizeof err), nullptr) << what;
    EXPECT_NE(std::string(err).find(message), std::string::npos) << what << ": " << err;
  }
  char err[256] = "";
  const incal_option bad{"bad_columns", "yes"};
  EXPECT_EQ(Table::Create(&bad, 1, err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("model plugin is inconsistent"), std::string::npos) << err;
  void* good = Table::Create(nullptr, 0, err, sizeof err);
  ASSERT_NE(good, nullptr) << err;
  Table::Destroy(good);
}

TEST(PluginSdk, SolverEntriesReturnAnErrorForAnyException) {
  using Table = sdk::SolverTable<ValidateThrowing, SolveThrowing>;
  incal_problem problem{};
  incal_solve_summary summary{};
  double x = 0;
  for (const auto& [what, message] : kThrows) {
    const incal_option option{"throw", what.c_str()};
    char err[256] = "";
    EXPECT_EQ(Table::Validate(&option, 1, err, sizeof err), 1) << what;
    EXPECT_NE(std::string(err).find(message), std::string::npos) << what << ": " << err;
    std::strcpy(err, "");
    EXPECT_EQ(Table::Solve(&problem, &option, 1, &x, &summary, err, sizeof err), 1) << what;
    EXPECT_NE(std::string(err).find(message), std::string::npos) << what << ": " << err;
  }
  char err[256] = "";
  EXPECT_EQ(Table::Solve(&problem, nullptr, 0, &x, &summary, err, sizeof err), 0) << err;
}

}  // namespace
}  // namespace incal
