// Hostile input (issue 15): each case was accepted, crashed, hung or wrapped around before, and
// is now bad input (exit 2) with one line naming the file or option, the line and the key, or a
// failure (exit 1) naming what failed; no run folder is left behind for bad input.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cellmatrix::cli_harness;  // NOLINT(google-build-using-namespace)

const fs::path kScenarios = fs::path(CELLMATRIX_SOURCE_DIR) / "scenarios";

// `validate` and `run` of `scenario` with `sets` both refuse it with exit 2 and a message
// containing `expected`, and the run leaves no folder.
void expect_bad_input(const fs::path& scenario, const std::vector<std::string>& sets,
                      const std::string& expected) {
  const fs::path dir = test_dir();
  std::vector<std::string> validate = {"validate", scenario.string()};
  std::vector<std::string> run = {"run",   scenario.string(),     "--quiet", "--mcs", "2",
                                  "--out", (dir / "run").string()};
  for (const std::string& set : sets) {
    validate.insert(validate.end(), {"--set", set});
    run.insert(run.end(), {"--set", set});
  }
  for (const auto& args : {validate, run}) {
    const Result r = run_cli(args, dir);
    EXPECT_EQ(r.status, 2) << describe(args, r);
    EXPECT_NE(r.err.find(expected), std::string::npos) << describe(args, r);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "run"));
}

const fs::path kSorting = kScenarios / "cpm/cell_sorting.toml";
const fs::path kNetwork = kScenarios / "ch2/network.toml";

TEST(Hardening, IntegersAreNotTruncatedTo32Bits) {
  // 2³² used to act as 0 (frozen_border) or 1 (an area of 2³² + 1).
  expect_bad_input(
      kNetwork, {"cpm.frozen_border=4294967296"},
      "'cpm.frozen_border' = 4294967296 is out of range [0, 2147483647] (unit: sites)");
  expect_bad_input(kSorting, {"init.0.count=4294967297"}, "'init.0.count' = 4294967297");
}

TEST(Hardening, InfiniteNumbersAreRefusedWithTheirUnit) {
  expect_bad_input(kNetwork, {"cpm.temperature=inf"},
                   "'cpm.temperature' = inf is not a finite number (unit: energy)");
  expect_bad_input(kNetwork, {"lattice.spacing=inf"}, "'lattice.spacing' = inf is not a finite");
  expect_bad_input(kNetwork, {"energy.area.lambda=inf"}, "'energy.area.lambda' = inf");
}

TEST(Hardening, PhysicalBoundsKeepEnergiesAndLoadsFinite) {
  expect_bad_input(kNetwork, {"substrate.youngs_modulus=1e308"},
                   "'substrate.youngs_modulus' = 1e+308 is out of range [0.001, 10000000000000] "
                   "(unit: Pa)");
  expect_bad_input(kNetwork, {"traction.traction=1e308"}, "'traction.traction' = 1e+308");
  expect_bad_input(kNetwork, {"energy.area.lambda=1e308"}, "'energy.area.lambda' = 1e+308");
  expect_bad_input(kNetwork, {"energy.durotaxis.lambda=1e308"},
                   "'energy.durotaxis.lambda' = 1e+308");
  expect_bad_input(kNetwork, {"cpm.temperature=1e308"}, "'cpm.temperature' = 1e+308");
}

// Found by the libFuzzer target: D = 1.5e-2 m²/s asked for 1.2e10 explicit sub-steps, a count
// that overflowed an int (undefined behaviour) before the stability check could refuse it.
TEST(Hardening, AFieldStepNeverNeedsUnboundedSubsteps) {
  const fs::path branching = kScenarios / "ch6/branching.toml";
  expect_bad_input(branching, {"fields.inhibitor.diffusion=1.5e-2"},
                   "'fields.inhibitor.diffusion' = 0.015 is out of range [0, 0.001] (unit: m²/s)");
  expect_bad_input(branching,
                   {"fields.inhibitor.diffusion=1e-3", "fields.inhibitor.on_unstable=substep"},
                   "forward-Euler sub-steps (more than 1e+06); use the implicit scheme");
}

