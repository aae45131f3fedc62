// Nodal scenarios (thesis ch. 5) end to end: the [nodal] section's spec against the library's
// table 5.1 defaults, and the real `cellmatrix` binary (CELLMATRIX_BINARY_DIR "/cellmatrix")
// run in a child process: run-folder tables and their headers, the §5.5.2 behaviour (no signal
// without FurinA, farther with more), bit-identical reruns from the resolved scenario.toml, and
// bad input (exit 2, FILE:LINE and key, no run folder) and failed runs (no half-written file).
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cellmatrix/scenario/nodal_section.hpp"
#include "cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cellmatrix::cli_harness;  // NOLINT(google-build-using-namespace)

const std::string kScenario = CELLMATRIX_SOURCE_DIR "/scenarios/ch5/nodal.toml";

// Data rows (header dropped) of a CSV file, split into fields.
std::vector<std::vector<std::string>> rows_of(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  const std::vector<std::string> lines = lines_of(read_file(path));
  for (std::size_t i = 1; i < lines.size(); ++i) rows.push_back(fields_of(lines[i]));
  return rows;
}

// `cellmatrix run SCENARIO --quiet --out RUN [extra...]`, which must succeed.
void run_ok(const std::string& scenario, const fs::path& run, const fs::path& dir,
            const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"run", scenario, "--quiet", "--out", run.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const Result r = run_cli(args, dir);
  ASSERT_EQ(r.status, 0) << describe(args, r);
  EXPECT_TRUE(r.err.empty()) << "--quiet run wrote to stderr: " << r.err;
}

// x_signal at `time_min` from signal.csv ("" when no node is above the threshold).
std::string x_signal_at(const fs::path& run, const std::string& time_min) {
  for (const auto& row : rows_of(run / "signal.csv")) {
    if (row.at(0) == time_min) return row.at(1);
  }
  ADD_FAILURE() << "no row for t = " << time_min << " min in " << run / "signal.csv";
  return "";
}

// ---------------------------------------------------------------------------------------------
// The [nodal] section

TEST(NodalSection, SpecDefaultsAreTheLibraryTable51Values) {
  const cellmatrix::NodalScenario s =
      cellmatrix::load_nodal_scenario_table(toml::parse("[nodal]\n"), "empty.toml");
  const cellmatrix::nodal::NodalParameters expected;
  const cellmatrix::nodal::NodalParameters& p = s.parameters;
  EXPECT_EQ(p.length_um, expected.length_um);
  EXPECT_EQ(p.dx_um, expected.dx_um);
  EXPECT_EQ(p.dt_s, expected.dt_s);
  EXPECT_EQ(p.t_end_s, expected.t_end_s);
  EXPECT_EQ(p.diffusion_um2_per_s, expected.diffusion_um2_per_s);
  EXPECT_EQ(p.eps_e_per_s, expected.eps_e_per_s);
  EXPECT_EQ(p.eps_i_per_s, expected.eps_i_per_s);
  EXPECT_EQ(p.eps_i_m_per_s, expected.eps_i_m_per_s);
  EXPECT_EQ(p.c_per_s, expected.c_per_s);
  EXPECT_EQ(p.s_per_s, expected.s_per_s);
  EXPECT_EQ(p.k_l_per_mol_s, expected.k_l_per_mol_s);
  EXPECT_EQ(p.furin_mol_per_l, expected.furin_mol_per_l);
  EXPECT_EQ(p.h_e_mol_per_l, expected.h_e_mol_per_l);
  EXPECT_EQ(p.m_e_mol_per_l, expected.m_e_mol_per_l);
  EXPECT_EQ(p.influx_mol_per_m2_s, expected.influx_mol_per_m2_s);
  EXPECT_EQ(p.threshold_mol_per_l, expected.threshold_mol_per_l);
  EXPECT_EQ(s.production, cellmatrix::nodal::Production::kMichaelisMenten);
  EXPECT_EQ(s.steps, 1440u);        // 360 min / 15 s
  EXPECT_EQ(s.record_every, 120u);  // 30 min / 15 s
}

TEST(NodalSection, ShippedScenarioIsTable51WithTheCalibratedInflux) {
  const cellmatrix::NodalScenario s = cellmatrix::load_nodal_scenario(kScenario);
  cellmatrix::nodal::NodalParameters expected;
  expected.influx_mol_per_m2_s = cellmatrix::nodal::kCalibratedInfluxMolPerM2S;
  EXPECT_EQ(s.parameters.influx_mol_per_m2_s, expected.influx_mol_per_m2_s);
  EXPECT_EQ(s.parameters.furin_mol_per_l, expected.furin_mol_per_l);
  EXPECT_EQ(s.parameters.c_per_s, expected.c_per_s);
  EXPECT_EQ(s.parameters.eps_i_per_s, expected.eps_i_per_s);
  EXPECT_EQ(s.parameters.k_l_per_mol_s, expected.k_l_per_mol_s);
  EXPECT_EQ(s.parameters.t_end_s, expected.t_end_s);
}

