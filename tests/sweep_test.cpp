// End-to-end tests of `cellmatrix sweep`: the real binary in a child process (and under
// mpirun when the build has MPI). What they pin down: the runs.csv / summary.csv layout, that
// every run folder is what `cellmatrix run` writes for the run's seed and values, that the
// files do not depend on the thread or rank count, that a killed sweep resumes to the same
// files without touching the finished runs, and that bad input runs nothing.
//
// Comparing two sweep folders: every file byte for byte, except the timing values, which are
// the only things that differ between two runs of the same binary on a loaded machine:
// wall_time_s, copy_attempts_per_s, time_per_phase[].seconds and substrate.{setup,solve}_seconds
// in each summary.json, and the wall_time_s column of runs.csv. summary.csv holds no timing
// and is compared byte for byte.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cellmatrix/ensemble/sweep_plan.hpp"
#include "cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cellmatrix::cli_harness;  // NOLINT(google-build-using-namespace)

const std::string kScenario = CELLMATRIX_SOURCE_DIR "/scenarios/cpm/cell_sorting.toml";

// A tiny cell-sorting sweep: 40 × 40 sites, 10 cells, 5 MCS, a frame every MCS.
const std::vector<std::string> kTinySet{
    "--set", "lattice.width=40", "--set", "lattice.height=40",    "--set", "init.0.count=10",
    "--set", "init.0.rounds=3",  "--set", "output.frame_every=1", "--set", "output.cells_every=2"};

std::vector<std::string> tiny_sweep(const fs::path& out, const std::string& jobs,
                                    std::int64_t mcs = 5) {
  std::vector<std::string> args{"sweep",        kScenario, "--vary", "cpm.temperature=2,4.5",
                                "--replicates", "2",       "--mcs",  std::to_string(mcs),
                                "--jobs",       jobs,      "--out",  out.string(),
                                "--quiet"};
  args.insert(args.end(), kTinySet.begin(), kTinySet.end());
  if (mcs > 5) args.insert(args.end(), {"--set", "output.frame_every=100"});  // the last wins
  return args;
}

// A file as compared between sweep folders (see the top of this file).
std::string comparable(const fs::path& path) {
  const std::string text = read_file(path);
  if (path.filename() == "summary.json") {
    nlohmann::json j = nlohmann::json::parse(text);
    j.erase("wall_time_s");
    j.erase("copy_attempts_per_s");
    for (nlohmann::json& phase : j["time_per_phase"]) phase.erase("seconds");
    if (j.contains("substrate")) {
      j["substrate"].erase("setup_seconds");
      j["substrate"].erase("solve_seconds");
    }
    return j.dump(1);
  }
  if (path.filename() == "runs.csv") {
    std::string kept;
    for (const std::string& line : lines_of(text)) kept += line.substr(0, line.rfind(',')) + "\n";
    return kept;
  }
  return text;
}

// Every file under `dir`: relative path → comparable contents.
std::map<std::string, std::string> folder_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      files[fs::relative(entry.path(), dir).string()] = comparable(entry.path());
    }
  }
  return files;
}

void expect_same_folders(const fs::path& a, const fs::path& b) {
  const std::map<std::string, std::string> fa = folder_files(a);
  const std::map<std::string, std::string> fb = folder_files(b);
  std::vector<std::string> names_a, names_b;
  for (const auto& [name, text] : fa) names_a.push_back(name);
  for (const auto& [name, text] : fb) names_b.push_back(name);
  ASSERT_EQ(names_a, names_b) << a << " vs " << b;
  for (const auto& [name, text] : fa) {
    EXPECT_TRUE(text == fb.at(name)) << name << " differs between " << a << " and " << b;
  }
}

using FileTimes = std::map<std::string, fs::file_time_type>;

FileTimes modification_times(const fs::path& dir) {
  FileTimes times;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file())
      times[fs::relative(entry.path(), dir).string()] = entry.last_write_time();
  }
  return times;
}