TEST(Hardening, ANodalRunHasABoundedLength) {
  // 100000 min (69 days of embryo) was accepted and ran for minutes.
  const fs::path dir = test_dir();
  const std::string nodal = (kScenarios / "ch5/nodal.toml").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"validate", nodal, "--set", "nodal.t_end_min=100000"},
        std::vector<std::string>{"run", nodal, "--quiet", "--set", "nodal.t_end_min=100000",
                                 "--out", (dir / "run").string()}}) {
    const Result r = run_cli(args, dir);
    EXPECT_EQ(r.status, 2) << describe(args, r);
    EXPECT_NE(r.err.find("'nodal.t_end_min' = 100000 is out of range [0, 14400] (unit: min)"),
              std::string::npos)
        << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "run"));
}

TEST(Hardening, ARelativeAreaConstraintNeedsATargetArea) {
  // λ((a − A)/A)² with A = 0 made every energy nan and nothing moved.
  expect_bad_input(kNetwork, {"kinds.0.target_area=0"},
                   "(area_relative) divides by the target area, and kind 'endothelial' has "
                   "target_area = 0");
}

TEST(Hardening, ARunThatPlacesNoCellIsBadInput) {
  expect_bad_input(kNetwork, {"kinds.0.target_area=1e9"}, "the [[init]] tables placed no cell");
}

TEST(Hardening, AFrozenBorderThatLeavesNoFreeSiteIsBadInput) {
  expect_bad_input(kNetwork, {"cpm.frozen_border=150"},
                   "'cpm.frozen_border' = 150 sites leaves no free site on a 300×300 lattice "
                   "(at most 149)");
}

TEST(Hardening, ScatterThatCannotFitFailsFastWithTheCountPlaced) {
  // 100000 one-site seeds in 88804 sites: refused before any try.
  expect_bad_input(kNetwork, {"init.0.density=0", "init.0.count=100000"},
                   "cannot fit in its region of 88804 sites");
  // 20000 four-site seeds fit by area, not with the gaps between them: refused after a run
  // of misses (it took 1000 × count tries, minutes, before), with the number placed.
  expect_bad_input(kNetwork, {"init.0.density=0", "init.0.count=20000", "init.0.seed_area=4"},
                   "could place only ");
}