// ---------------------------------------------------------------------------------------------
// Run folder

TEST(NodalCli, RunFolderTablesHaveExactHeadersAndEveryRow) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  run_ok(kScenario, run, dir);
  EXPECT_EQ(lines_of(read_file(run / "signal.csv")).at(0), "time_min,x_signal_um");
  EXPECT_EQ(lines_of(read_file(run / "profiles.csv")).at(0), "time_min,x_um,S_i,S_i_mature,S_e");
  EXPECT_EQ(lines_of(read_file(run / "t_signal.csv")).at(0), "x_um,t_signal_min");

  const auto signal = rows_of(run / "signal.csv");
  ASSERT_EQ(signal.size(), 1441u);  // t = 0 and 1440 steps of 15 s
  EXPECT_EQ(signal.front().at(0), "0");
  EXPECT_EQ(signal[1].at(0), "0.25");
  EXPECT_EQ(signal.back().at(0), "360");

  // Every 30 min from 0 to 360: 13 profiles of 1001 nodes; the first is the zero initial state
  // (eq. 5.6-5.8).
  const auto profiles = rows_of(run / "profiles.csv");
  ASSERT_EQ(profiles.size(), 13u * 1001u);
  for (std::size_t k = 0; k < 13; ++k) {
    EXPECT_EQ(profiles[k * 1001].at(0), std::to_string(30 * k)) << "profile " << k;
    EXPECT_EQ(profiles[k * 1001].at(1), "0");
    EXPECT_EQ(profiles[k * 1001 + 1000].at(1), "1000");
  }
  for (std::size_t j = 0; j < 1001; ++j) {
    ASSERT_EQ(profiles[j].size(), 5u);
    EXPECT_EQ(profiles[j][2] + profiles[j][3] + profiles[j][4], "000") << "node " << j;
  }
  EXPECT_EQ(rows_of(run / "t_signal.csv").size(), 1001u);

  const nlohmann::json summary = nlohmann::json::parse(read_file(run / "summary.json"));
  for (const char* key :
       {"parameters", "wall_time_s", "newton_iterations_max", "max_relative_residual",
        "time_to_reach_length_min", "x_signal_end_um", "linearised", "version", "git_hash"}) {
    EXPECT_TRUE(summary.contains(key)) << "summary.json lacks " << key;
  }
  EXPECT_EQ(summary["parameters"].value("furin", -1.0), 1e-6);
  EXPECT_GE(summary.value("newton_iterations_max", 0), 1);
  EXPECT_LT(summary.value("max_relative_residual", 1.0), 1e-10);
  // §5.5.2 at F = 1e-6 with the calibrated influx: 1000 µm is reached between 180 and 360 min.
  ASSERT_TRUE(summary["time_to_reach_length_min"].is_number());
  EXPECT_GT(summary["time_to_reach_length_min"].get<double>(), 180.0);
  EXPECT_LT(summary["time_to_reach_length_min"].get<double>(), 360.0);
  // Table 5.1's c makes α > 0: the linearised model has no steady state, so no N_e.
  EXPECT_GT(summary["linearised"].value("alpha_per_s", -1.0), 0.0);
  EXPECT_TRUE(summary["linearised"]["n_e_steady_mol_per_l_um"].is_null());

  const toml::table resolved = toml::parse(read_file(run / "scenario.toml"));
  EXPECT_TRUE(resolved["provenance"]["version"].is_string());
  EXPECT_TRUE(resolved["provenance"]["git_hash"].is_string());
  EXPECT_EQ(resolved["provenance"]["scenario_file"].value_or(std::string()), kScenario);
  EXPECT_EQ(leftover_temp_files(run), std::vector<std::string>{});
}

TEST(NodalCli, LinearisedModelWithFig53RatesReportsNeEqualToMinusPOverAlpha) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  run_ok(kScenario, run, dir,
         {"--set", "nodal.production=linearised", "--set", "nodal.c_per_s=90e-6", "--set",
          "nodal.t_end_min=15"});
  const nlohmann::json summary = nlohmann::json::parse(read_file(run / "summary.json"));
  const double alpha = summary["linearised"].value("alpha_per_s", 0.0);
  ASSERT_LT(alpha, 0.0);  // c < ε_e (text after eq. 5.39)
  const double influx = cellmatrix::nodal::kCalibratedInfluxMolPerM2S * 1e3;  // mol/L·µm/s
  EXPECT_DOUBLE_EQ(summary["linearised"].value("n_e_steady_mol_per_l_um", 0.0), -influx / alpha);
}