TEST(SweepTables, RunsAndSummaryCsv) {
  const fs::path dir = test_dir();
  const Result r = run_cli(tiny_sweep(dir / "s", "2"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("outputs: "), std::string::npos);

  const std::vector<std::string> runs = lines_of(read_file(dir / "s/runs.csv"));
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(runs[0], "run,cpm.temperature,replicate,seed,status,wall_time_s");
  const std::vector<std::string> summary = lines_of(read_file(dir / "s/summary.csv"));
  ASSERT_EQ(summary.size(), 5u);
  EXPECT_EQ(summary[0],
            "run,cpm.temperature,replicate,seed,mcs,cells,copy_attempts,"
            "copy_attempts_between_cells,copies_vetoed,copies_accepted,acceptance_rate,"
            "acceptance_rate_between_cells,accepted_delta_energy,final_energy_total,"
            "last_sampled_mcs,mean_area_px,mean_perimeter_px,mean_length_px,mean_eccentricity");
  const std::vector<std::string> columns = fields_of(summary[0]);

  const char* temperatures[] = {"2", "2", "4.5", "4.5"};
  for (std::size_t run = 0; run < 4; ++run) {
    SCOPED_TRACE("run " + std::to_string(run));
    const std::string seed = std::to_string(cellmatrix::run_seed(1, run));
    const std::vector<std::string> row = fields_of(runs[run + 1]);
    ASSERT_EQ(row.size(), 6u);
    EXPECT_EQ(row[0], std::to_string(run));
    EXPECT_EQ(row[1], temperatures[run]);
    EXPECT_EQ(row[2], std::to_string(run % 2));
    EXPECT_EQ(row[3], seed);
    EXPECT_EQ(row[4], "done");
    EXPECT_GE(std::stod(row[5]), 0.0);

    const fs::path folder = dir / "s/runs" / cellmatrix::run_folder_name(run);
    const nlohmann::json j = nlohmann::json::parse(read_file(folder / "summary.json"));
    EXPECT_EQ(std::to_string(j["seed"].get<std::uint64_t>()), seed);
    EXPECT_NE(
        read_file(folder / "scenario.toml").find("temperature = " + std::string(temperatures[run])),
        std::string::npos);

    const std::vector<std::string> measures = fields_of(summary[run + 1]);
    ASSERT_EQ(measures.size(), columns.size());
    auto measure = [&](const std::string& column) {
      const auto it = std::find(columns.begin(), columns.end(), column);
      return measures[static_cast<std::size_t>(it - columns.begin())];
    };
    EXPECT_EQ(measure("seed"), seed);
    EXPECT_EQ(measure("mcs"), "5");
    EXPECT_EQ(std::stoll(measure("cells")), j["cells"].get<long long>());
    EXPECT_EQ(std::stod(measure("acceptance_rate")), j["acceptance_rate"].get<double>());
    EXPECT_EQ(std::stod(measure("final_energy_total")), j["final_energy_total"].get<double>());

    // The means over the cells of the last sampled MCS, recomputed from cells.csv here.
    const std::vector<std::string> cells = lines_of(read_file(folder / "cells.csv"));
    const std::vector<std::string> header = fields_of(cells[0]);
    const auto area_column = static_cast<std::size_t>(
        std::find(header.begin(), header.end(), "area_px") - header.begin());
    double area_sum = 0;
    int count = 0;
    for (std::size_t i = 1; i < cells.size(); ++i) {
      const std::vector<std::string> f = fields_of(cells[i]);
      if (f[0] != "5") continue;
      area_sum += std::stod(f[area_column]);
      ++count;
    }
    ASSERT_GT(count, 0);
    EXPECT_EQ(measure("last_sampled_mcs"), "5");
    EXPECT_DOUBLE_EQ(std::stod(measure("mean_area_px")), area_sum / count);
  }
}

TEST(SweepTables, RunFolderIsWhatRunWrites) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_cli(tiny_sweep(dir / "s", "1"), dir).status, 0);
  // Run 3 is temperature 4.5, replicate 1: `cellmatrix run` with its seed writes the same.
  std::vector<std::string> args{"run",    kScenario,
                                "--set",  "cpm.temperature=4.5",
                                "--seed", std::to_string(cellmatrix::run_seed(1, 3)),
                                "--mcs",  "5",
                                "--out",  (dir / "single").string(),
                                "--quiet"};
  args.insert(args.end(), kTinySet.begin(), kTinySet.end());
  ASSERT_EQ(run_cli(args, dir).status, 0);
  expect_same_folders(dir / "single", dir / "s/runs/run_000003");
}

