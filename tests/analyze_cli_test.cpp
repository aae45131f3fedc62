// End-to-end tests of metrics.csv (output.metrics_every, output.metrics) and of
// `cellmatrix analyze RUN_DIR`: they run the real binary (CELLMATRIX_BINARY_DIR "/cellmatrix") in
// a child process on a shrunk cell-sorting scenario and check the run folder it writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cellmatrix::cli_harness;  // NOLINT(google-build-using-namespace)

const fs::path kCellSorting = fs::path(CELLMATRIX_SOURCE_DIR) / "scenarios/cpm/cell_sorting.toml";

// The cell-sorting scenario shrunk to 30 cells on 60 × 60 for 40 MCS, with every table every
// 5 MCS (metrics.csv, cells.csv and the lattice VTI at the same cadence) and no frames.
std::vector<std::string> small_run(const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"run",
                                kCellSorting.string(),
                                "--quiet",
                                "--mcs",
                                "40",
                                "--out",
                                out.string(),
                                "--set",
                                "lattice.width=60",
                                "--set",
                                "lattice.height=60",
                                "--set",
                                "init.0.count=30",
                                "--set",
                                "output.frame_every=0",
                                "--set",
                                "output.cells_every=5",
                                "--set",
                                "output.vti_every=5",
                                "--set",
                                "output.metrics_every=5"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

void run_ok(const std::vector<std::string>& args, const fs::path& dir) {
  const Result r = run_cli(args, dir);
  ASSERT_EQ(r.status, 0) << describe(args, r);
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

Table read_table(const fs::path& path) {
  std::stringstream in(read_file(path));
  Table t;
  std::string line;
  if (std::getline(in, line)) t.header = split(line);
  while (std::getline(in, line)) t.rows.push_back(split(line));
  return t;
}

std::size_t column(const Table& t, const std::string& name) {
  const auto it = std::find(t.header.begin(), t.header.end(), name);
  EXPECT_NE(it, t.header.end()) << "no column " << name;
  return static_cast<std::size_t>(it - t.header.begin());
}

double number(const std::string& text) {
  return text == "nan" ? std::nan("") : std::stod(text);
}

nlohmann::json read_json(const fs::path& path) {
  return nlohmann::json::parse(read_file(path));
}

TEST(MetricsCsv, HeaderAndValuesOfASmallRun) {
  const fs::path dir = test_dir();
  run_ok(small_run(dir / "run", {"--set", R"(output.metrics=["cell_count","tissue_area","H_cum"])",
                                 "--set", "simulation.seconds_per_mcs=2"}),
         dir);
  const Table metrics = read_table(dir / "run" / "metrics.csv");
  EXPECT_EQ(metrics.header,
            (std::vector<std::string>{"mcs", "time_s", "cell_count", "tissue_area", "H_cum"}));
  ASSERT_EQ(metrics.rows.size(), 9u);  // MCS 0, 5, ..., 40
  // tissue_area is the sum of the cells' areas in cells.csv at the same MCS.
  const Table cells = read_table(dir / "run" / "cells.csv");
  for (std::size_t i = 0; i < metrics.rows.size(); ++i) {
    const std::vector<std::string>& row = metrics.rows[i];
    EXPECT_EQ(row[0], std::to_string(5 * i));
    EXPECT_EQ(number(row[1]), 10.0 * static_cast<double>(i));  // 2 s per MCS
    double area = 0.0;
    int count = 0;
    for (const std::vector<std::string>& c : cells.rows) {
      if (c[column(cells, "mcs")] != row[0]) continue;
      area += number(c[column(cells, "area_px")]);
      ++count;
    }
    EXPECT_EQ(number(row[2]), count) << "MCS " << row[0];
    EXPECT_EQ(number(row[3]), area) << "MCS " << row[0];
  }
  // H_cum starts at 0 and ends at the run's Σ accepted ΔH.
  EXPECT_EQ(number(metrics.rows.front()[4]), 0.0);
  const nlohmann::json summary = read_json(dir / "run" / "summary.json");
  EXPECT_DOUBLE_EQ(number(metrics.rows.back()[4]), summary["accepted_delta_energy"].get<double>());
  EXPECT_NE(number(metrics.rows.back()[4]), 0.0);
}

TEST(MetricsCsv, DefaultListHasEveryMeasureAndNoTimeWithoutATimeScale) {
  const fs::path dir = test_dir();
  run_ok(small_run(dir / "run"), dir);
  const Table metrics = read_table(dir / "run" / "metrics.csv");
  ASSERT_GE(metrics.header.size(), 4u);
  EXPECT_EQ(metrics.header[2], "cell_count");
  EXPECT_EQ(metrics.header.back(), "H_cum");
  // No focal adhesions: the adhesion-size column would be nan throughout and is left out.
  EXPECT_EQ(std::count(metrics.header.begin(), metrics.header.end(), "mean_adhesion_size"), 0);
  EXPECT_EQ(std::count(metrics.header.begin(), metrics.header.end(), "compactness"), 1);
  for (const std::vector<std::string>& row : metrics.rows) EXPECT_EQ(row[1], "");
}

TEST(MetricsCsv, TurningItOnChangesNoOtherOutput) {
  const fs::path dir = test_dir();
  run_ok(small_run(dir / "with"), dir);
  run_ok(small_run(dir / "without", {"--set", "output.metrics_every=0"}), dir);
  EXPECT_TRUE(fs::exists(dir / "with" / "metrics.csv"));
  EXPECT_FALSE(fs::exists(dir / "without" / "metrics.csv"));
  EXPECT_EQ(read_file(dir / "with" / "cells.csv"), read_file(dir / "without" / "cells.csv"));
  int frames = 0;
  for (const auto& entry : fs::directory_iterator(dir / "with" / "lattice")) {
    const fs::path other = dir / "without" / "lattice" / entry.path().filename();
    EXPECT_EQ(read_file(entry.path()), read_file(other)) << entry.path();
    ++frames;
  }
  EXPECT_EQ(frames, 9);
  const nlohmann::json a = read_json(dir / "with" / "summary.json");
  const nlohmann::json b = read_json(dir / "without" / "summary.json");
  for (const char* key : {"copies_accepted", "copies_vetoed", "copy_attempts_between_cells",
                          "accepted_delta_energy", "final_energy"}) {
    EXPECT_EQ(a[key], b[key]) << key;
  }
}

// cell_sorting.toml with `line` inserted after its [output] header; returns the line number.
int scenario_with_output_line(const fs::path& file, const std::string& line) {
  const std::string text = read_file(kCellSorting);
  const std::size_t at = text.find("[output]\n");
  EXPECT_NE(at, std::string::npos);
  const std::size_t insert = at + 9;
  write_file(file, text.substr(0, insert) + line + "\n" + text.substr(insert));
  return static_cast<int>(std::count(text.begin(), text.begin() + insert, '\n')) + 1;
}

TEST(MetricsCsv, UnknownMeasureIsAnInputErrorAtItsLine) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "bad.toml";
  const int line = scenario_with_output_line(file, R"(metrics = ["cell_count", "compactnes"])");
  const std::vector<std::string> args{"run", file.string(), "--out", (dir / "run").string()};
  const Result r = run_cli(args, dir);
  EXPECT_EQ(r.status, 2) << describe(args, r);
  EXPECT_EQ(r.err, "error: " + file.string() + ":" + std::to_string(line) +
                       ": unknown measure 'compactnes' in 'output.metrics' (did you mean "
                       "'compactness'?)\n");
  EXPECT_FALSE(fs::exists(dir / "run"));
  // validate reports it too, before anything runs.
  const Result v = run_cli({"validate", file.string()}, dir);
  EXPECT_EQ(v.status, 2);
  EXPECT_EQ(v.err, r.err);
}

TEST(MetricsCsv, MetricsMustBeAnArrayOfStrings) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "bad.toml";
  const int line = scenario_with_output_line(file, R"(metrics = "compactness")");
  const Result r = run_cli({"validate", file.string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(file.string() + ":" + std::to_string(line) + ": "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("'output.metrics' must be an array of strings"), std::string::npos) << r.err;
  scenario_with_output_line(file, R"(metrics = ["cell_count", 3])");
  const Result item = run_cli({"validate", file.string()}, dir);
  EXPECT_EQ(item.status, 2);
  EXPECT_NE(item.err.find("'output.metrics[1]' must be a string (got integer)"), std::string::npos)
      << item.err;
}

// Values equal to round-off (they are computed by the same functions on the same lattices).
void expect_same_values(const std::vector<std::string>& a, const std::vector<std::string>& b,
                        const std::string& where) {
  ASSERT_EQ(a.size(), b.size()) << where;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].empty() || b[i].empty()) {
      EXPECT_EQ(a[i], b[i]) << where << " column " << i;
      continue;
    }
    const double x = number(a[i]), y = number(b[i]);
    if (std::isnan(x) || std::isnan(y)) {
      EXPECT_TRUE(std::isnan(x) && std::isnan(y)) << where << " column " << i;
    } else {
      EXPECT_NEAR(x, y, 1e-12 * std::max(1.0, std::abs(x))) << where << " column " << i;
    }
  }
}