TEST(NodalCli, WithoutFurinNoNodeEverSignals) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  run_ok(kScenario, run, dir, {"--set", "nodal.furin=0"});
  const auto signal = rows_of(run / "signal.csv");
  ASSERT_EQ(signal.size(), 1441u);
  for (const auto& row : signal) {
    ASSERT_EQ(row.size(), 2u);
    EXPECT_EQ(row[1], "") << "signal at t = " << row[0] << " min without FurinA";
  }
  for (const auto& row : rows_of(run / "t_signal.csv")) {
    ASSERT_EQ(row.size(), 2u);
    EXPECT_EQ(row[1], "") << "x = " << row[0] << " um reached without FurinA";
  }
  const nlohmann::json summary = nlohmann::json::parse(read_file(run / "summary.json"));
  EXPECT_TRUE(summary["x_signal_end_um"].is_null());
  EXPECT_TRUE(summary["time_to_reach_length_min"].is_null());
}

TEST(NodalCli, MoreFurinSignalsFarther) {
  // Fig. 5.2E. On the table's 1000 µm both levels have crossed the domain by 360 min, so the
  // comparison at 360 min runs on 3000 µm (where neither front has arrived).
  const fs::path dir = test_dir();
  for (const std::string length : {"1000", "3000"}) {
    const fs::path low = dir / ("low_" + length);
    const fs::path high = dir / ("high_" + length);
    const std::vector<std::string> common = {"--set", "nodal.length_um=" + length, "--set",
                                             "nodal.profile_every_min=0"};
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--set", "nodal.furin=0.5e-6"});
    run_ok(kScenario, low, dir, args);
    args = common;
    args.insert(args.end(), {"--set", "nodal.furin=1e-6"});
    run_ok(kScenario, high, dir, args);
    for (const std::string time : {"180", "360"}) {
      const std::string x_low = x_signal_at(low, time);
      const std::string x_high = x_signal_at(high, time);
      ASSERT_FALSE(x_low.empty()) << "L = " << length << ", t = " << time;
      ASSERT_FALSE(x_high.empty()) << "L = " << length << ", t = " << time;
      if (length == "1000" && time == "360") {
        EXPECT_EQ(x_low, "1000");  // both fronts at the end of the domain
        EXPECT_EQ(x_high, "1000");
      } else {
        EXPECT_GT(std::stod(x_high), std::stod(x_low)) << "L = " << length << ", t = " << time;
      }
    }
  }
}

TEST(NodalCli, RerunOfTheResolvedScenarioIsByteIdentical) {
  const fs::path dir = test_dir();
  const fs::path first = dir / "first";
  const fs::path second = dir / "second";
  run_ok(kScenario, first, dir,
         {"--set", "nodal.furin=2e-6", "--set", "nodal.t_end_min=120", "--set",
          "nodal.profile_every_min=15"});
  run_ok((first / "scenario.toml").string(), second, dir);
  for (const char* table : {"signal.csv", "profiles.csv", "t_signal.csv"}) {
    const std::string a = read_file(first / table);
    EXPECT_FALSE(a.empty()) << table;
    EXPECT_TRUE(a == read_file(second / table)) << table << " differs on the rerun";
  }
  const toml::table a = toml::parse(read_file(first / "scenario.toml"));
  const toml::table b = toml::parse(read_file(second / "scenario.toml"));
  EXPECT_TRUE(*a["nodal"].as_table() == *b["nodal"].as_table());
  EXPECT_EQ(b["nodal"]["furin"].value_or(0.0), 2e-6);
}

// ---------------------------------------------------------------------------------------------
// validate, describe

