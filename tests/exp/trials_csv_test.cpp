// SPDX-License-Identifier: MIT
#include "magex/exp/trials_csv.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "magex/core/error.hpp"
#include "magex/core/files.hpp"
#include "test_support.hpp"

namespace magex::exp {
namespace {

using ::testing::HasSubstr;

TrialRow sample_row() {
  TrialRow row;
  row.map = "lab_f_scan";
  row.planner = "hungarian";
  row.agents = 4;
  row.trial = 7;
  row.seed = 123;
  row.start_x = 10;
  row.start_y = 20;
  row.mean_distance = 293.5212345;
  row.makespan = 310.25;
  row.lower_bound = 120.5;
  row.coverage = 1.0;
  row.decisions = 42;
  row.wall_s = 0.25;
  row.status = "ok";
  row.explored_rule = "segment";
  return row;
}

TEST(TrialsCsv, HeaderIsTheFormatsContract) {
  EXPECT_EQ(trials_csv_header(),
            "map,planner,agents,trial,seed,start_x,start_y,mean_distance,makespan,lower_bound,"
            "coverage,decisions,wall_s,status,explored_rule");
}

TEST(TrialsCsv, LineRoundTrips) {
  const TrialRow row = sample_row();
  const std::string line = to_csv_line(row);
  EXPECT_EQ(line,
            "lab_f_scan,hungarian,4,7,123,10,20,293.5212,310.2500,120.5000,1.000000,42,0.2500,ok,"
            "segment");
  const TrialRow back = parse_trial_row(line, "t.csv", 2);
  EXPECT_EQ(to_csv_line(back), line);
}

TEST(TrialsCsv, EmptyColumnsAndQuotedStatusRoundTrip) {
  TrialRow row = sample_row();
  row.lower_bound.reset();
  row.wall_s.reset();
  row.status = "error:start, \"x\" bad";
  const std::string line = to_csv_line(row);
  const TrialRow back = parse_trial_row(line, "t.csv", 2);
  EXPECT_FALSE(back.lower_bound.has_value());
  EXPECT_FALSE(back.wall_s.has_value());
  EXPECT_EQ(back.status, row.status);
}

TEST(TrialsCsv, WriterAppendsAndReaderReadsBack) {
  const auto dir = testing::make_temp_dir("csv");
  {
    TrialsCsvWriter writer(dir / "trials.csv");
    writer.append(sample_row());
  }
  {
    TrialsCsvWriter writer(dir / "trials.csv");  // reopening does not repeat the header
    TrialRow second = sample_row();
    second.trial = 8;
    writer.append(second);
  }
  const auto rows = read_trials_csv(dir / "trials.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].trial, 8);
}

TEST(TrialsCsv, ReaderIgnoresACutShortLastLine) {
  const auto dir = testing::make_temp_dir("csv");
  write_file_atomic(dir / "trials.csv", trials_csv_header() + "\n" + to_csv_line(sample_row()) +
                                            "\nlab_f_scan,hung");
  EXPECT_EQ(read_trials_csv(dir / "trials.csv").size(), 1u);
}

TEST(TrialsCsv, ReaderRejectsWrongHeaderAndBadNumbers) {
  const auto dir = testing::make_temp_dir("csv");
  write_file_atomic(dir / "a.csv", "x,y\n");
  EXPECT_THROW(read_trials_csv(dir / "a.csv"), InputError);
  std::string line = to_csv_line(sample_row());
  line.replace(line.find(",4,"), 3, ",four,");
  write_file_atomic(dir / "b.csv", trials_csv_header() + "\n" + line + "\n");
  try {
    read_trials_csv(dir / "b.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("b.csv:2: column 'agents' = 'four': expected a number"));
  }
}

}  // namespace
}  // namespace magex::exp