TEST(Analyze, AnalysisCsvEqualsTheLiveMetrics) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  run_ok(small_run(run, {"--set", "simulation.seconds_per_mcs=10"}), dir);
  const std::vector<std::string> args{"analyze", run.string()};
  const Result r = run_cli(args, dir);
  ASSERT_EQ(r.status, 0) << describe(args, r);

  Table metrics = read_table(run / "metrics.csv");
  const Table analysis = read_table(run / "analysis.csv");
  // analysis.csv has every column of metrics.csv but H_cum (the sampler's ledger).
  const std::size_t h_cum = column(metrics, "H_cum");
  std::vector<std::string> expected_header = metrics.header;
  expected_header.erase(expected_header.begin() + static_cast<std::ptrdiff_t>(h_cum));
  EXPECT_EQ(analysis.header, expected_header);
  ASSERT_EQ(analysis.rows.size(), metrics.rows.size());
  for (std::size_t i = 0; i < metrics.rows.size(); ++i) {
    std::vector<std::string> live = metrics.rows[i];
    live.erase(live.begin() + static_cast<std::ptrdiff_t>(h_cum));
    expect_same_values(analysis.rows[i], live, "row " + std::to_string(i));
  }

  const nlohmann::json j = read_json(run / "analysis.json");
  EXPECT_EQ(j["frames"], 9);
  EXPECT_EQ(j["last_mcs"], 40);
  EXPECT_DOUBLE_EQ(j["H_cum"]["final"].get<double>(), number(metrics.rows.back()[h_cum]));
  const nlohmann::json& dispersion = j["tracks"]["dispersion"];
  ASSERT_TRUE(dispersion["d_sites2_per_mcs"].is_number()) << dispersion.dump();
  EXPECT_EQ(dispersion["cells"], 30);
  EXPECT_LE(dispersion["ci95_sites2_per_mcs"][0].get<double>(),
            dispersion["d_sites2_per_mcs"].get<double>());
  EXPECT_GE(dispersion["ci95_sites2_per_mcs"][1].get<double>(),
            dispersion["d_sites2_per_mcs"].get<double>());
  EXPECT_DOUBLE_EQ(dispersion["d_um2_per_mcs"].get<double>(),
                   dispersion["d_sites2_per_mcs"].get<double>() * 2.5 * 2.5);
  EXPECT_EQ(j["tracks"]["durotaxis"]["seconds_per_mcs"], 10.0);
  EXPECT_EQ(j["tracks"]["durotaxis"]["per_cell"].size(), 30u);
  // The cells of an Eden disc touch: every frame has contacts, so there are contact events.
  EXPECT_EQ(j["contacts"]["frames_used"], 9);
  EXPECT_GT(j["contacts"]["events"].get<int>(), 0);
  EXPECT_EQ(j["contacts"]["durations"]["count"], j["contacts"]["events"]);
  // Pooled over the frames, the head-to-tail fractions weigh each frame by its contacts.
  double pairs = 0.0, obtuse = 0.0;
  for (const std::vector<std::string>& row : analysis.rows) {
    const double n = number(row[column(analysis, "contact_pairs")]);
    pairs += n;
    obtuse += n * number(row[column(analysis, "head_to_tail_obtuse")]);
  }
  EXPECT_EQ(j["head_to_tail"]["contact_pairs"].get<double>(), pairs);
  EXPECT_NEAR(j["head_to_tail"]["obtuse_fraction"].get<double>(), obtuse / pairs, 1e-12);
}

