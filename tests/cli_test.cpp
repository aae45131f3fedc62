// End-to-end tests of the `cellmatrix` command-line interface: they run the real binary (built
// beside this test, CELLMATRIX_BINARY_DIR "/cellmatrix") in a child process and check its exit
// status, its stderr and the run folder it writes.
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cellmatrix/scenario/section_registry.hpp"
#include "cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cellmatrix::cli_harness;  // NOLINT(google-build-using-namespace)

const fs::path kScenarioDir = fs::path(CELLMATRIX_SOURCE_DIR) / "scenarios";
const std::string kCellsHeader =
    "mcs,cell,kind,area_px,perimeter_px,centroid_x_px,centroid_y_px,length_px,eccentricity,"
    "orientation_deg,time_s";

std::string first_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

std::vector<fs::path> scenario_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(kScenarioDir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

nlohmann::json read_summary(const fs::path& run) {
  try {
    return nlohmann::json::parse(read_file(run / "summary.json"));
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << run / "summary.json"
                  << ": " << e.what();
    return nlohmann::json::object();
  }
}

// A small valid scenario; the bad-input tests replace one line of it (line numbers 1-based).
const std::vector<std::string> kBaseLines = {
    "[simulation]",                           // 1
    "seed = 1",                               // 2
    "mcs = 5",                                // 3
    "[lattice]",                              // 4
    "width = 40",                             // 5
    "height = 40",                            // 6
    "[cpm]",                                  // 7
    "temperature = 1.0",                      // 8
    "[[kinds]]",                              // 9
    "name = \"a\"",                           // 10
    "target_area = 20",                       // 11
    "[energy.adhesion]",                      // 12
    "J = { \"a:medium\" = 1, \"a:a\" = 2 }",  // 13
    "[energy.area]",                          // 14
    "type = \"area_relative\"",               // 15
    "lambda = 5",                             // 16
    "[[init]]",                               // 17
    "type = \"scatter\"",                     // 18
    "kind = \"a\"",                           // 19
    "count = 4",                              // 20
    "[output]",                               // 21
    "frame_every = 0",                        // 22
};

std::string base_with(int line, const std::string& replacement) {
  std::string text;
  for (std::size_t i = 0; i < kBaseLines.size(); ++i) {
    text += (static_cast<int>(i) + 1 == line ? replacement : kBaseLines[i]) + "\n";
  }
  return text;
}

std::string base_text() {
  return base_with(0, "");
}

// Expects the one-line failure every input error gives: exit status 2, exactly one stderr line
// starting with `prefix` (e.g. "error: FILE:LINE: ") and containing every piece of `needles`,
// nothing on stdout, and no run folder at `out` (when given).
void expect_input_error(const std::vector<std::string>& args, const fs::path& dir,
                        const std::string& prefix, const std::vector<std::string>& needles,
                        const fs::path& out = {}) {
  const Result r = run_cli(args, dir);
  SCOPED_TRACE(describe(args, r));
  EXPECT_EQ(r.status, 2);
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n') << "stderr must end with a newline";
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr must be one line";
  EXPECT_TRUE(r.err.starts_with(prefix)) << "expected prefix: " << prefix;
  EXPECT_TRUE(r.out.empty()) << "an input error must not write to stdout";
  for (const std::string& needle : needles) {
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected to contain: " << needle;
  }
  if (!out.empty()) {
    EXPECT_FALSE(fs::exists(out)) << "run folder created: " << out;
  }
}

// Writes `text` to DIR/bad.toml, runs it and expects an input error at `line` mentioning `key`.
void expect_file_error(const std::string& text, int line, const std::string& key,
                       const std::vector<std::string>& extra_needles = {}) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "bad.toml";
  write_file(file, text);
  const fs::path out = dir / "out";
  std::vector<std::string> needles = extra_needles;
  if (!key.empty()) needles.push_back(key);
  const std::string prefix = "error: " + file.string() + ":" + std::to_string(line) + ": ";
  {
    SCOPED_TRACE("run");
    expect_input_error({"run", file.string(), "--quiet", "--out", out.string()}, dir, prefix,
                       needles, out);
  }
  {
    SCOPED_TRACE("validate");
    expect_input_error({"validate", file.string()}, dir, prefix, needles);
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(CliBadInput, BaseScenarioIsValid) {
  // The bad-input cases below are one-line edits of this scenario; it must be fine as it is.
  const fs::path dir = test_dir();
  write_file(dir / "base.toml", base_text());
  const Result v = run_cli({"validate", (dir / "base.toml").string()}, dir);
  EXPECT_EQ(v.status, 0) << v.err;
  const Result r = run_cli(
      {"run", (dir / "base.toml").string(), "--quiet", "--out", (dir / "out").string()}, dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
}

TEST(CliBadInput, UnknownKeyWithSuggestion) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "typo.toml";
  write_file(file, base_with(8, "temprature = 1"));
  const fs::path out = dir / "out";
  const std::string expected = "error: " + file.string() +
                               ":8: unknown key 'cpm.temprature' (did you mean "
                               "'cpm.temperature'?)\n";
  const std::vector<std::string> args = {"run", file.string(), "--quiet", "--out", out.string()};
  const Result r = run_cli(args, dir);
  EXPECT_EQ(r.status, 2) << describe(args, r);
  EXPECT_EQ(r.err, expected);
  EXPECT_FALSE(fs::exists(out));

  const Result v = run_cli({"validate", file.string()}, dir);
  EXPECT_EQ(v.status, 2);
  EXPECT_EQ(v.err, expected);
}

TEST(CliBadInput, UnknownKeyInMinimalFile) {
  // The example of the error-message format: a file with nothing but the typo. The typo is the
  // problem to report, not the keys that the rest of the (absent) scenario lacks.
  const fs::path dir = test_dir();
  const fs::path file = dir / "typo.toml";
  write_file(file, "[cpm]\ntemprature = 1\n");
  const fs::path out = dir / "out";
  const std::vector<std::string> args = {"run", file.string(), "--quiet", "--out", out.string()};
  const Result r = run_cli(args, dir);
  EXPECT_EQ(r.status, 2) << describe(args, r);
  EXPECT_EQ(r.err, "error: " + file.string() +
                       ":2: unknown key 'cpm.temprature' (did you mean 'cpm.temperature'?)\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliBadInput, MissingRequiredKey) {
  // lattice.width has no default; the error names the file and the key.
  expect_file_error(base_with(5, ""), 4, "'lattice.width'", {"missing required key"});
}

TEST(CliBadInput, WrongType) {
  expect_file_error(base_with(8, "temperature = \"hot\""), 8, "cpm.temperature", {"string"});
}

TEST(CliBadInput, OutOfRange) {
  expect_file_error(base_with(8, "temperature = -1"), 8, "cpm.temperature", {"out of range"});
}

TEST(CliBadInput, OutOfRangeInteger) {
  expect_file_error(base_with(5, "width = 2"), 5, "lattice.width", {"out of range"});
}

TEST(CliBadInput, MalformedToml) {
  // A syntax error is reported at its own line; there is no key yet.
  expect_file_error(base_with(8, "temperature = = 1"), 8, "");
}

TEST(CliBadInput, MalformedTomlUnterminatedString) {
  expect_file_error(base_with(10, "name = \"a"), 10, "");
}

TEST(CliBadInput, MissingScenarioFile) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "no_such_scenario.toml";
  const fs::path out = dir / "out";
  expect_input_error({"run", file.string(), "--quiet", "--out", out.string()}, dir,
                     "error: " + file.string() + ": ", {"cannot open"}, out);
  expect_input_error({"validate", file.string()}, dir, "error: " + file.string() + ": ",
                     {"cannot open"});
}

TEST(CliBadInput, ScenarioIsADirectory) {
  const fs::path dir = test_dir();
  fs::create_directories(dir / "folder.toml");
  const fs::path out = dir / "out";
  expect_input_error({"run", (dir / "folder.toml").string(), "--quiet", "--out", out.string()}, dir,
                     "error: " + (dir / "folder.toml").string() + ": ", {"directory"}, out);
}

TEST(CliBadInput, UnknownSection) {
  expect_file_error(base_text() + "[outptu]\nframe_every = 1\n", 23, "outptu",
                    {"unknown section", "did you mean 'output'"});
}

TEST(CliBadInput, UnknownEnergyType) {
  expect_file_error(base_with(15, "type = \"area_relativ\""), 15, "'energy.area'",
                    {"unknown type 'area_relativ'", "did you mean 'area_relative'"});
}

TEST(CliBadInput, UnknownEnergyTypeFromTableName) {
  // Without `type`, the table name is the type; the error points at the table.
  expect_file_error(base_text() + "[energy.adhesoin]\nJ = { \"a:medium\" = 1 }\n", 23,
                    "energy.adhesoin", {"unknown type 'adhesoin'"});
}

TEST(CliBadInput, UnknownInitType) {
  expect_file_error(base_with(18, "type = \"scater\""), 18, "'init.0'",
                    {"unknown type 'scater'", "did you mean 'scatter'"});
}

TEST(CliBadInput, UnknownKindInInitialiser) {
  expect_file_error(base_with(19, "kind = \"b\""), 19, "init.0.kind", {"unknown cell kind 'b'"});
}

TEST(CliBadInput, UnknownKeyInInitialiser) {
  expect_file_error(base_with(20, "cuont = 4"), 20, "init.0.cuont",
                    {"did you mean 'init.0.count'"});
}

TEST(CliBadInput, SetUnknownKey) {
  const fs::path dir = test_dir();
  write_file(dir / "base.toml", base_text());
  const fs::path out = dir / "out";
  const std::vector<std::string> args = {
      "run",       (dir / "base.toml").string(), "--set", "cpm.temprature=2", "--quiet", "--out",
      out.string()};
  expect_input_error(args, dir, "error: --set: ", {"'cpm.temprature'", "'cpm.temperature'"}, out);
  const Result r = run_cli(args, dir);
  EXPECT_EQ(r.err,
            "error: --set: unknown key 'cpm.temprature' (did you mean 'cpm.temperature'?)\n");
}

TEST(CliBadInput, SetUnknownKeyOnDefaultScenario) {
  const fs::path dir = test_dir();
  const fs::path out = dir / "out";
  expect_input_error({"run", "--set", "cpm.temprature=2", "--quiet", "--out", out.string()}, dir,
                     "error: --set: ", {"cpm.temprature"}, out);
}

TEST(CliBadInput, SetWrongType) {
  const fs::path dir = test_dir();
  write_file(dir / "base.toml", base_text());
  const fs::path out = dir / "out";
  expect_input_error({"run", (dir / "base.toml").string(), "--set", "cpm.temperature=hot",
                      "--quiet", "--out", out.string()},
                     dir, "error: --set: ", {"cpm.temperature"}, out);
  expect_input_error({"run", (dir / "base.toml").string(), "--set", "lattice.width=40.5", "--quiet",
                      "--out", out.string()},
                     dir, "error: --set: ", {"lattice.width", "integer"}, out);
}

TEST(CliBadInput, SetErrorsAboutSectionsAndTypesHaveNoLine) {
  // A value given with --set has no line in any file: "error: --set: ...", never "--set:1:".
  const fs::path dir = test_dir();
  const fs::path out = dir / "out";
  const std::vector<std::string> args = {"run",     "--set", "cpmm.temperature=1",
                                         "--quiet", "--out", out.string()};
  const Result r = run_cli(args, dir);
  EXPECT_EQ(r.status, 2) << describe(args, r);
  EXPECT_EQ(r.err, "error: --set: unknown section 'cpmm' (did you mean 'cpm'?)\n");
  EXPECT_FALSE(fs::exists(out));
  for (const auto& [set, needle] : std::vector<std::pair<std::string, std::string>>{
           {"energy.area.type=nope", "unknown type 'nope' in 'energy.area'"},
           {"energy.area.type=3", "'energy.area.type' must be a string"},
           {"energy.area=3", "'energy.area' must be a table"},
           {"lattice=3", "'lattice' must be a table"},
           {"init=3", "'init' must be an array of tables"}}) {
    SCOPED_TRACE(set);
    expect_input_error({"run", "--set", set, "--quiet", "--out", out.string()}, dir,
                       "error: --set: ", {needle}, out);
  }
}

TEST(CliBadInput, SetMissingArrayElement) {
  const fs::path dir = test_dir();
  const fs::path out = dir / "out";
  expect_input_error({"run", "--set", "init.5.kind=x", "--quiet", "--out", out.string()}, dir,
                     "error: --set: ", {"no element 5 in 'init'"}, out);
}

TEST(CliBadInput, SetOutOfRange) {
  const fs::path dir = test_dir();
  const fs::path out = dir / "out";
  expect_input_error({"run", "--set", "cpm.temperature=-1", "--quiet", "--out", out.string()}, dir,
                     "error: --set: ", {"cpm.temperature", "out of range"}, out);
}

TEST(CliBadInput, SetWithoutEquals) {
  const fs::path dir = test_dir();
  const fs::path out = dir / "out";
  expect_input_error({"run", "--set", "cpm.temperature", "--quiet", "--out", out.string()}, dir,
                     "error: --set: ", {"KEY=VALUE"}, out);
}

TEST(CliBadInput, SetOnValidate) {
  const fs::path dir = test_dir();
  write_file(dir / "base.toml", base_text());
  expect_input_error({"validate", (dir / "base.toml").string(), "--set", "cpm.temprature=2"}, dir,
                     "error: --set: ", {"cpm.temprature"});
}

TEST(CliBadInput, DescribeUnknownType) {
  const fs::path dir = test_dir();
  expect_input_error({"describe", "nosuchtype"}, dir, "error: ", {"nosuchtype"});
}

// ---------------------------------------------------------------------------------------------
// Every shipped scenario

TEST(CliScenarios, ThereAreScenarios) {
  EXPECT_GE(scenario_files().size(), 2u) << kScenarioDir;
}

TEST(CliScenarios, EveryScenarioValidates) {
  const fs::path dir = test_dir();
  for (const fs::path& file : scenario_files()) {
    const Result r = run_cli({"validate", file.string()}, dir);
    EXPECT_EQ(r.status, 0) << describe({"validate", file.string()}, r);
    EXPECT_TRUE(r.err.empty()) << file << ": " << r.err;
    EXPECT_NE(r.out.find("ok"), std::string::npos) << file << ": " << r.out;
  }
}

// The time of an MCS a scenario implies without simulation.seconds_per_mcs: t_FA with focal
// adhesions, the longest field's steps·dt with fields, 0 without a physical time scale.
double implied_seconds_per_mcs(const toml::table& resolved) {
  if (const auto* adhesions = resolved["adhesions"].as_table()) {
    return (*adhesions)["fa_time"].value_or(-1.0);
  }
  double seconds = 0.0;
  if (const auto* fields = resolved["fields"].as_table()) {
    for (const auto& [name, field] : *fields) {
      const toml::table& f = *field.as_table();
      seconds =
          std::max(seconds, f["time_step"].value_or(-1.0) * f["steps_per_mcs"].value_or(-1.0));
    }
  }
  return seconds;
}

TEST(CliScenarios, EveryScenarioRunsThreeMcs) {
  const fs::path dir = test_dir();
  int index = 0;
  for (const fs::path& file : scenario_files()) {
    SCOPED_TRACE(file.string());
    // A Nodal scenario (ch. 5, a [nodal] table) has no Monte Carlo steps and refuses --mcs;
    // tests/nodal_cli_test.cpp runs it end to end.
    if (toml::parse_file(file.string()).contains("nodal")) continue;
    const fs::path run = dir / ("run" + std::to_string(index++) + "_" + file.stem().string());
    const std::vector<std::string> args = {"run",     file.string(), "--mcs",     "3",
                                           "--quiet", "--out",       run.string()};
    const Result r = run_cli(args, dir);
    ASSERT_EQ(r.status, 0) << describe(args, r);
    EXPECT_TRUE(r.err.empty()) << "--quiet run wrote to stderr: " << r.err;

    ASSERT_TRUE(fs::is_regular_file(run / "scenario.toml"));
    toml::table resolved;
    try {
      resolved = toml::parse_file((run / "scenario.toml").string());
    } catch (const toml::parse_error& e) {
      FAIL() << "resolved scenario.toml does not parse: " << e.description();
    }
    EXPECT_TRUE(resolved.contains("provenance"));

    ASSERT_TRUE(fs::is_regular_file(run / "summary.json"));
    const nlohmann::json summary = read_summary(run);
    for (const char* key :
         {"version", "git_hash", "seed", "mcs", "copy_attempts", "final_energy", "lattice"}) {
      EXPECT_TRUE(summary.contains(key)) << "summary.json lacks " << key;
    }
    if (summary.contains("version")) {
      EXPECT_TRUE(summary["version"].is_string());
    }
    if (summary.contains("git_hash")) {
      EXPECT_TRUE(summary["git_hash"].is_string());
    }
    if (summary.contains("seed")) {
      EXPECT_TRUE(summary["seed"].is_number_unsigned());
    }
    EXPECT_EQ(summary.value("mcs", -1), 3);
    const std::int64_t width = resolved["lattice"]["width"].value_or<std::int64_t>(-1);
    const std::int64_t height = resolved["lattice"]["height"].value_or<std::int64_t>(-1);
    ASSERT_GT(width, 0);
    ASSERT_GT(height, 0);
    if (summary.contains("lattice")) {
      EXPECT_EQ(summary["lattice"].value("width", -1), width);
      EXPECT_EQ(summary["lattice"].value("height", -1), height);
    }
    EXPECT_EQ(summary.value("copy_attempts", std::int64_t{-1}), 3 * width * height);
    if (summary.contains("final_energy")) {
      EXPECT_TRUE(summary["final_energy"].is_object());
    }

    ASSERT_TRUE(fs::is_regular_file(run / "cells.csv"));
    const std::string cells = read_file(run / "cells.csv");
    EXPECT_EQ(first_line(cells), kCellsHeader);
    // time_s of the last row (MCS 3): 3·simulation.seconds_per_mcs when given, else 3·t_FA
    // with focal adhesions, 3·steps·dt with fields, empty without a physical time scale.
    double seconds_per_mcs = resolved["simulation"]["seconds_per_mcs"].value_or(0.0);
    if (seconds_per_mcs <= 0) seconds_per_mcs = implied_seconds_per_mcs(resolved);
    const std::string last_row = cells.substr(cells.rfind('\n', cells.size() - 2) + 1);
    const std::string time = last_row.substr(last_row.rfind(',') + 1);
    if (seconds_per_mcs > 0) {
      EXPECT_DOUBLE_EQ(std::stod(time), 3 * seconds_per_mcs) << file;
    } else {
      EXPECT_EQ(time, "\n") << file;
    }

    const std::int64_t frame_every = resolved["output"]["frame_every"].value_or<std::int64_t>(-1);
    if (frame_every > 0) {
      EXPECT_TRUE(fs::is_regular_file(run / "frames" / "mcs_000000.png"));
      EXPECT_TRUE(fs::is_regular_file(run / "frames" / "mcs_000003.png"));
    }
    EXPECT_EQ(leftover_temp_files(run), std::vector<std::string>{});
  }
}

TEST(CliScenarios, FrameEveryOverrideForcesEveryFrame) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  const std::vector<std::string> args = {"run",
                                         "--mcs",
                                         "3",
                                         "--set",
                                         "lattice.width=50",
                                         "--set",
                                         "lattice.height=40",
                                         "--set",
                                         "output.frame_every=1",
                                         "--quiet",
                                         "--out",
                                         run.string()};
  const Result r = run_cli(args, dir);
  ASSERT_EQ(r.status, 0) << describe(args, r);
  for (const char* frame :
       {"mcs_000000.png", "mcs_000001.png", "mcs_000002.png", "mcs_000003.png"}) {
    EXPECT_TRUE(fs::is_regular_file(run / "frames" / frame)) << frame;
  }
  const nlohmann::json summary = read_summary(run);
  EXPECT_EQ(summary.value("copy_attempts", std::int64_t{-1}), 3 * 50 * 40);
  EXPECT_EQ(leftover_temp_files(run), std::vector<std::string>{});
}

TEST(CliScenarios, RunWithoutQuietReportsOutputs) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  const Result r = run_cli({"run", "--mcs", "2", "--set", "lattice.width=30", "--set",
                            "lattice.height=30", "--out", run.string()},
                           dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(run.string()), std::string::npos) << r.out;
}