TEST(Hardening, MinusMcsAndSeedAreCheckedAsStrictlyAsTheFile) {
  const fs::path dir = test_dir();
  const fs::path file = dir / "bad_mcs.toml";
  std::string text = read_file(kSorting);
  const std::size_t at = text.find("\nmcs = ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at + 1, text.find('\n', at + 1) - at - 1, "mcs = -1");
  write_file(file, text);
  const int line = static_cast<int>(std::count(text.begin(), text.begin() + at, '\n')) + 2;
  // The file's own invalid value is an error even when --mcs replaces it.
  const Result r =
      run_cli({"run", file.string(), "--mcs", "3", "--out", (dir / "a").string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad_mcs.toml:" + std::to_string(line) +
                       ": 'simulation.mcs' = -1 is out of range"),
            std::string::npos)
      << r.err;
  // A bad --seed names --seed, not "--set: 'simulation.seed'".
  for (const char* seed : {"-1", "18446744073709551615", "1.5"}) {
    const Result s =
        run_cli({"run", kSorting.string(), "--seed", seed, "--out", (dir / "b").string()}, dir);
    EXPECT_EQ(s.status, 2) << seed;
    EXPECT_NE(s.err.find("--seed: must be a whole number in [0, 9223372036854775807]"),
              std::string::npos)
        << s.err;
    EXPECT_EQ(s.err.find("--set"), std::string::npos) << s.err;
  }
  EXPECT_FALSE(fs::exists(dir / "a"));
  EXPECT_FALSE(fs::exists(dir / "b"));
}

TEST(Hardening, ASolveThatDoesNotConvergeStopsTheRunNamingTheMcs) {
  // One multigrid cycle leaves a relative residual ≈ 0.07: that is not a displacement field.
  const fs::path dir = test_dir();
  const std::vector<std::string> args = {"run",
                                         kNetwork.string(),
                                         "--quiet",
                                         "--mcs",
                                         "3",
                                         "--out",
                                         (dir / "run").string(),
                                         "--set",
                                         "substrate.solver=multigrid",
                                         "--set",
                                         "substrate.max_iterations=1"};
  const Result r = run_cli(args, dir);
  EXPECT_EQ(r.status, 1) << describe(args, r);
  EXPECT_NE(r.err.find("MCS 0: the substrate solve (multigrid) did not converge: relative "
                       "residual"),
            std::string::npos)
      << r.err;
}

TEST(Hardening, RunsThatDoNotFitInMemoryAreRefusedBeforeAllocating) {
  // 46000² passed the lattice bounds and then aborted on std::bad_alloc.
  expect_bad_input(kNetwork, {"lattice.width=46000", "lattice.height=46000"},
                   "the run needs about ");
  // 2000² at 32 pixels per site passed validate and then needed a 12 GB frame (with
  // --max-memory 8G so the check does not depend on this machine's memory).
  const fs::path dir = test_dir();
  const fs::path layout = kScenarios / "cpm/network_layout.toml";
  const Result frames =
      run_cli({"validate", layout.string(), "--max-memory", "8G", "--set", "lattice.width=2000",
               "--set", "lattice.height=2000", "--set", "output.pixels_per_site=32"},
              dir);
  EXPECT_EQ(frames.status, 2);
  EXPECT_NE(frames.err.find("frames 24.6 GB), more than the 8.59 GB it may use; "
                            "'output.pixels_per_site' is the largest part"),
            std::string::npos)
      << frames.err;
  // The budget is --max-memory's: the 300² network with the direct solver needs ≈ 370 MB.
  const Result small = run_cli(
      {"validate", kNetwork.string(), "--max-memory", "100M", "--set", "substrate.solver=direct"},
      dir);
  EXPECT_EQ(small.status, 2);
  EXPECT_NE(small.err.find("'substrate.solver' is the largest part"), std::string::npos)
      << small.err;
  EXPECT_EQ(run_cli({"validate", kNetwork.string(), "--max-memory", "1G", "--set",
                     "substrate.solver=direct"},
                    dir)
                .status,
            0);
  const Result bad = run_cli({"validate", kNetwork.string(), "--max-memory", "1X"}, dir);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--max-memory: must be a size such as 8G"), std::string::npos) << bad.err;
}

// An [[init]] image of `file` on a 20 × 20 lattice.
fs::path image_scenario(const fs::path& dir, const std::string& file) {
  const fs::path scenario = dir / "image.toml";
  write_file(scenario,
             "[lattice]\nwidth = 20\nheight = 20\n[[kinds]]\nname = \"a\"\ntarget_area = 10\n"
             "[[init]]\ntype = \"image\"\nkind = \"a\"\nfile = \"" +
                 file + "\"\n");
  return scenario;
}

TEST(Hardening, InputFilesMustBeRegularFilesAndAreNotEchoed) {
  const fs::path dir = test_dir();
  // A device grew memory until killed; a FIFO blocked validate.
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& file : {std::string("/dev/zero"), fifo.string()}) {
    const Result r = run_cli({"validate", image_scenario(dir, file).string()}, dir);
    EXPECT_EQ(r.status, 2) << file;
    EXPECT_NE(r.err.find("image.toml:10: cannot read '" + file + "': it is not a regular file"),
              std::string::npos)
        << r.err;
  }
  const Result scenario = run_cli({"validate", fifo.string()}, dir);
  EXPECT_EQ(scenario.status, 2);
  EXPECT_NE(scenario.err.find("it is not a regular file"), std::string::npos) << scenario.err;
  // A CSV layout's bad field is quoted only as a short escaped excerpt.
  const fs::path csv = dir / "layout.csv";
  write_file(csv, "password=hunter2-very-long-secret-value\x01,0\n0,0\n");
  const Result secret = run_cli({"validate", image_scenario(dir, csv.string()).string()}, dir);
  EXPECT_EQ(secret.status, 2);
  EXPECT_NE(secret.err.find("'password=hunter2-very-lo…'"), std::string::npos) << secret.err;
  EXPECT_EQ(secret.err.find("secret"), std::string::npos) << secret.err;
}