TEST(SweepDeterminism, OneThreadAndTwoThreadsGiveIdenticalFolders) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_cli(tiny_sweep(dir / "j1", "1"), dir).status, 0);
  ASSERT_EQ(run_cli(tiny_sweep(dir / "j2", "2"), dir).status, 0);
  expect_same_folders(dir / "j1", dir / "j2");
  EXPECT_EQ(read_file(dir / "j1/summary.csv"), read_file(dir / "j2/summary.csv"));
}

// Runs with the direct (CHOLMOD/METIS) substrate solver at the same time: METIS uses the
// process-wide rand(), which must not make a run depend on what runs beside it.
TEST(SweepDeterminism, SubstrateRunsOnThreadsMatchOneThread) {
  const fs::path dir = test_dir();
  auto sweep = [&](const std::string& jobs, const std::string& out) {
    return run_cli({"sweep", CELLMATRIX_SOURCE_DIR "/scenarios/ch2/single_cell.toml", "--vary",
                    "substrate.youngs_modulus=5000,20000", "--mcs", "2", "--jobs", jobs, "--out",
                    (dir / out).string(), "--quiet"},
                   dir);
  };
  ASSERT_EQ(sweep("1", "j1").status, 0);
  ASSERT_EQ(sweep("2", "j2").status, 0);
  expect_same_folders(dir / "j1", dir / "j2");
}

TEST(SweepResume, FinishedRunsUntouchedUnfinishedRedone) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_cli(tiny_sweep(dir / "reference", "2"), dir).status, 0);
  ASSERT_EQ(run_cli(tiny_sweep(dir / "s", "2"), dir).status, 0);
  // What a kill leaves: run 1 stopped mid-run (tables still .partial, a frame half written, no
  // summary.json), run 3 never started, runs.csv from before they finished and the temporary
  // file of a table being written.
  const fs::path runs = dir / "s/runs";
  fs::remove(runs / "run_000001/summary.json");
  fs::rename(runs / "run_000001/cells.csv", runs / "run_000001/cells.csv.partial");
  fs::resize_file(runs / "run_000001/cells.csv.partial", 100);
  std::ofstream(runs / "run_000001/frames/mcs_000004.png.tmp.4242") << "half a frame";
  fs::remove_all(runs / "run_000003");
  std::ofstream(dir / "s/runs.csv") << "run,cpm.temperature,replicate,seed,status,wall_time_s\n";
  std::ofstream(dir / "s/summary.csv.tmp.4242") << "run,cpm.temp";  // killed while writing it
  const FileTimes before_0 = modification_times(runs / "run_000000");
  const FileTimes before_2 = modification_times(runs / "run_000002");
  const std::string summary_2 = read_file(runs / "run_000002/summary.json");

  std::vector<std::string> again = tiny_sweep(dir / "s", "2");
  again.erase(std::find(again.begin(), again.end(), "--quiet"));
  const Result r = run_cli(again, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("2 finished before, 2 to run"), std::string::npos) << r.err;
  EXPECT_EQ(modification_times(runs / "run_000000"), before_0);
  EXPECT_EQ(modification_times(runs / "run_000002"), before_2);
  EXPECT_EQ(read_file(runs / "run_000002/summary.json"), summary_2);  // wall time included
  expect_same_folders(dir / "reference", dir / "s");
}

TEST(SweepResume, AfterSigkillTheSameCommandCompletesTheSweep) {
  const fs::path dir = test_dir();
  const std::int64_t mcs = 600;  // long enough to be killed in the middle of a run
  ASSERT_EQ(run_cli(tiny_sweep(dir / "reference", "1", mcs), dir).status, 0);
  std::vector<std::string> argv = tiny_sweep(dir / "s", "1", mcs);
  argv.insert(argv.begin(), kBinary);
  const pid_t pid = start(argv, dir, "killed");
  ASSERT_GT(pid, 0);
  // Kill it once the first run is complete (or when it ends by itself: still a valid test of
  // the resume, which then finds everything finished).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(dir / "s/runs/run_000000/summary.json") &&
         std::chrono::steady_clock::now() < deadline && ::waitpid(pid, nullptr, WNOHANG) == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);

  const Result r = run_cli(tiny_sweep(dir / "s", "1", mcs), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  expect_same_folders(dir / "reference", dir / "s");
}

