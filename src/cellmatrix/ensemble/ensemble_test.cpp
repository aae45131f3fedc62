#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <set>

#include "cellmatrix/core/error.hpp"
#include "cellmatrix/ensemble/run_measures.hpp"
#include "cellmatrix/ensemble/run_table.hpp"
#include "cellmatrix/ensemble/sweep_plan.hpp"

namespace cellmatrix {
namespace {

TEST(ParseVariedKey, SplitsValuesAtCommas) {
  const VariedKey v = parse_varied_key(" cpm.temperature = 1, 2.5 ,4 ");
  EXPECT_EQ(v.key, "cpm.temperature");
  EXPECT_EQ(v.values, (std::vector<std::string>{"1", "2.5", "4"}));
}

TEST(ParseVariedKey, KeepsCommasInsideArraysTablesAndQuotes) {
  const VariedKey v = parse_varied_key(R"(k=[1,2],{a = 1, b = 2},"x,y",'p,q',plain)");
  EXPECT_EQ(v.values,
            (std::vector<std::string>{"[1,2]", "{a = 1, b = 2}", R"("x,y")", "'p,q'", "plain"}));
}

TEST(ParseVariedKey, RejectsMalformedTexts) {
  EXPECT_THROW(parse_varied_key("cpm.temperature"), InputError);
  EXPECT_THROW(parse_varied_key("=1,2"), InputError);
  EXPECT_THROW(parse_varied_key("k=1,,2"), InputError);
  EXPECT_THROW(parse_varied_key("k="), InputError);
  try {
    parse_varied_key("cpm.temperature=1,");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "--vary");
    EXPECT_EQ(e.key(), "cpm.temperature");
  }
}

TEST(SweepPlan, FirstKeySlowestReplicatesInnermost) {
  const SweepPlan plan({{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}}, 2);
  ASSERT_EQ(plan.point_count(), 6u);
  ASSERT_EQ(plan.run_count(), 12u);
  EXPECT_EQ(plan.point_of(0), 0u);
  EXPECT_EQ(plan.point_of(1), 0u);
  EXPECT_EQ(plan.replicate_of(1), 1);
  EXPECT_EQ(plan.point_of(2), 1u);
  EXPECT_EQ(plan.values(1), (std::vector<std::string>{"1", "y"}));
  EXPECT_EQ(plan.values(3), (std::vector<std::string>{"2", "x"}));
  EXPECT_EQ(plan.overrides(5), (std::vector<std::string>{"a=2", "b=z"}));
  EXPECT_EQ(plan.value_indices(4), (std::vector<std::size_t>{1, 1}));
}

TEST(SweepPlan, WithoutVariedKeysIsReplicatesOfOnePoint) {
  const SweepPlan plan({}, 3);
  EXPECT_EQ(plan.point_count(), 1u);
  EXPECT_EQ(plan.run_count(), 3u);
  EXPECT_TRUE(plan.overrides(0).empty());
}

TEST(SweepPlan, RejectsDuplicateKeysNoReplicatesAndHugeSweeps) {
  EXPECT_THROW(SweepPlan({{"a", {"1"}}, {"a", {"2"}}}, 1), InputError);
  EXPECT_THROW(SweepPlan({{"a", {"1"}}}, 0), InputError);
  EXPECT_THROW(SweepPlan({{"a", {"1", "2"}}}, 600'000), InputError);
}

TEST(RunSeed, KnownValuesOfTheDocumentedFormula) {
  // Computed independently (Python, arbitrary-precision integers masked to 63 bits).
  EXPECT_EQ(run_seed(1, 0), 1097491722282735498ull);
  EXPECT_EQ(run_seed(1, 1), 4533873169916685415ull);
  EXPECT_EQ(run_seed(0, 0), 1517046713075839355ull);
}

TEST(RunSeed, DistinctNonNegativeInt64AndWellMixed) {
  std::set<std::uint64_t> seen;
  double ones = 0;
  constexpr int kRuns = 100'000;
  for (int i = 0; i < kRuns; ++i) {
    const std::uint64_t s = run_seed(7, static_cast<std::size_t>(i));
    EXPECT_LT(s, std::uint64_t{1} << 63);
    seen.insert(s);
    ones += std::popcount(s);
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(kRuns));
  // 63 fair bits per seed: mean 31.5, sd sqrt(63/4) per seed; 6 sd of the mean over kRuns
  // (an identity or linear map of the run index would be far off).
  const double mean = ones / kRuns;
  EXPECT_NEAR(mean, 31.5, 6 * std::sqrt(63.0 / 4) / std::sqrt(kRuns));
  EXPECT_NE(run_seed(7, 0), run_seed(8, 0));
}

TEST(RunFolderName, SixDigits) {
  EXPECT_EQ(run_folder_name(17), "run_000017");
  EXPECT_EQ(run_folder_name(999999), "run_999999");
}

TEST(LastCellSample, MeansOverTheLastSampledMcs) {
  const std::string text =
      "mcs,cell,kind,area_px,eccentricity\n"
      "0,1,light,10,0.5\n"
      "0,2,light,20,0.1\n"
      "10,1,\"odd, kind\",30,0.25\n"
      "10,2,dark,50,0.75\n";
  const LastCellSample s = last_cell_sample(text);
  ASSERT_TRUE(s.mcs);
  EXPECT_EQ(*s.mcs, 10);
  EXPECT_DOUBLE_EQ(*s.mean("area_px"), 40);
  EXPECT_DOUBLE_EQ(*s.mean("eccentricity"), 0.5);
  EXPECT_FALSE(s.mean("length_px"));
  EXPECT_TRUE(std::isnan(*s.mean("kind")));
}

TEST(LastCellSample, HeaderOnlyHasNoSample) {
  const LastCellSample s = last_cell_sample("mcs,cell,area_px\n");
  EXPECT_FALSE(s.mcs);
  EXPECT_FALSE(s.mean("area_px"));
  EXPECT_THROW(last_cell_sample("cell,area_px\n1,2\n"), std::runtime_error);
}

TEST(MeasureFields, SummaryScalarsAndCellMeans) {
  RunOutputs o;
  o.summary = nlohmann::json::parse(
      R"({"mcs": 5, "cells": 3, "acceptance_rate": 0.125, "final_energy_total": -2.5,
          "wall_time_s": 1.7, "copy_attempts_per_s": 1e8})");
  o.last_cells = last_cell_sample("mcs,area_px,perimeter_px,length_px,eccentricity\n5,1,2,3,0.5\n");
  const std::vector<std::string> columns = measure_columns();
  const std::vector<std::string> fields = measure_fields(o);
  ASSERT_EQ(columns.size(), fields.size());
  auto field = [&](const std::string& c) {
    const auto it = std::find(columns.begin(), columns.end(), c);
    EXPECT_NE(it, columns.end()) << c;
    return fields[static_cast<std::size_t>(it - columns.begin())];
  };
  EXPECT_EQ(field("mcs"), "5");
  EXPECT_EQ(field("cells"), "3");
  EXPECT_EQ(field("acceptance_rate"), "0.125");
  EXPECT_EQ(field("final_energy_total"), "-2.5");
  EXPECT_EQ(field("copies_accepted"), "");  // absent from this summary
  EXPECT_EQ(field("last_sampled_mcs"), "5");
  EXPECT_EQ(field("mean_area_px"), "1");
  EXPECT_EQ(field("mean_eccentricity"), "0.5");
  // Timing values are not measures: summary.csv must not depend on the machine's load.
  EXPECT_EQ(std::find(columns.begin(), columns.end(), "wall_time_s"), columns.end());
  EXPECT_EQ(std::find(columns.begin(), columns.end(), "copy_attempts_per_s"), columns.end());
}

TEST(RunTables, RunsAndSummaryCsv) {
  const SweepPlan plan({{"cpm.temperature", {"1", "2"}}}, 1);
  const std::vector<std::uint64_t> seeds{11, 22};
  std::vector<RunRecord> records(2);
  records[0] = {0, RunStatus::kDone, 1.23456, {"5", "0.5"}};
  records[1] = {1, RunStatus::kPending, std::nullopt, {}};
  EXPECT_EQ(runs_csv(plan, seeds, records),
            "run,cpm.temperature,replicate,seed,status,wall_time_s\n"
            "0,1,0,11,done,1.235\n"
            "1,2,0,22,pending,\n");
  const std::vector<std::string> columns{"mcs", "acceptance_rate"};
  EXPECT_EQ(summary_csv(plan, seeds, records, columns),
            "run,cpm.temperature,replicate,seed,mcs,acceptance_rate\n"
            "0,1,0,11,5,0.5\n");
}

TEST(RunTables, ValuesWithCommasAreQuoted) {
  const SweepPlan plan({{"init.0.center", {"[1,2]"}}}, 1);
  const std::vector<std::uint64_t> seeds{3};
  const std::vector<RunRecord> records{{0, RunStatus::kFailed, 0.5, {}}};
  EXPECT_EQ(runs_csv(plan, seeds, records),
            "run,init.0.center,replicate,seed,status,wall_time_s\n"
            "0,\"[1,2]\",0,3,failed,0.500\n");
}

TEST(RunRecordMessage, RoundTripsExactly) {
  const RunRecord r{42, RunStatus::kDone, 0.1 + 0.2, {"1", "", "nan", "a,b"}};
  const RunRecord back = record_from_message(record_to_message(r));
  EXPECT_EQ(back.run, r.run);
  EXPECT_EQ(back.status, r.status);
  EXPECT_EQ(back.wall_time_s, r.wall_time_s);
  EXPECT_EQ(back.measures, r.measures);
  const RunRecord pending =
      record_from_message(record_to_message({3, RunStatus::kPending, {}, {}}));
  EXPECT_FALSE(pending.wall_time_s);
  EXPECT_THROW(record_from_message("{"), std::runtime_error);
}

}  // namespace
}  // namespace cellmatrix