// ---------------------------------------------------------------------------------------------
// Reproducibility

std::vector<std::string> small_default_run(const std::string& seed, const fs::path& out) {
  return {"run",
          "--mcs",
          "20",
          "--seed",
          seed,
          "--set",
          "lattice.width=80",
          "--set",
          "lattice.height=80",
          "--quiet",
          "--out",
          out.string()};
}

// The highest-numbered frame of a run folder.
fs::path last_frame(const fs::path& run) {
  fs::path last;
  for (const auto& entry : fs::directory_iterator(run / "frames")) {
    if (entry.path().extension() == ".png" && (last.empty() || entry.path() > last)) {
      last = entry.path();
    }
  }
  return last;
}

TEST(CliReproducibility, SameSeedGivesIdenticalOutputs) {
  const fs::path dir = test_dir();
  const fs::path a = dir / "a";
  const fs::path b = dir / "b";
  const fs::path c = dir / "c";
  for (const auto& [seed, out] : {std::pair{"5", a}, std::pair{"5", b}, std::pair{"6", c}}) {
    const Result r = run_cli(small_default_run(seed, out), dir);
    ASSERT_EQ(r.status, 0) << describe(small_default_run(seed, out), r);
  }
  const std::string cells_a = read_file(a / "cells.csv");
  EXPECT_GT(std::count(cells_a.begin(), cells_a.end(), '\n'), 2);
  EXPECT_EQ(cells_a, read_file(b / "cells.csv"));
  EXPECT_NE(cells_a, read_file(c / "cells.csv"));

  const fs::path frame = last_frame(a);
  ASSERT_FALSE(frame.empty());
  EXPECT_EQ(frame.filename(), "mcs_000020.png");
  ASSERT_TRUE(fs::exists(b / "frames" / frame.filename()));
  EXPECT_TRUE(read_file(frame) == read_file(b / "frames" / frame.filename()))
      << "final frames differ";

  EXPECT_EQ(read_summary(a).value("seed", 0), 5);
  EXPECT_EQ(read_summary(c).value("seed", 0), 6);
}

