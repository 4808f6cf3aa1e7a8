// SPDX-License-Identifier: MIT
// `magex compare` and exp::compare_trials: ratios to a baseline pooled over trials.csv files,
// their standard errors, labels, limits and the refusals, on hand-made files.
#include "magex/exp/compare.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "magex/core/error.hpp"
#include "magex/exp/trials_csv.hpp"
#include "test_support.hpp"

namespace magex {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

exp::TrialRow row(const std::string& map, const std::string& planner, int agents, int trial,
                  std::uint64_t seed, double distance) {
  exp::TrialRow r;
  r.map = map;
  r.planner = planner;
  r.agents = agents;
  r.trial = trial;
  r.seed = seed;
  r.start_x = 3 + trial;
  r.start_y = 4 + static_cast<int>(seed);
  r.mean_distance = distance;
  r.makespan = distance;
  r.coverage = 1.0;
  r.decisions = 10;
  r.explored_rule = "segment";
  return r;
}

fs::path write_trials(const fs::path& dir, const std::vector<exp::TrialRow>& rows) {
  fs::create_directories(dir);
  std::ofstream out(dir / "trials.csv");
  out << exp::trials_csv_header() << "\n";
  for (const auto& r : rows)
    out << exp::to_csv_line(r) << "\n";
  return dir;
}

// Two evaluations of map "a" on different seeds (so they pool) and one of map "b".
struct Fixture {
  fs::path dir = testing::make_temp_dir("compare");
  fs::path seed1 = write_trials(
      dir / "seed1", {row("a", "hungarian", 2, 0, 1, 100.0), row("a", "magdqn", 2, 0, 1, 90.0),
                      row("a", "hungarian", 2, 1, 1, 200.0), row("a", "magdqn", 2, 1, 1, 190.0),
                      row("b", "hungarian", 2, 0, 1, 50.0), row("b", "magdqn", 2, 0, 1, 60.0)});
  fs::path seed2 = write_trials(
      dir / "seed2", {row("a", "hungarian", 2, 0, 2, 100.0), row("a", "magdqn", 2, 0, 2, 110.0),
                      row("a", "hungarian", 1, 0, 2, 40.0), row("a", "magdqn", 1, 0, 2, 41.0)});
};

TEST(Compare, PoolsFilesIntoOneRatioOfSumsWithItsStandardError) {
  Fixture f;
  const exp::Comparison c =
      exp::compare_trials({{f.seed1, ""}, {f.seed2, ""}}, "hungarian", {}, {});
  ASSERT_EQ(c.planners, std::vector<std::string>{"magdqn"});
  EXPECT_EQ(c.maps, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(c.agents, (std::vector<int>{1, 2}));
  const exp::RatioCell* a2 = c.find("magdqn", "a", 2);
  ASSERT_NE(a2, nullptr);
  EXPECT_EQ(a2->pairs, 3);
  EXPECT_DOUBLE_EQ(a2->ratio, 390.0 / 400.0);
  // d_i = a_i - R b_i = -7.5, -5, 12.5; sd = sqrt(237.5 / 2); SE = sd / (sqrt(3) * 400 / 3).
  ASSERT_TRUE(a2->standard_error.has_value());
  EXPECT_NEAR(*a2->standard_error, std::sqrt(237.5 / 2.0) / (std::sqrt(3.0) * 400.0 / 3.0), 1e-12);
  // One pair: a ratio, no standard error.
  const exp::RatioCell* a1 = c.find("magdqn", "a", 1);
  ASSERT_NE(a1, nullptr);
  EXPECT_DOUBLE_EQ(a1->ratio, 41.0 / 40.0);
  EXPECT_FALSE(a1->standard_error.has_value());
  // All maps at 2 agents: every pair of a and b.
  const exp::RatioCell* all2 = c.find("magdqn", "all maps", 2);
  ASSERT_NE(all2, nullptr);
  EXPECT_EQ(all2->pairs, 4);
  EXPECT_DOUBLE_EQ(all2->ratio, 450.0 / 450.0);
  EXPECT_EQ(c.find("magdqn", "b", 1), nullptr);
}

TEST(Compare, MakespanMetricDividesMakespans) {
  fs::path dir = testing::make_temp_dir("compare-makespan");
  exp::TrialRow h = row("a", "hungarian", 2, 0, 1, 100.0);
  h.makespan = 150.0;
  exp::TrialRow m = row("a", "magdqn", 2, 0, 1, 90.0);
  m.makespan = 120.0;
  write_trials(dir, {h, m});
  const exp::Comparison c =
      exp::compare_trials({{dir, ""}}, "hungarian", {}, {}, exp::CompareMetric::makespan);
  EXPECT_DOUBLE_EQ(c.find("magdqn", "a", 2)->ratio, 120.0 / 150.0);
  EXPECT_THAT(exp::comparison_markdown(c), HasSubstr("Makespan, ratio of sums"));
  const exp::Comparison d = exp::compare_trials({{dir, ""}}, "hungarian", {}, {});
  EXPECT_DOUBLE_EQ(d.find("magdqn", "a", 2)->ratio, 90.0 / 100.0);
  EXPECT_EQ(exp::parse_compare_metric("makespan"), exp::CompareMetric::makespan);
  EXPECT_EQ(exp::parse_compare_metric("mean-distance"), exp::CompareMetric::mean_distance);
  try {
    exp::parse_compare_metric("distance");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("mean-distance or makespan"));
  }
}

TEST(Compare, LimitsMarkAndCountThePerMapCellsAboveThem) {
  Fixture f;
  const exp::Comparison c = exp::compare_trials({{f.seed1, ""}, {f.seed2, ""}}, "hungarian", {},
                                                exp::parse_ratio_limits("1:1.05,2-10:1"));
  EXPECT_FALSE(c.find("magdqn", "a", 1)->above_limit);  // 1.025 <= 1.05
  EXPECT_FALSE(c.find("magdqn", "a", 2)->above_limit);  // 0.975
  EXPECT_TRUE(c.find("magdqn", "b", 2)->above_limit);   // 1.2
  EXPECT_EQ(c.cells_above_limit("magdqn"), (std::pair<int, int>{1, 3}));
  // A ratio alone applies at every team size.
  const exp::Comparison every = exp::compare_trials({{f.seed1, ""}, {f.seed2, ""}}, "hungarian", {},
                                                    exp::parse_ratio_limits("1"));
  EXPECT_EQ(every.cells_above_limit("magdqn"), (std::pair<int, int>{2, 3}));
}

TEST(Compare, LimitListsAreParsedOrRefused) {
  const auto limits = exp::parse_ratio_limits("1-3:1.05, 4-10:1");
  ASSERT_EQ(limits.size(), 2u);
  EXPECT_EQ(limits[0].min_agents, 1);
  EXPECT_EQ(limits[0].max_agents, 3);
  EXPECT_DOUBLE_EQ(limits[0].limit, 1.05);
  EXPECT_EQ(limits[1].min_agents, 4);
  EXPECT_EQ(limits[1].max_agents, 10);
  for (const char* bad : {"", "x", "1-3:0", "3-1:1", "1-3:1,3-4:1", "1,2", "1-3:nan", "2:1:1"}) {
    EXPECT_THROW(exp::parse_ratio_limits(bad), ConfigError) << bad;
  }
}

TEST(Compare, TheCommandPrintsATablePerPlannerAndLabelsTellModelsApart) {
  Fixture f;
  // The same magdqn trials under two labels, and the baseline given twice with equal results.
  const auto o =
      testing::run_cli_streams("compare one=" + f.seed1.string() + " two=" + f.seed1.string() +
                               " " + f.seed1.string() + " --limit 1 --planners one,two");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("### one / hungarian"));
  EXPECT_THAT(o.out, HasSubstr("### two / hungarian"));
  EXPECT_THAT(o.out, HasSubstr("| map | 2 |"));
  // a: (90 + 190) / 300; b: one pair, 1.2, above the limit.
  EXPECT_THAT(o.out, HasSubstr("| a | 0.933 \u00b1 "));
  EXPECT_THAT(o.out, HasSubstr("| b | 1.200 * |"));
  EXPECT_THAT(o.out, HasSubstr("cells above the limit (*, per map): 1 of 2"));
  EXPECT_THAT(o.out, ::testing::Not(HasSubstr("### magdqn")));
}