TEST(SweepRefusal, FolderOfAnotherSweepIsRefused) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_cli(tiny_sweep(dir / "s", "2"), dir).status, 0);
  const std::string runs_csv = read_file(dir / "s/runs.csv");
  std::vector<std::string> other = tiny_sweep(dir / "s", "2");
  *std::find(other.begin(), other.end(), "cpm.temperature=2,4.5") = "cpm.temperature=2,3";
  Result r = run_cli(other, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("a different --vary set"), std::string::npos) << r.err;

  std::vector<std::string> more = tiny_sweep(dir / "s", "2");
  *(std::find(more.begin(), more.end(), "--replicates") + 1) = "3";
  r = run_cli(more, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("a different --replicates"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(dir / "s/runs.csv"), runs_csv);

  // Runs made by another binary are not mixed with this one's (sweep.json records its hash).
  std::string manifest = read_file(dir / "s/sweep.json");
  const std::size_t at = manifest.find("\"binary\": \"");
  ASSERT_NE(at, std::string::npos) << manifest;
  manifest.replace(at + 11, 16, "0123456789abcdef");
  std::ofstream(dir / "s/sweep.json") << manifest;
  r = run_cli(tiny_sweep(dir / "s", "2"), dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("runs made by another cellmatrix binary"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(dir / "s/runs.csv"), runs_csv);

  fs::create_directories(dir / "busy");
  std::ofstream(dir / "busy/notes.txt") << "not a sweep\n";
  r = run_cli(tiny_sweep(dir / "busy", "1"), dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is not a sweep folder"), std::string::npos) << r.err;
}

TEST(SweepBadInput, InvalidVariedValueRunsNothing) {
  const fs::path dir = test_dir();
  struct Case {
    std::string vary;
    std::string message;
  };
  const Case cases[] = {
      {"cpm.temperature=2,-1", "error: --vary cpm.temperature=-1: 'cpm.temperature' = -1 is out"},
      {"cpm.temprature=2", "error: --vary cpm.temprature=2: unknown key 'cpm.temprature'"},
      {"init.0.kind=light,purple", "error: --vary init.0.kind=purple: unknown cell kind"},
      {"simulation.seed=1,2", "error: --vary simulation.seed: "},
      {"cpm.temperature", "error: --vary: expected KEY=v1,v2,..."},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.vary);
    std::vector<std::string> args = tiny_sweep(dir / "s", "1");
    *std::find(args.begin(), args.end(), "cpm.temperature=2,4.5") = c.vary;
    const Result r = run_cli(args, dir);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(dir / "s"));
  }
}