TEST(CliReproducibility, ResolvedScenarioRunsAndReproduces) {
  const fs::path dir = test_dir();
  const fs::path first = dir / "first";
  const std::vector<std::string> args = {"run",
                                         "--mcs",
                                         "6",
                                         "--seed",
                                         "7",
                                         "--set",
                                         "lattice.width=60",
                                         "--set",
                                         "lattice.height=60",
                                         "--set",
                                         "output.cells_every=2",
                                         "--quiet",
                                         "--out",
                                         first.string()};
  const Result r = run_cli(args, dir);
  ASSERT_EQ(r.status, 0) << describe(args, r);
  const fs::path resolved = first / "scenario.toml";
  ASSERT_TRUE(fs::is_regular_file(resolved));
  EXPECT_NE(read_file(resolved).find("[provenance]"), std::string::npos);

  // The resolved scenario (with its [provenance] table) is itself a valid scenario.
  const Result v = run_cli({"validate", resolved.string()}, dir);
  EXPECT_EQ(v.status, 0) << v.err;
  const fs::path short_run = dir / "short";
  const Result s = run_cli(
      {"run", resolved.string(), "--mcs", "2", "--quiet", "--out", short_run.string()}, dir);
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(read_summary(short_run).value("mcs", -1), 2);

  // It records seed and MCS: run as it is, it reproduces the first run byte for byte.
  const fs::path again = dir / "again";
  const Result g = run_cli({"run", resolved.string(), "--quiet", "--out", again.string()}, dir);
  ASSERT_EQ(g.status, 0) << g.err;
  EXPECT_EQ(read_summary(again).value("mcs", -1), 6);
  EXPECT_EQ(read_summary(again).value("seed", 0), 7);
  EXPECT_EQ(read_file(first / "cells.csv"), read_file(again / "cells.csv"));

  // And with seed and MCS given explicitly.
  const fs::path explicit_run = dir / "explicit";
  const Result e = run_cli({"run", resolved.string(), "--seed", "7", "--mcs", "6", "--quiet",
                            "--out", explicit_run.string()},
                           dir);
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_EQ(read_file(first / "cells.csv"), read_file(explicit_run / "cells.csv"));

  // The resolved scenario of the re-run is the same scenario (provenance aside).
  auto without_provenance = [](const fs::path& file) {
    toml::table t = toml::parse_file(file.string());
    t.erase("provenance");
    std::ostringstream text;
    text << t;
    return text.str();
  };
  EXPECT_EQ(without_provenance(resolved), without_provenance(again / "scenario.toml"));
}