// --tracks-only reads cells.csv, metrics.csv and summary.json alone (a folder without lattice
// frames): its track measures are the full analysis's, each cell's own D averages to the
// pooled across-cells D (the mean of the cells' slopes, motility.hpp), and the contacts made
// are the rising edges of metrics.csv's contact_pairs.
TEST(Analyze, TracksOnlyNeedsNoFramesAndMatchesTheFullAnalysis) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  run_ok(small_run(run), dir);
  run_ok({"analyze", run.string()}, dir);
  const nlohmann::json full = read_json(run / "analysis.json");
  fs::remove_all(run / "lattice");
  const fs::path out = dir / "tracks.json";
  run_ok({"analyze", run.string(), "--tracks-only", "--out", out.string()}, dir);
  const nlohmann::json tracks = read_json(out);
  EXPECT_EQ(tracks["kind"], "tracks");
  EXPECT_EQ(tracks["tracks"], full["tracks"]);
  const nlohmann::json& per_cell = tracks["tracks"]["dispersion"]["per_cell"];
  ASSERT_EQ(per_cell.size(), 30u);
  double sum = 0.0;
  for (const nlohmann::json& cell : per_cell) {
    sum += cell["d_sites2_per_mcs"].get<double>();
    EXPECT_TRUE(cell["origin_d_sites2_per_mcs"].is_number()) << cell.dump();
  }
  EXPECT_NEAR(sum / 30.0, tracks["tracks"]["dispersion"]["d_sites2_per_mcs"].get<double>(),
              1e-12 * std::abs(sum));
  const Table metrics = read_table(run / "metrics.csv");
  int events = 0;
  for (std::size_t i = 1; i < metrics.rows.size(); ++i) {
    const std::size_t c = column(metrics, "contact_pairs");
    events += number(metrics.rows[i][c]) > 0 && !(number(metrics.rows[i - 1][c]) > 0);
  }
  EXPECT_EQ(tracks["metrics_contacts"]["events"], events);
  EXPECT_EQ(tracks["metrics_contacts"]["samples"], metrics.rows.size());
  EXPECT_EQ(tracks["H_cum"], full["H_cum"]);
  const Result both =
      run_cli({"analyze", run.string(), "--tracks-only", "--measures", "area"}, dir);
  EXPECT_EQ(both.status, 2) << both.err;
}