TEST(Compare, TrialsWithoutTheBaselineOrGivenTwiceAreRefused) {
  Fixture f;
  const fs::path lone = write_trials(f.dir / "lone", {row("a", "magdqn", 3, 0, 5, 10.0)});
  const struct {
    std::string args;
    int code;
    std::string message;
  } cases[] = {
      {lone.string(), 2, "option '--baseline' = 'hungarian'"},
      {f.seed1.string() + " " + lone.string(), 3,
       "has no hungarian trial on the same start in the inputs"},
      {f.seed1.string() + " " + f.seed1.string(), 3, "expected each trial once (label the inputs"},
      {f.seed1.string() + " --limit 1-3", 2, "option '--limit' = '1-3'"},
      {f.seed1.string() + " --planners nope", 2, "option '--planners' = 'nope'"},
      {(f.dir / "missing").string(), 3, "no such file"},
  };
  for (const auto& c : cases) {
    const auto o = testing::run_cli_streams("compare " + c.args);
    EXPECT_EQ(o.code, c.code) << c.args << "\n" << o.err;
    EXPECT_THAT(o.err, StartsWith("error: ")) << c.args;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_THAT(o.err, HasSubstr(c.message)) << c.args;
    EXPECT_EQ(o.out, "") << c.args;
  }
  // Two different baseline results for one trial.
  const fs::path other = write_trials(f.dir / "other", {row("a", "hungarian", 2, 0, 1, 101.0)});
  const auto o = testing::run_cli_streams("compare " + f.seed1.string() + " " + other.string());
  EXPECT_EQ(o.code, 3) << o.err;
  EXPECT_THAT(o.err, HasSubstr("differs from the one in"));
}

TEST(Compare, PairsWithAnUnfinishedTrialAreLeftOutAndSaidSo) {
  Fixture f;
  auto capped = row("a", "magdqn", 2, 0, 1, 500.0);
  capped.status = "step_cap";
  const fs::path dir =
      write_trials(f.dir / "capped",
                   {row("a", "hungarian", 2, 0, 1, 100.0), capped,
                    row("a", "hungarian", 2, 1, 1, 200.0), row("a", "magdqn", 2, 1, 1, 190.0)});
  const exp::Comparison c = exp::compare_trials({{dir, ""}}, "hungarian", {}, {});
  EXPECT_EQ(c.skipped_pairs, 1);
  EXPECT_DOUBLE_EQ(c.find("magdqn", "a", 2)->ratio, 0.95);
  EXPECT_THAT(exp::comparison_markdown(c), HasSubstr("left out: 1 trial pairs"));
}

}  // namespace
}  // namespace magex