// ---------------------------------------------------------------------------------------------
// Seed and MCS precedence

TEST(CliOptions, SetSimulationMcsIsUsed) {
  const fs::path dir = test_dir();
  write_file(dir / "base.toml", base_text());  // mcs = 5 in the file
  const fs::path run = dir / "run";
  const Result r = run_cli({"run", (dir / "base.toml").string(), "--set", "simulation.mcs=4",
                            "--quiet", "--out", run.string()},
                           dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_summary(run).value("mcs", -1), 4);
  EXPECT_EQ(read_summary(run).value("copy_attempts", std::int64_t{-1}), 4 * 40 * 40);
}

TEST(CliOptions, FileMcsIsUsedWithoutOptions) {
  const fs::path dir = test_dir();
  write_file(dir / "base.toml", base_text());
  const fs::path run = dir / "run";
  const Result r =
      run_cli({"run", (dir / "base.toml").string(), "--quiet", "--out", run.string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_summary(run).value("mcs", -1), 5);
  EXPECT_EQ(read_summary(run).value("seed", 0), 1);
}

TEST(CliOptions, McsOptionWinsOverFileAndSet) {
  const fs::path dir = test_dir();
  write_file(dir / "base.toml", base_text());
  const fs::path run = dir / "run";
  const Result r = run_cli(
      {"run", (dir / "base.toml").string(), "--mcs", "2", "--quiet", "--out", run.string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_summary(run).value("mcs", -1), 2);

  const fs::path run2 = dir / "run2";
  const Result r2 = run_cli({"run", (dir / "base.toml").string(), "--set", "simulation.mcs=4",
                             "--mcs", "3", "--quiet", "--out", run2.string()},
                            dir);
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_EQ(read_summary(run2).value("mcs", -1), 3);
}

TEST(CliOptions, SeedOptionWinsOverFileAndSet) {
  const fs::path dir = test_dir();
  write_file(dir / "base.toml", base_text());
  const fs::path run = dir / "run";
  const Result r = run_cli({"run", (dir / "base.toml").string(), "--set", "simulation.seed=11",
                            "--seed", "12", "--mcs", "1", "--quiet", "--out", run.string()},
                           dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_summary(run).value("seed", 0), 12);
}

TEST(CliOptions, NegativeMcsIsRejected) {
  const fs::path dir = test_dir();
  const fs::path out = dir / "out";
  const Result r = run_cli({"run", "--mcs", "-1", "--quiet", "--out", out.string()}, dir);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// ---------------------------------------------------------------------------------------------
// Chemical field outputs: frame_field, field_colour_map, field_scale_max, field_vti_every

// The base scenario with a secreted field 'signal' and line 22 ("frame_every = 0") replaced by
// `output_lines`.
std::string field_scenario(const std::string& output_lines) {
  return base_with(22, output_lines) +
         "[fields.signal]\n"
         "secretion = 0.01\n"
         "decay = 0.005\n"
         "steps_per_mcs = 2\n";
}

TEST(CliFieldOutputs, UnknownFrameFieldNamesTheKey) {
  expect_file_error(field_scenario("frame_field = \"signl\""), 22, "output.frame_field",
                    {"'signl'", "did you mean 'signal'"});
  expect_file_error(base_with(22, "frame_field = \"signal\""), 22, "output.frame_field",
                    {"'signal'", "no [fields.NAME]"});
}

TEST(CliFieldOutputs, UnknownFrameFieldWithSet) {
  const fs::path dir = test_dir();
  write_file(dir / "field.toml", field_scenario("frame_every = 0"));
  const fs::path out = dir / "out";
  expect_input_error({"run", (dir / "field.toml").string(), "--set", "output.frame_field=nope",
                      "--quiet", "--out", out.string()},
                     dir, "error: --set: ", {"output.frame_field", "'nope'"}, out);
}

TEST(CliFieldOutputs, BadColourMapAndScale) {
  expect_file_error(field_scenario("field_colour_map = \"rainbow\""), 22, "output.field_colour_map",
                    {"rainbow"});
  expect_file_error(field_scenario("field_scale_max = -1"), 22, "output.field_scale_max",
                    {"out of range"});
  expect_file_error(field_scenario("field_vti_every = -5"), 22, "output.field_vti_every",
                    {"out of range"});
}

TEST(CliFieldOutputs, FrameFieldAndFrameBackgroundAreExclusive) {
  expect_file_error(
      field_scenario("frame_field = \"signal\"\nframe_background = \"youngs_modulus\""), 22,
      "output.frame_field", {"frame_background"});
}

TEST(CliFieldOutputs, FramesAndVtiAreWrittenAndChangeNothing) {
  const fs::path dir = test_dir();
  const fs::path with_outputs = dir / "with.toml";
  const fs::path plain_frames = dir / "plain.toml";
  const fs::path without_outputs = dir / "without.toml";
  write_file(with_outputs, field_scenario("frame_every = 2\nframe_field = \"signal\"\n"
                                          "field_colour_map = \"colour\"\nfield_vti_every = 2\n"
                                          "vti_every = 5"));
  write_file(plain_frames, field_scenario("frame_every = 2\nvti_every = 5"));
  write_file(without_outputs, field_scenario("frame_every = 0\nvti_every = 5"));
  for (const fs::path& file : {with_outputs, plain_frames, without_outputs}) {
    const std::vector<std::string> args = {"run", file.string(), "--quiet", "--out",
                                           (dir / file.stem()).string()};
    const Result r = run_cli(args, dir);
    ASSERT_EQ(r.status, 0) << describe(args, r);
  }
  const fs::path run = dir / "with";
  for (const char* mcs : {"000000", "000002", "000004", "000005"}) {
    SCOPED_TRACE(mcs);
    EXPECT_TRUE(fs::is_regular_file(run / "frames" / ("mcs_" + std::string(mcs) + ".png")));
    const fs::path vti = run / "fields" / ("mcs_" + std::string(mcs) + ".vti");
    ASSERT_TRUE(fs::is_regular_file(vti));
    const std::string doc = read_file(vti);
    EXPECT_NE(doc.find("type=\"UInt32\" Name=\"cell_id\""), std::string::npos);
    EXPECT_NE(doc.find("type=\"Float64\" Name=\"signal\""), std::string::npos);
    EXPECT_NE(doc.find("WholeExtent=\"0 40 0 40 0 0\""), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(dir / "plain" / "fields"));
  const toml::table resolved = toml::parse_file((run / "scenario.toml").string());
  EXPECT_EQ(resolved["output"]["frame_field"].value_or(std::string()), "signal");
  EXPECT_EQ(resolved["output"]["field_colour_map"].value_or(std::string()), "colour");
  EXPECT_EQ(resolved["output"]["field_vti_every"].value_or(std::int64_t{0}), 2);
  // The field map is drawn: the frames differ from those of the same run without it...
  EXPECT_NE(read_file(run / "frames" / "mcs_000005.png"),
            read_file(dir / "plain" / "frames" / "mcs_000005.png"));
  // ...and observing changes nothing: same cells, same final lattice, bit for bit.
  for (const char* other : {"plain", "without"}) {
    SCOPED_TRACE(other);
    EXPECT_EQ(read_file(run / "cells.csv"), read_file(dir / other / "cells.csv"));
    EXPECT_EQ(read_file(run / "lattice" / "mcs_000005.vti"),
              read_file(dir / other / "lattice" / "mcs_000005.vti"));
  }
  EXPECT_EQ(leftover_temp_files(run), std::vector<std::string>{});
}

// ---------------------------------------------------------------------------------------------
// describe

TEST(CliDescribe, ListsEveryTypeWithUnits) {
  const fs::path dir = test_dir();
  const Result r = run_cli({"describe"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  // Every object is a block: its heading, then parameter lines, then a blank line.
  auto block_of = [&](const std::string& heading) -> std::string {
    const std::size_t at = r.out.find(heading + "\n");
    if (at == std::string::npos) return {};
    const std::size_t end = r.out.find("\n\n", at);
    return r.out.substr(at, end == std::string::npos ? std::string::npos : end - at);
  };
  for (const char* type :
       {"adhesion", "area_absolute", "area_relative", "compression", "cell_matrix_adhesion"}) {
    const std::string block = block_of("[energy.NAME] type = \"" + std::string(type) + "\"");
    EXPECT_FALSE(block.empty()) << "energy type " << type << " not listed";
    EXPECT_NE(block.find("unit: "), std::string::npos) << type << ":\n" << block;
  }
  for (const char* type : {"disc", "pair", "scatter", "eden_disc", "image"}) {
    const std::string block = block_of("[[init]] type = \"" + std::string(type) + "\"");
    EXPECT_FALSE(block.empty()) << "init type " << type << " not listed";
    EXPECT_NE(block.find("unit: "), std::string::npos) << type << ":\n" << block;
  }
  for (const char* section : {"[simulation]", "[lattice]", "[cpm]", "[output]"}) {
    const std::string block = block_of(section);
    EXPECT_FALSE(block.empty()) << "section " << section << " not listed";
    EXPECT_NE(block.find("unit: "), std::string::npos) << section;
  }
  EXPECT_NE(r.out.find("temperature"), std::string::npos);
  // Every section of the registry, in its file syntax, and every type of a typed one.
  using cellmatrix::SectionShape;
  using cellmatrix::SectionTyping;
  for (const cellmatrix::SectionEntry& section : cellmatrix::section_registry()) {
    const std::string heading = section.shape == SectionShape::kArray ? "[[" + section.name + "]]"
                                : section.shape == SectionShape::kNamedTables
                                    ? "[" + section.name + ".NAME]"
                                    : "[" + section.name + "]";
    if (section.typing == SectionTyping::kUntyped) {
      EXPECT_NE(("\n" + r.out).find("\n" + heading), std::string::npos) << heading;
      continue;
    }
    for (const cellmatrix::ObjectSpec* spec : section.specs()) {
      const std::string typed = heading + " type = \"" + spec->type + "\"\n";
      EXPECT_NE(r.out.find(typed), std::string::npos) << typed;
    }
  }
}

// The sections outside the hand list of earlier versions, the measures, and the columns: the
// unit column is padded by characters, so "µm" lines up with "-" and "Pa".
TEST(CliDescribe, ListsAdhesionsFieldsAndMeasuresInAlignedColumns) {
  const fs::path dir = test_dir();
  const Result r = run_cli({"describe"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* heading : {"[adhesions] (focal adhesions, ch. 4)\n",
                              "[fields.NAME] (one table per chemical field, ch. 6)\n",
                              "measures (output.metrics, cellmatrix analyze --measures)\n"}) {
    EXPECT_NE(r.out.find(heading), std::string::npos) << heading;
  }
  EXPECT_NE(r.out.find("    branch_length_thesis "), std::string::npos);
  EXPECT_NE(r.out.find("motor_velocity"), std::string::npos);
  auto characters = [](const std::string& text) {
    std::size_t n = 0;
    for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0u) != 0x80u;
    return n;
  };
  // Within each table (a heading, then its parameter lines) the unit, bounds and default
  // columns start at the same character on every line, whatever the lengths of the keys,
  // types and units (µm counts one character).
  std::size_t tables_checked = 0;
  std::size_t lines_checked = 0;
  std::vector<std::size_t> table_columns;
  for (const std::string& line : lines_of(r.out)) {
    if (!line.starts_with(" ")) {
      table_columns.clear();
      continue;
    }
    const std::size_t unit = line.find("  unit: ");
    const std::size_t bounds = line.find("  bounds: ");
    const std::size_t fallback = line.find("  default: ");
    if (unit == std::string::npos || bounds == std::string::npos || fallback == std::string::npos) {
      continue;
    }
    const std::vector<std::size_t> columns = {characters(line.substr(0, unit)),
                                              characters(line.substr(0, bounds)),
                                              characters(line.substr(0, fallback))};
    if (table_columns.empty()) {
      table_columns = columns;
      ++tables_checked;
    }
    EXPECT_EQ(columns, table_columns) << line;
    ++lines_checked;
  }
  EXPECT_GT(tables_checked, 30u);
  EXPECT_GT(lines_checked, 150u);
  EXPECT_NE(r.out.find("      one of: uniform | gradient | file\n"), std::string::npos);
  EXPECT_NE(r.out.find("solvers (substrate.solver)\n"), std::string::npos);
  EXPECT_NE(r.out.find("    multigrid   reads: tolerance, max_iterations\n"), std::string::npos);
  const Result one = run_cli({"describe", "fields"}, dir);
  EXPECT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("[fields.NAME]"), std::string::npos);
}

// Every command's --help ends with examples; a mistyped command gets the nearest one.
TEST(CliHelp, EveryCommandShowsExamplesAndTyposAreCaught) {
  const fs::path dir = test_dir();
  for (const char* command :
       {"run", "sweep", "analyze", "movie", "report", "validate", "describe"}) {
    const Result r = run_cli({command, "--help"}, dir);
    EXPECT_EQ(r.status, 0) << command << ": " << r.err;
    EXPECT_NE(r.out.find("Example"), std::string::npos) << command << ":\n" << r.out;
  }
  const Result typo = run_cli({"sweeep"}, dir);
  EXPECT_EQ(typo.status, 2);
  EXPECT_NE(typo.err.find("unknown command 'sweeep' (did you mean 'sweep'?)"), std::string::npos)
      << typo.err;
  const Result negative = run_cli({"run", "--mcs", "-5"}, dir);
  EXPECT_EQ(negative.status, 2);
  EXPECT_NE(negative.err.find("--mcs: must be a whole number in [0, 2147483647], not '-5'"),
            std::string::npos)
      << negative.err;
}

TEST(CliDescribe, UnknownTypeSuggestsTheNearestOne) {
  const fs::path dir = test_dir();
  const Result r = run_cli({"describe", "adhesons"}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("error: unknown type 'adhesons' (did you mean 'adhesions'?)"),
            std::string::npos)
      << r.err;
}

TEST(CliDescribe, OneType) {
  const fs::path dir = test_dir();
  const Result r = run_cli({"describe", "scatter"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("[[init]] type = \"scatter\""), std::string::npos);
  EXPECT_EQ(r.out.find("adhesion"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("density"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// [[outputs]] tables (the output registry)

// Runs `text` from DIR/NAME.toml into DIR/NAME and returns the run folder.
fs::path run_text(const fs::path& dir, const std::string& name, const std::string& text) {
  write_file(dir / (name + ".toml"), text);
  const fs::path out = dir / name;
  const Result r =
      run_cli({"run", (dir / (name + ".toml")).string(), "--quiet", "--out", out.string()}, dir);
  EXPECT_EQ(r.status, 0) << describe({"run"}, r);
  return out;
}

std::vector<std::string> files_under(const fs::path& folder) {
  std::vector<std::string> names;
  if (!fs::exists(folder)) return names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// An [[outputs]] table writes exactly what the [output] shorthand writes for the same settings.
TEST(CliOutputs, TablesWriteWhatTheShorthandWrites) {
  const fs::path dir = test_dir();
  const fs::path shorthand = run_text(
      dir, "shorthand", base_with(22, "frame_every = 2\nvti_every = 3\npixels_per_site = 2"));
  const fs::path tables = run_text(dir, "tables",
                                   base_text() +
                                       "[[outputs]]\ntype = \"frames\"\nevery = 2\n"
                                       "pixels_per_site = 2\n"
                                       "[[outputs]]\ntype = \"lattice_vti\"\nevery = 3\n");
  for (const char* folder : {"frames", "lattice"}) {
    const std::vector<std::string> names = files_under(shorthand / folder);
    EXPECT_EQ(names, files_under(tables / folder)) << folder;
    for (const std::string& name : names) {
      EXPECT_EQ(read_file(shorthand / folder / name), read_file(tables / folder / name))
          << folder << "/" << name;
    }
  }
  EXPECT_EQ(files_under(tables / "frames"),
            (std::vector<std::string>{"mcs_000000.png", "mcs_000002.png", "mcs_000004.png",
                                      "mcs_000005.png"}));
  EXPECT_EQ(read_file(shorthand / "cells.csv"), read_file(tables / "cells.csv"));
  // The resolved scenario keeps the tables.
  EXPECT_NE(read_file(tables / "scenario.toml").find("[[outputs]]"), std::string::npos);
}

// A table replaces the shorthand's output of its type: cells every 2 MCS, not every 10.
TEST(CliOutputs, ATableReplacesTheShorthandOfItsType) {
  const fs::path dir = test_dir();
  const fs::path run =
      run_text(dir, "cells", base_text() + "[[outputs]]\ntype = \"cells\"\nevery = 2\n");
  std::set<std::string> sampled;
  for (const std::string& line : lines_of(read_file(run / "cells.csv"))) {
    if (!line.empty() && line != kCellsHeader) sampled.insert(fields_of(line)[0]);
  }
  EXPECT_EQ(sampled, (std::set<std::string>{"0", "2", "4", "5"}));
}

TEST(CliOutputs, DescribeListsEveryOutputType) {
  const fs::path dir = test_dir();
  const Result r = run_cli({"describe", "outputs"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* type :
       {"cells", "adhesions", "metrics", "frames", "lattice_vti", "substrate_vti", "field_vti"}) {
    EXPECT_NE(r.out.find(std::string("[[outputs]] type = \"") + type + "\""), std::string::npos)
        << type;
  }
}

TEST(CliOutputs, BadTablesAreInputErrors) {
  const std::string base = base_text();  // 22 lines; the table starts on line 23
  expect_file_error(base + "[[outputs]]\ntype = \"frame\"\nevery = 2\n", 24, "'outputs.0'",
                    {"unknown type 'frame'", "did you mean 'frames'?"});
  expect_file_error(base + "[[outputs]]\ntype = \"frames\"\nevry = 2\n", 25, "outputs.0.evry",
                    {"did you mean 'outputs.0.every'?"});
  expect_file_error(base + "[[outputs]]\ntype = \"frames\"\n", 23, "outputs.0.every",
                    {"missing required key"});
  expect_file_error(base + "[[outputs]]\ntype = \"substrate_vti\"\nevery = 2\n", 24,
                    "outputs.0.type", {"needs [substrate]"});
  expect_file_error(base + "[[outputs]]\ntype = \"frames\"\nevery = 2\nframe_field = \"nothing\"\n",
                    26, "outputs.0.frame_field", {"unknown chemical field 'nothing'"});
  expect_file_error(
      base + "[[outputs]]\ntype = \"cells\"\nevery = 2\n[[outputs]]\ntype = \"cells\"\nevery = 3\n",
      27, "outputs.1.type", {"a second output of type 'cells'"});
}

}  // namespace