TEST(Hardening, APngHeaderIsCheckedBeforeItsPixelsAreDecoded) {
  // A 100 000 × 100 000 greyscale header in a file of a hundred bytes.
  const fs::path dir = test_dir();
  const fs::path png = dir / "huge.png";
  const std::string signature = "\x89PNG\r\n\x1a\n";
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    const auto crc = static_cast<std::uint32_t>(
        ::crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
    return be32(static_cast<std::uint32_t>(data.size())) + body + be32(crc);
  };
  const std::string header = be32(100000) + be32(100000) + std::string("\x08\x00\x00\x00\x00", 5);
  // png_read_info reads up to the first image data chunk: a little compressed data.
  uLongf packed_size = compressBound(100);
  std::string packed(packed_size, '\0');
  const std::string zeros(100, '\0');
  ASSERT_EQ(::compress(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                       reinterpret_cast<const Bytef*>(zeros.data()), 100),
            Z_OK);
  packed.resize(packed_size);
  write_file(png, signature + chunk("IHDR", header) + chunk("IDAT", packed) + chunk("IEND", ""));
  const Result r = run_cli({"validate", image_scenario(dir, png.string()).string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("huge.png' is 100000×100000, the lattice is 20×20"), std::string::npos)
      << r.err;
}

// A 40 × 40 cell-sorting run of `mcs` MCS into `out`, with `extra` arguments.
std::vector<std::string> sorting_run(const fs::path& out, int mcs,
                                     const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"run",
                                   kSorting.string(),
                                   "--quiet",
                                   "--mcs",
                                   std::to_string(mcs),
                                   "--out",
                                   out.string(),
                                   "--set",
                                   "lattice.width=40",
                                   "--set",
                                   "lattice.height=40",
                                   "--set",
                                   "init.0.count=12",
                                   "--set",
                                   "output.frame_every=1"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(RunFolder, ANewRunRefusesAFolderThatHoldsAnythingUnlessOverwrite) {
  const fs::path dir = test_dir();
  const fs::path out = dir / "run";
  ASSERT_EQ(run_cli(sorting_run(out, 6), dir).status, 0);
  const std::string first = read_file(out / "cells.csv");
  // A second run into it: refused, nothing touched (it used to overwrite summary.json and
  // cells.csv and leave the first run's frames beside the new ones).
  const Result again = run_cli(sorting_run(out, 2), dir);
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("the run folder is not empty; use another --out, or --overwrite"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(read_file(out / "cells.csv"), first);
  EXPECT_TRUE(fs::exists(out / "frames" / "mcs_000006.png"));
  // --overwrite empties it first: no frame of the first run is left.
  ASSERT_EQ(run_cli(sorting_run(out, 2, {"--overwrite"}), dir).status, 0);
  EXPECT_FALSE(fs::exists(out / "frames" / "mcs_000006.png"));
  EXPECT_TRUE(fs::exists(out / "frames" / "mcs_000002.png"));
  EXPECT_FALSE(fs::exists(out / "run.lock"));  // the lock goes with the run
  // ...but only a run folder: a folder without scenario.toml keeps its files.
  const fs::path other = dir / "notes";
  fs::create_directories(other);
  write_file(other / "thesis.txt", "mine");
  const Result refused = run_cli(sorting_run(other, 2, {"--overwrite"}), dir);
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("--overwrite empties only a run folder"), std::string::npos);
  EXPECT_EQ(read_file(other / "thesis.txt"), "mine");
}

TEST(RunFolder, ResumeIsLockedVerifiedFirstAndRefusesLinks) {
  const fs::path dir = test_dir();
  const fs::path out = dir / "run";
  // SIGTERM stops the run after an MCS with its files whole (exit 130), the checkpoint kept.
  const std::vector<std::string> args =
      sorting_run(out, 100000, {"--checkpoint-every", "3", "--set", "output.frame_every=0"});
  std::vector<std::string> argv = args;
  argv.insert(argv.begin(), kBinary);
  const pid_t pid = start(argv, dir, "long");
  for (int i = 0; i < 600 && !fs::exists(out / "checkpoint.bin"); ++i) ::usleep(50000);
  ASSERT_TRUE(fs::exists(out / "checkpoint.bin"));
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait_for(pid), 130) << read_file(dir / "long.err");
  EXPECT_NE(read_file(dir / "long.err").find("interrupted by signal 15 after MCS"),
            std::string::npos);
  const std::string partial = read_file(out / "cells.csv.partial");
  // A leftover temporary file of a killed writer is removed when the folder is used again.
  write_file(out / "frames.tmp.12345", "half");
  // Another process holds the lock: refused.
  {
    const int fd = ::open((out / "run.lock").c_str(), O_RDWR | O_CREAT, 0666);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const Result locked = run_cli({"run", "--resume", out.string(), "--quiet"}, dir);
    EXPECT_EQ(locked.status, 2);
    EXPECT_NE(locked.err.find("in use by another cellmatrix process"), std::string::npos)
        << locked.err;
    ::close(fd);
  }
  // A corrupt checkpoint is refused before anything is written: cells.csv.partial used to be
  // rewritten to its header, so the good checkpoint could no longer resume it.
  const std::string good = read_file(out / "checkpoint.bin");
  std::string bad = good;
  bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 0x5a);
  write_file(out / "checkpoint.bin", bad);
  const Result corrupt = run_cli({"run", "--resume", out.string(), "--quiet"}, dir);
  EXPECT_NE(corrupt.status, 0);
  EXPECT_EQ(read_file(out / "cells.csv.partial"), partial);
  write_file(out / "checkpoint.bin", good);
  // A symbolic link inside the folder is refused (frames would be written through it).
  fs::create_directory_symlink(dir, out / "frames_link");
  const Result linked = run_cli({"run", "--resume", out.string(), "--quiet"}, dir);
  EXPECT_EQ(linked.status, 2);
  EXPECT_NE(linked.err.find("is a symbolic link inside the run folder"), std::string::npos)
      << linked.err;
  fs::remove(out / "frames_link");
  EXPECT_EQ(read_file(out / "cells.csv.partial"), partial);
  // The good checkpoint still resumes (interrupted again, as the run is long).
  const pid_t resumed = start({kBinary, "run", "--resume", out.string(), "--quiet"}, dir, "resume");
  // Stopped once it has added rows (under the sanitizers the start alone takes seconds).
  for (int i = 0; i < 1200 && read_file(out / "cells.csv.partial").size() <= partial.size(); ++i) {
    ::usleep(50000);
  }
  ::kill(resumed, SIGTERM);
  EXPECT_EQ(wait_for(resumed), 130) << read_file(dir / "resume.err");
  EXPECT_FALSE(fs::exists(out / "frames.tmp.12345"));
  EXPECT_GT(read_file(out / "cells.csv.partial").size(), partial.size());
}

