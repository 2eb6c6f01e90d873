#include "jobs/rank_column.h"

namespace incal {
namespace {

constexpr EnumName<RankColumn> kRankColumnNames[] = {
    {RankColumn::kValRmsInc, "val_rms_inc"}, {RankColumn::kValRmsTf, "val_rms_tf"},
    {RankColumn::kValRmsAzi, "val_rms_azi"}, {RankColumn::kValMaxInc, "val_max_inc"},
    {RankColumn::kValMaxTf, "val_max_tf"},   {RankColumn::kValMaxAzi, "val_max_azi"},
    {RankColumn::kFitRmsInc, "fit_rms_inc"}, {RankColumn::kFitRmsTf, "fit_rms_tf"},
    {RankColumn::kFitRmsAzi, "fit_rms_azi"}, {RankColumn::kAic, "aic"},
    {RankColumn::kBic, "bic"},               {RankColumn::kCost, "cost"},
    {RankColumn::kTimeMs, "time_ms"}};

}  // namespace

const char* ToString(RankColumn v) { return NameOf(kRankColumnNames, v); }
bool FromString(const std::string& s, RankColumn* v) { return ValueOf(kRankColumnNames, s, v); }
template <>
std::vector<std::string> AllStrings<RankColumn>() { return NamesOf(kRankColumnNames); }

bool IsValidationColumn(RankColumn v) {
  switch (v) {
    case RankColumn::kValRmsInc:
    case RankColumn::kValRmsTf:
    case RankColumn::kValRmsAzi:
    case RankColumn::kValMaxInc:
    case RankColumn::kValMaxTf:
    case RankColumn::kValMaxAzi: return true;
    default: return false;
  }
}

}  // namespace incal
