// summary.csv's paired comparisons: differences, ratios and their bootstrap intervals against
// values computed by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "uneven/core/text.hpp"
#include "uneven/metrics/summary.hpp"

namespace uneven {
namespace {

/// runs.csv rows for variants "base" and "other" on `n` pairs: tracking error e(i) for base and
/// other(i) for the other variant, the same kappa, plan time 10 ms for both.
template <typename Other>
metrics::CsvTable two_variants(int n, Other other) {
  metrics::CsvTable t;
  t.header = {"variant", "pair_id", "status", "plan_ms", "kappa_mean", "tracking_error_mean_m"};
  for (int i = 0; i < n; ++i) {
    const double e = 0.001 * (1 + i % 7);
    t.rows.push_back({"base", std::to_string(i), "ok", "10", "0.5", format_double(e)});
    t.rows.push_back({"other", std::to_string(i), "ok", "10", "0.5", format_double(other(i, e))});
  }
  return t;
}

double cell(const metrics::CsvTable& s, int row, const std::string& col) {
  return parse_double(
             s.rows[static_cast<std::size_t>(row)][static_cast<std::size_t>(s.column(col))])
      .value_or(NAN);
}

TEST(PairedStatistics, ATwiceLargerErrorHasRatioTwoWithATightIntervalAndEveryPairWorse) {
  const auto s = metrics::summarize(two_variants(50, [](int, double e) { return 2 * e; }),
                                    {"base", "other"}, 1.0);
  EXPECT_EQ(s.rows[0][static_cast<std::size_t>(s.column("baseline"))], "");
  EXPECT_EQ(s.rows[1][static_cast<std::size_t>(s.column("baseline"))], "base");
  EXPECT_EQ(cell(s, 1, "tracking_error_paired_pairs"), 50);
  EXPECT_NEAR(cell(s, 1, "tracking_error_ratio"), 2.0, 1e-4);
  // Whatever pairs a resample draws, the ratio of the means is 2.
  EXPECT_NEAR(cell(s, 1, "tracking_error_ratio_ci_lo"), 2.0, 1e-4);
  EXPECT_NEAR(cell(s, 1, "tracking_error_ratio_ci_hi"), 2.0, 1e-4);
  double mean = 0;
  for (int i = 0; i < 50; ++i) mean += 0.001 * (1 + i % 7) / 50;
  EXPECT_NEAR(cell(s, 1, "tracking_error_diff_mean"), mean, 1e-9);
  EXPECT_LT(cell(s, 1, "tracking_error_diff_ci_lo"), mean);
  EXPECT_GT(cell(s, 1, "tracking_error_diff_ci_hi"), mean);
  EXPECT_EQ(cell(s, 1, "tracking_error_worse_share"), 1.0);
  // Equal plan times: no difference, no pair worse.
  EXPECT_EQ(cell(s, 1, "plan_ms_diff_mean"), 0.0);
  EXPECT_EQ(cell(s, 1, "plan_ms_worse_share"), 0.0);
}

TEST(PairedStatistics, SymmetricNoiseGivesAnIntervalAroundNoDifferenceAndTheSameNumbersTwice) {
  auto noisy = [](int i, double e) { return e + (i % 2 ? 0.0005 : -0.0005); };
  const auto s = metrics::summarize(two_variants(60, noisy), {"base", "other"}, 1.0);
  EXPECT_LT(cell(s, 1, "tracking_error_diff_ci_lo"), 0.0);
  EXPECT_GT(cell(s, 1, "tracking_error_diff_ci_hi"), 0.0);
  EXPECT_LT(cell(s, 1, "tracking_error_ratio_ci_lo"), 1.0);
  EXPECT_GT(cell(s, 1, "tracking_error_ratio_ci_hi"), 1.0);
  EXPECT_NEAR(cell(s, 1, "tracking_error_worse_share"), 0.5, 1e-9);
  const auto again = metrics::summarize(two_variants(60, noisy), {"base", "other"}, 1.0);
  EXPECT_EQ(s.rows, again.rows);  // seeded bootstrap
}

TEST(PairedStatistics, TheSummaryDoesNotDependOnTheOrderRowsWereWrittenIn) {
  // A batch writes rows as pairs finish: another --jobs or machine load reorders them.
  auto varied = [](int i, double e) { return e * (1.0 + 0.37 * std::sin(1.7 * i)); };
  const metrics::CsvTable in_order = two_variants(40, varied);
  metrics::CsvTable shuffled = in_order;
  std::reverse(shuffled.rows.begin(), shuffled.rows.end());
  std::rotate(shuffled.rows.begin(), shuffled.rows.begin() + 17, shuffled.rows.end());
  const auto a = metrics::summarize(in_order, {"base", "other"}, 1.0);
  const auto b = metrics::summarize(shuffled, {"base", "other"}, 1.0);
  ASSERT_EQ(a.header, b.header);
  for (std::size_t r = 0; r < a.rows.size(); ++r)
    for (std::size_t k = 0; k < a.header.size(); ++k)
      EXPECT_EQ(a.rows[r][k], b.rows[r][k]) << a.header[k] << " of " << a.rows[r][0];
}

TEST(PairedStatistics, OnlyPairsBothVariantsHaveCount) {
  auto t = two_variants(10, [](int, double e) { return 3 * e; });
  // The other variant's pairs 0-3 have no tracking error (no trajectory).
  for (auto& row : t.rows)
    if (row[0] == "other" && std::stoi(row[1]) < 4) row[5] = "";
  const auto s = metrics::summarize(t, {"base", "other"}, 1.0);
  EXPECT_EQ(cell(s, 1, "tracking_error_paired_pairs"), 6);
  EXPECT_NEAR(cell(s, 1, "tracking_error_ratio"), 3.0, 1e-4);
  EXPECT_EQ(cell(s, 1, "kappa_paired_pairs"), 10);
}

TEST(PairedStatistics, TheMeanTrackingErrorHasAnIntervalAroundIt) {
  const auto s =
      metrics::summarize(two_variants(70, [](int, double e) { return e; }), {"base", "other"}, 1.0);
  const double mean = cell(s, 0, "tracking_error_mean_m");
  EXPECT_NEAR(mean, 0.004, 1e-9);  // 1..7 mm, ten times each
  EXPECT_LT(cell(s, 0, "tracking_error_mean_ci_lo_m"), mean);
  EXPECT_GT(cell(s, 0, "tracking_error_mean_ci_hi_m"), mean);
  // Standard error 2 mm / sqrt(70) = 0.24 mm: the interval is about +-0.47 mm.
  EXPECT_NEAR(cell(s, 0, "tracking_error_mean_ci_hi_m") - cell(s, 0, "tracking_error_mean_ci_lo_m"),
              2 * 1.96 * 0.002 / std::sqrt(70.0), 0.0002);
}

TEST(PairedStatistics, ANamedBaselineIsComparedInsteadOfTheFirstVariant) {
  auto t = two_variants(20, [](int, double e) { return 2 * e; });
  const std::size_t rows = t.rows.size();
  for (std::size_t i = 0; i < rows; ++i)
    if (t.rows[i][0] == "other") {
      auto row = t.rows[i];
      row[0] = "third";
      row[5] = format_double(3 * parse_double(row[5]).value_or(0.0));
      t.rows.push_back(row);
    }
  const auto s = metrics::summarize(t, {"base", "other", "third"}, 1.0, {"", "", "other"});
  EXPECT_EQ(s.rows[2][static_cast<std::size_t>(s.column("baseline"))], "other");
  EXPECT_NEAR(cell(s, 2, "tracking_error_ratio"), 3.0, 1e-4);
  EXPECT_NEAR(cell(s, 1, "tracking_error_ratio"), 2.0, 1e-4);  // the first stays the default
}

}  // namespace
}  // namespace uneven