TEST(Analyze, ChosenMeasuresIntoAnotherFile) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  run_ok(small_run(run, {"--set", "output.metrics_every=0"}), dir);
  const fs::path out = dir / "mine.csv";
  const std::vector<std::string> args{
      "analyze", run.string(), "--measures", "compactness,cell_count", "--out", out.string()};
  const Result r = run_cli(args, dir);
  ASSERT_EQ(r.status, 0) << describe(args, r);
  const Table t = read_table(out);
  EXPECT_EQ(t.header, (std::vector<std::string>{"mcs", "time_s", "compactness", "cell_count"}));
  EXPECT_EQ(t.rows.size(), 9u);
  const nlohmann::json j = read_json(dir / "mine.json");
  EXPECT_TRUE(j["H_cum"].is_null());  // no metrics.csv
  EXPECT_FALSE(fs::exists(run / "analysis.csv"));
}

TEST(Analyze, UnknownMeasureIsBadInput) {
  const fs::path dir = test_dir();
  run_ok(small_run(dir / "run"), dir);
  const Result r = run_cli({"analyze", (dir / "run").string(), "--measures", "compactnes"}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "error: --measures: unknown measure 'compactnes' (did you mean 'compactness'?)\n");
  const Result h = run_cli({"analyze", (dir / "run").string(), "--measures", "H_cum"}, dir);
  EXPECT_EQ(h.status, 2);
  EXPECT_NE(h.err.find("metrics.csv"), std::string::npos) << h.err;
  EXPECT_FALSE(fs::exists(dir / "run" / "analysis.csv"));
}

TEST(Analyze, FolderWithoutLatticeFramesIsAClearError) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  run_ok(small_run(run, {"--set", "output.vti_every=0"}), dir);
  const Result r = run_cli({"analyze", run.string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "error: " + (run / "lattice").string() +
                       ": no lattice frames (mcs_NNNNNN.vti): run the scenario with "
                       "output.vti_every > 0 to save them\n");
  EXPECT_FALSE(fs::exists(run / "analysis.csv"));
  EXPECT_FALSE(fs::exists(run / "analysis.json"));

  const Result none = run_cli({"analyze", (dir / "nothing").string()}, dir);
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no scenario.toml"), std::string::npos) << none.err;
}

TEST(Analyze, CorruptFrameIsNamed) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  run_ok(small_run(run), dir);
  const fs::path frame = run / "lattice" / "mcs_000020.vti";
  const std::string text = read_file(frame);
  write_file(frame, text.substr(0, text.size() / 2));
  const Result r = run_cli({"analyze", run.string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: " + frame.string() + ":", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(run / "analysis.csv"));
  EXPECT_FALSE(fs::exists(run / "analysis.csv.partial"));
  EXPECT_FALSE(fs::exists(run / "analysis.json"));
}

TEST(Analyze, FrameOfAnotherLatticeIsNamed) {
  const fs::path dir = test_dir();
  const fs::path run = dir / "run";
  run_ok(small_run(run), dir);
  const fs::path other = dir / "other";
  run_ok(small_run(other, {"--set", "lattice.width=50"}), dir);
  fs::copy_file(other / "lattice" / "mcs_000010.vti", run / "lattice" / "mcs_000010.vti",
                fs::copy_options::overwrite_existing);
  const Result r = run_cli({"analyze", run.string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind(
                "error: " + (run / "lattice" / "mcs_000010.vti").string() + ": a 50×60 lattice", 0),
            0u)
      << r.err;
}

}  // namespace
