// The libFuzzer target's properties (scenario_fuzz_check.hpp) on its seed corpus, on every
// input it ever found broken (fuzz/regressions: each one failed before its fix) and on the
// shipped scenarios, in the ordinary build and under the sanitizer build's `make asan`.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "../tests/cli_harness.hpp"
#include "scenario_fuzz_check.hpp"

namespace {

using cellmatrix::cli_harness::read_file;
namespace fs = std::filesystem;

const fs::path kSource = CELLMATRIX_SOURCE_DIR;
const std::string kInputs = (kSource / "fuzz" / "inputs").string();

std::vector<fs::path> files_under(const fs::path& folder, bool toml_only) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    if (toml_only && entry.path().extension() != ".toml") continue;
    if (entry.path().filename() == "README.md") continue;
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

void expect_all_hold(const std::vector<fs::path>& files) {
  for (const fs::path& file : files) {
    EXPECT_EQ(cellmatrix::fuzz::check_scenario_text(read_file(file), kInputs), "") << file.string();
  }
}

}  // namespace

TEST(FuzzCorpus, SeedsHold) {
  const std::vector<fs::path> seeds = files_under(kSource / "fuzz" / "corpus", true);
  ASSERT_GE(seeds.size(), 3u);
  expect_all_hold(seeds);
}

TEST(FuzzCorpus, ShippedScenariosHold) {
  const std::vector<fs::path> scenarios = files_under(kSource / "scenarios", true);
  ASSERT_GE(scenarios.size(), 15u);
  expect_all_hold(scenarios);
}

TEST(FuzzCorpus, FoundInputsStayFixed) {
  expect_all_hold(files_under(kSource / "fuzz" / "regressions", false));
}

// Refusals (a bad value, broken TOML, an unknown Nodal key) are what the check accepts.
TEST(FuzzCorpus, BadInputIsAWellFormedRefusal) {
  EXPECT_EQ(cellmatrix::fuzz::check_scenario_text("[lattice]\nwidth = -3\n", kInputs), "");
  EXPECT_EQ(cellmatrix::fuzz::check_scenario_text("[[[", kInputs), "");
  EXPECT_EQ(cellmatrix::fuzz::check_scenario_text("[nodal]\nbogus = 1\n", kInputs), "");
}