TEST(NodalCli, ValidateAndDescribe) {
  const fs::path dir = test_dir();
  Result r = run_cli({"validate", kScenario}, dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("ok"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;

  r = run_cli({"validate", kScenario, "--set", "nodal.furin=1e-5"}, dir);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find("'nodal.furin'"), std::string::npos) << r.err;

  r = run_cli({"describe", "nodal"}, dir);
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* key : {"furin", "influx_mol_per_m2_s", "production", "t_end_min",
                          "profile_every_min", "threshold_mol_per_l", "mol/L"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " missing from\n" << r.out;
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input: exit 2, one line naming the file, the line and the key, and no run folder

struct BadInput {
  std::string line;      // replaces line 3 of the scenario below
  std::string expected;  // in stderr after "FILE:3: "
};

TEST(NodalCli, BadKeysAndValuesInTheFileNameFileLineAndKey) {
  const std::vector<BadInput> cases = {
      {"furni = 2e-6", "unknown key 'nodal.furni' (did you mean 'nodal.furin'?)"},
      {"furin = \"high\"", "'nodal.furin' must be a real number"},
      {"furin = 6e-6", "'nodal.furin' = 6e-06 is out of range [0, 5e-06]"},
      {"production = \"linear\"", "'nodal.production' must be one of"},
      {"dx_um = 3.0", "'nodal.length_um' / 'nodal.dx_um'"},
      {"profile_every_min = 0.1", "'nodal.profile_every_min' = 0.1 min"},
  };
  const fs::path dir = test_dir();
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.line);
    const fs::path file = dir / "bad.toml";
    write_file(file, "# a Nodal scenario\n[nodal]\n" + c.line + "\n");
    const fs::path run = dir / "run";
    const std::vector<std::string> args = {"run", file.string(), "--quiet", "--out", run.string()};
    const Result r = run_cli(args, dir);
    EXPECT_EQ(r.status, 2) << describe(args, r);
    EXPECT_NE(r.err.find("error: " + file.string() + ":3: " + c.expected), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(run)) << "bad input created the run folder";
  }
}

TEST(NodalCli, UnknownSectionInANodalScenarioIsRefused) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "mixed.toml";
  write_file(file, "[nodal]\nfurin = 1e-6\n[lattice]\nwidth = 10\n");
  const Result r = run_cli({"validate", file.string()}, dir);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find(file.string() + ":3: unknown section 'lattice' in a Nodal scenario"),
            std::string::npos)
      << r.err;
}

TEST(NodalCli, NegativeFurinOverrideExitsTwo) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  const std::vector<std::string> args = {"run",   kScenario,    "--set",  "nodal.furin=-1",
                                         "--out", run.string(), "--quiet"};
  const Result r = run_cli(args, dir);
  EXPECT_EQ(r.status, 2) << describe(args, r);
  EXPECT_NE(r.err.find("error: --set: 'nodal.furin' = -1 is out of range"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(run));
}

TEST(NodalCli, McsAndSeedAreRefused) {
  const fs::path dir = test_dir();
  for (const std::vector<std::string>& option :
       {std::vector<std::string>{"--mcs", "3"}, std::vector<std::string>{"--seed", "7"}}) {
    const fs::path run = dir / "run";
    std::vector<std::string> args = {"run", kScenario, "--quiet", "--out", run.string()};
    args.insert(args.end(), option.begin(), option.end());
    const Result r = run_cli(args, dir);
    EXPECT_EQ(r.status, 2) << describe(args, r);
    EXPECT_NE(r.err.find(option[0] + " does not apply to a Nodal scenario"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(run));
  }
}

// ---------------------------------------------------------------------------------------------
// A run that fails while writing leaves only complete files, no temporary ones, no summary

TEST(NodalCli, FailedRunLeavesNoHalfWrittenFiles) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  // A non-empty folder where profiles.csv should go: its rename fails after the rows are written.
  // The summary.json of an earlier run into the same folder must not survive the failure.
  fs::create_directories(run / "profiles.csv");
  write_file(run / "summary.json", "{}\n");
  write_file(run / "profiles.csv" / "keep.txt", "in the way\n");
  const std::vector<std::string> args = {"run", kScenario, "--quiet", "--out", run.string()};
  const Result r = run_cli(args, dir);
  EXPECT_EQ(r.status, 1) << describe(args, r);
  EXPECT_NE(r.err.find("profiles.csv"), std::string::npos) << r.err;
  EXPECT_EQ(leftover_temp_files(run), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(run / "summary.json")) << "a failed run must not look complete";
  EXPECT_TRUE(fs::is_directory(run / "profiles.csv"));
  // What is there under a final name is complete.
  if (fs::exists(run / "signal.csv")) {
    EXPECT_EQ(rows_of(run / "signal.csv").size(), 1441u);
  }
  if (fs::exists(run / "t_signal.csv")) {
    EXPECT_EQ(rows_of(run / "t_signal.csv").size(), 1001u);
  }
  if (fs::exists(run / "scenario.toml")) {
    EXPECT_NO_THROW(toml::parse(read_file(run / "scenario.toml")));
  }

  // A run folder that cannot be created: nothing is written anywhere.
  const fs::path blocked = dir / "blocked";
  write_file(blocked, "a file, not a folder\n");
  const Result r2 =
      run_cli({"run", kScenario, "--quiet", "--out", (blocked / "run").string()}, dir);
  EXPECT_EQ(r2.status, 1) << r2.err;
  EXPECT_EQ(read_file(blocked), "a file, not a folder\n");
}

}  // namespace