// A run's input files are copied into RUN/inputs/ and its scenario.toml names the copies, so
// the folder reruns from anywhere (a relative image path used to break reruns, resumes and
// analyses from the run's own scenario.toml).
TEST(RunFolder, InputFilesAreCopiedSoTheRunFolderIsSelfContained) {
  const fs::path dir = test_dir();
  fs::create_directories(dir / "scenario");
  write_file(dir / "scenario" / "layout.csv", "1,1,0\n1,1,0\n0,0,2\n");
  write_file(dir / "scenario" / "img.toml",
             "[lattice]\nwidth = 3\nheight = 3\n[[kinds]]\nname = \"a\"\ntarget_area = 2\n"
             "[energy.adhesion]\nJ = {\"a:medium\" = 1, \"a:a\" = 1}\n[[init]]\n"
             "type = \"image\"\nkind = \"a\"\nfile = \"layout.csv\"\n[output]\ncells_every = 1\n"
             "frame_every = 0\n");
  ASSERT_EQ(run_cli({"run", (dir / "scenario" / "img.toml").string(), "--mcs", "3", "--quiet",
                     "--out", (dir / "first").string()},
                    dir)
                .status,
            0);
  EXPECT_EQ(read_file(dir / "first" / "inputs" / "00_layout.csv"),
            read_file(dir / "scenario" / "layout.csv"));
  EXPECT_NE(read_file(dir / "first" / "scenario.toml").find("file = 'inputs/00_layout.csv'"),
            std::string::npos);
  // With the original gone: the run folder's scenario.toml reruns it alike.
  fs::remove_all(dir / "scenario");
  const Result again = run_cli({"run", (dir / "first" / "scenario.toml").string(), "--quiet",
                                "--out", (dir / "second").string()},
                               dir);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(read_file(dir / "second" / "cells.csv"), read_file(dir / "first" / "cells.csv"));
}

TEST(Sweep, FailedRunsAreListedAndNoOutputsLineIsPrinted) {
  const fs::path dir = test_dir();
  // The first point converges; the second (one multigrid iteration) cannot, so its run fails.
  const Result r =
      run_cli({"sweep", kNetwork.string(), "--vary", "substrate.max_iterations=1000,1", "--mcs",
               "1", "--jobs", "1", "--quiet", "--out", (dir / "sweep").string(), "--set",
               "substrate.solver=multigrid", "--set", "lattice.width=60", "--set",
               "lattice.height=60", "--set", "output.frame_every=0"},
              dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out.find("outputs:"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("1 of 2 runs failed: run_000001"), std::string::npos) << r.err;
}

}  // namespace