// srun with several tasks but no MPI process manager (srun --mpi=none): every task would run
// the whole sweep, with or without MPI in the build; refused before anything is written.
TEST(SweepRefusal, SrunTasksWithoutMpiAreRefused) {
  const fs::path dir = test_dir();
  const Result r = run_cli(tiny_sweep(dir / "s", "1"), dir, {"SLURM_STEP_NUM_TASKS=2"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("srun started 2 tasks without an MPI process-manager interface"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "s"));
  // One task of a step is an ordinary sweep.
  EXPECT_EQ(run_cli(tiny_sweep(dir / "one", "1"), dir, {"SLURM_STEP_NUM_TASKS=1"}).status, 0);
}

#if CELLMATRIX_HAVE_MPI

// mpirun as root needs these; --oversubscribe lets 2 ranks start on a 1-CPU machine. Leak
// checking is off for the ranks: Open MPI's own allocations would fail a sanitizer build.
const std::vector<std::string> kMpiEnvironment{
    "OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1", "ASAN_OPTIONS=detect_leaks=0"};

Result run_mpi(int ranks, std::vector<std::string> args, const fs::path& dir) {
  args.insert(args.begin(),
              {CELLMATRIX_MPIEXEC, "--oversubscribe", "-np", std::to_string(ranks), kBinary});
  return run_program(args, dir, kMpiEnvironment);
}

TEST(SweepMpi, OneAndTwoRanksGiveTheFoldersOfThreads) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_cli(tiny_sweep(dir / "threads", "2"), dir).status, 0);
  Result r = run_mpi(1, tiny_sweep(dir / "np1", "2"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_mpi(2, tiny_sweep(dir / "np2", "1"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "only rank 0 reports:\n" << r.out;
  expect_same_folders(dir / "threads", dir / "np1");
  expect_same_folders(dir / "threads", dir / "np2");
}

TEST(SweepMpi, BadInputStopsEveryRank) {
  const fs::path dir = test_dir();
  std::vector<std::string> args = tiny_sweep(dir / "s", "1");
  *std::find(args.begin(), args.end(), "cpm.temperature=2,4.5") = "cpm.temperature=-3";
  const Result r = run_mpi(2, args, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("error: --vary cpm.temperature=-3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "s"));
}

#else

TEST(SweepMpi, OneAndTwoRanksGiveTheFoldersOfThreads) {
  GTEST_SKIP() << "this build has no MPI (find_package(MPI) found none)";
}

// Without MPI, processes started by a launcher would each run the whole sweep: refused.
TEST(SweepMpi, LauncherWithoutMpiIsRefused) {
  const fs::path dir = test_dir();
  const Result r = run_cli(tiny_sweep(dir / "s", "1"), dir, {"OMPI_COMM_WORLD_SIZE=2"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("built without MPI"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "s"));
}

#endif

// ---- checkpoints: a run (or a sweep) killed after a checkpoint and resumed ends identical to
// an uninterrupted one. The focal-adhesion scenario carries the most state (lattice, cells,
// sampler lists, forces, clusters, substrate warm start, two CSV tables, frames, VTI).
const std::vector<std::string> kCheckpointRun = {
    "run",    CELLMATRIX_SOURCE_DIR "/scenarios/ch4/m2_elongation.toml",
    "--set",  "lattice.width=60",
    "--set",  "lattice.height=60",
    "--set",  "output.frame_every=10",
    "--set",  "output.vti_every=10",
    "--set",  "output.metrics_every=10",
    "--mcs",  "200",
    "--quiet"};

// Starts `args`, kills it (SIGKILL) as soon as `marker` exists, and reports whether it was
// killed before finishing (false: it finished first, which a caller may treat as a skipped
// interruption but never as a pass of the resume path).
bool kill_when_exists(std::vector<std::string> args, const fs::path& marker, const fs::path& dir) {
  args.insert(args.begin(), kBinary);
  const pid_t pid = start(args, dir, "killed");
  if (pid <= 0) return false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  bool running = true;
  while (!fs::exists(marker) && std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, nullptr, WNOHANG) != 0) {
      running = false;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (running) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  return running;
}

TEST(CheckpointResume, KilledRunResumesToIdenticalFiles) {
  const fs::path dir = test_dir();
  std::vector<std::string> reference = kCheckpointRun;
  reference.insert(reference.end(), {"--out", (dir / "reference").string()});
  ASSERT_EQ(run_cli(reference, dir).status, 0);
  EXPECT_FALSE(fs::exists(dir / "reference/checkpoint.bin"));

  std::vector<std::string> killed = kCheckpointRun;
  killed.insert(killed.end(), {"--out", (dir / "r").string(), "--checkpoint-every", "20"});
  ASSERT_TRUE(kill_when_exists(killed, dir / "r/checkpoint.bin", dir))
      << "the run ended before its first checkpoint";
  ASSERT_FALSE(fs::exists(dir / "r/summary.json"));
  ASSERT_TRUE(fs::exists(dir / "r/cells.csv.partial"));

  const Result r = run_cli({"run", "--resume", (dir / "r").string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  // It continued from a checkpoint (MCS 20, 40, ...), not from the start: a full rerun would
  // also end with these files.
  const std::size_t at = r.err.find(" at MCS ");
  ASSERT_NE(at, std::string::npos) << r.err;
  const long long resumed_at = std::stoll(r.err.substr(at + 8));
  EXPECT_GT(resumed_at, 0) << r.err;
  // The progress counts the run's own MCS from where it resumed to 200: about ten lines
  // (every 10 % of what is left, and the last), never beyond 200, no negative ETA.
  int progress_lines = 0;
  for (const std::string& line : lines_of(r.err)) {
    if (!line.starts_with("mcs ")) continue;
    ++progress_lines;
    EXPECT_GT(std::stoll(line.substr(4)), resumed_at) << line;
    EXPECT_NE(line.find("/200 "), std::string::npos) << line;
  }
  EXPECT_GE(progress_lines, 2) << r.err;
  EXPECT_LE(progress_lines, 12) << r.err;
  EXPECT_NE(r.err.find("mcs 200/200"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("ETA -"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "r/checkpoint.bin"));
  expect_same_folders(dir / "reference", dir / "r");
}

TEST(CheckpointResume, ResumeNeedsACheckpointAndNoOtherOptions) {
  const fs::path dir = test_dir();
  std::vector<std::string> done = kCheckpointRun;
  *std::find(done.begin(), done.end(), "200") = "3";
  done.insert(done.end(), {"--out", (dir / "done").string()});
  ASSERT_EQ(run_cli(done, dir).status, 0);
  Result r = run_cli({"run", "--resume", (dir / "done").string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no checkpoint to resume from"), std::string::npos) << r.err;
  r = run_cli({"run", "--resume", (dir / "done").string(), "--mcs", "5"}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--resume RUN_DIR takes no"), std::string::npos) << r.err;
}

// A sweep over `scenario` killed once its run has checkpointed, then run again: the run
// resumes from the checkpoint and the folder ends identical to an uninterrupted sweep's.
void expect_killed_sweep_resumes(const std::string& scenario, const fs::path& dir) {
  auto sweep = [&](const fs::path& out) {
    std::vector<std::string> args = {"sweep",
                                     scenario,
                                     "--vary",
                                     "substrate.youngs_modulus=5000",
                                     "--replicates",
                                     "1",
                                     "--jobs",
                                     "1",
                                     "--mcs",
                                     "200",
                                     "--checkpoint-every",
                                     "20",
                                     "--out",
                                     out.string(),
                                     "--quiet"};
    for (const char* s : {"lattice.width=60", "lattice.height=60", "output.frame_every=10"}) {
      args.insert(args.end(), {"--set", s});
    }
    return args;
  };
  ASSERT_EQ(run_cli(sweep(dir / "reference"), dir).status, 0);
  const fs::path run = dir / "s/runs/run_000000";
  ASSERT_TRUE(kill_when_exists(sweep(dir / "s"), run / "checkpoint.bin", dir));
  // Resuming keeps the folder (scenario.toml is not rewritten); redoing would replace it.
  const auto scenario_written = fs::last_write_time(run / "scenario.toml");
  const Result r = run_cli(sweep(dir / "s"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(fs::last_write_time(run / "scenario.toml"), scenario_written);
  expect_same_folders(dir / "reference", dir / "s");
}

TEST(CheckpointResume, KilledSweepResumesItsRunFromTheCheckpoint) {
  expect_killed_sweep_resumes(CELLMATRIX_SOURCE_DIR "/scenarios/ch4/m2_elongation.toml",
                              test_dir());
}

// Each run of a sweep keeps its own copy of the scenario's input files (RUN/inputs/, named in
// its scenario.toml), and its resume recognises the run from that scenario.toml.
TEST(CheckpointResume, ASweepRunHoldsItsInputFilesAndResumesWithThem) {
  const fs::path dir = test_dir();
  // fig. 4.2's M2 cell, its disc (r² <= 100 about the centre of 60², id 1) drawn in a CSV.
  std::string layout;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 60; ++x) {
      const int dx = x - 30;
      const int dy = y - 30;
      layout += (x > 0 ? "," : "") + std::string(dx * dx + dy * dy <= 100 ? "1" : "0");
    }
    layout += "\n";
  }
  write_file(dir / "disc.csv", layout);
  std::string text = read_file(CELLMATRIX_SOURCE_DIR "/scenarios/ch4/m2_elongation.toml");
  const std::string disc = "type = \"disc\"\nkind = \"cell\"\narea = 317";
  const std::size_t at = text.find(disc);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, disc.size(), "type = \"image\"\nkind = \"cell\"\nfile = \"disc.csv\"");
  write_file(dir / "m2_image.toml", text);
  expect_killed_sweep_resumes((dir / "m2_image.toml").string(), dir);
  const fs::path run = dir / "s/runs/run_000000";
  EXPECT_EQ(read_file(run / "inputs" / "00_disc.csv"), layout);
  EXPECT_NE(read_file(run / "scenario.toml").find("file = 'inputs/00_disc.csv'"),
            std::string::npos);
}

}  // namespace
