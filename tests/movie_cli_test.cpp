// `cellmatrix movie` end to end: the real binary and the real ffmpeg (Debian package ffmpeg,
// installed by scripts/install-deps.sh), movies checked with ffprobe for codec, size and
// frame count.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cellmatrix::cli_harness;  // NOLINT(google-build-using-namespace)

const fs::path kCellSorting = fs::path(CELLMATRIX_SOURCE_DIR) / "scenarios/cpm/cell_sorting.toml";

// Cell sorting on 41 × 41 sites (an odd frame size) for 20 MCS, a frame every 5 MCS: 5 frames.
std::vector<std::string> small_run(const fs::path& out) {
  return {"run",
          kCellSorting.string(),
          "--quiet",
          "--mcs",
          "20",
          "--out",
          out.string(),
          "--set",
          "lattice.width=41",
          "--set",
          "lattice.height=41",
          "--set",
          "init.0.count=12",
          "--set",
          "output.frame_every=5"};
}

void run_ok(const std::vector<std::string>& args, const fs::path& dir) {
  const Result r = run_cli(args, dir);
  ASSERT_EQ(r.status, 0) << describe(args, r);
}

struct Probe {
  std::string codec;
  int width = 0;
  int height = 0;
  int frames = 0;
};

// ffprobe's view of the first video stream (frames counted by decoding).
Probe probe(const fs::path& movie, const fs::path& dir) {
  const Result r =
      run_program({"/usr/bin/ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                   "-show_entries", "stream=codec_name,width,height,nb_read_frames", "-of",
                   "csv=p=0", movie.string()},
                  dir);
  EXPECT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> f = fields_of(lines_of(r.out).at(0));
  EXPECT_EQ(f.size(), 4u) << r.out;
  if (f.size() != 4) return {};
  return {f[0], std::stoi(f[1]), std::stoi(f[2]), std::stoi(f[3])};
}

std::pair<int, int> png_size(const fs::path& png) {
  const std::string bytes = read_file(png);
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) |
           (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) |
           static_cast<unsigned char>(bytes[at + 3]);
  };
  return {be32(16), be32(20)};
}

int even_up(int n) {
  return n + (n % 2);
}

TEST(Movie, ARunGivesAnH264MovieOfEveryFrameAtAnEvenSize) {
  const fs::path dir = test_dir();
  run_ok(small_run(dir / "run"), dir);
  const Result r = run_cli({"movie", (dir / "run").string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path movie = dir / "run" / "movie.mp4";
  EXPECT_NE(r.out.find(movie.string()), std::string::npos) << r.out;
  const auto [w, h] = png_size(dir / "run" / "frames" / "mcs_000000.png");
  const Probe p = probe(movie, dir);
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.frames, 5);  // MCS 0, 5, 10, 15, 20
  EXPECT_EQ(p.width, even_up(w));
  EXPECT_EQ(p.height, even_up(h));
  EXPECT_TRUE(leftover_temp_files(dir / "run").empty());
}

TEST(Movie, AGifOnRequest) {
  const fs::path dir = test_dir();
  run_ok(small_run(dir / "run"), dir);
  const fs::path gif = dir / "small.gif";
  const Result r =
      run_cli({"movie", (dir / "run").string(), "--out", gif.string(), "--fps", "4"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_file(gif).substr(0, 6), "GIF89a");
  EXPECT_EQ(probe(gif, dir).frames, 5);
}

// ffmpeg writes through links, so a link left at the partial name is removed, not followed.
TEST(Movie, ALinkAtThePartialNameIsNotWrittenThrough) {
  const fs::path dir = test_dir();
  run_ok(small_run(dir / "run"), dir);
  write_file(dir / "precious.txt", "precious");
  fs::create_symlink(dir / "precious.txt", dir / "run" / "movie.gif.partial");
  const Result r = run_cli({"movie", (dir / "run").string(), "--format", "gif"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_file(dir / "precious.txt"), "precious");
  EXPECT_EQ(read_file(dir / "run" / "movie.gif").substr(0, 6), "GIF89a");
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir / "run" / "movie.gif.partial")));
}

TEST(Movie, ASweepGivesAMoviePerRunOrOneTiledMovie) {
  const fs::path dir = test_dir();
  const std::vector<std::string> sweep{"sweep",
                                       kCellSorting.string(),
                                       "--vary",
                                       "cpm.temperature=2,8",
                                       "--mcs",
                                       "10",
                                       "--jobs",
                                       "1",
                                       "--quiet",
                                       "--out",
                                       (dir / "sweep").string(),
                                       "--set",
                                       "lattice.width=40",
                                       "--set",
                                       "lattice.height=40",
                                       "--set",
                                       "init.0.count=12",
                                       "--set",
                                       "output.frame_every=5"};
  run_ok(sweep, dir);
  const Result each = run_cli({"movie", (dir / "sweep").string()}, dir);
  ASSERT_EQ(each.status, 0) << each.err;
  for (const char* run : {"run_000000", "run_000001"}) {
    EXPECT_EQ(probe(dir / "sweep" / "runs" / run / "movie.mp4", dir).frames, 3);
  }
  const Result tiled = run_cli({"movie", (dir / "sweep").string(), "--tile", "0,1"}, dir);
  ASSERT_EQ(tiled.status, 0) << tiled.err;
  const auto [w, h] = png_size(dir / "sweep" / "runs" / "run_000000" / "frames" / "mcs_000000.png");
  const Probe p = probe(dir / "sweep" / "movie.mp4", dir);
  EXPECT_EQ(p.frames, 3);
  EXPECT_EQ(p.width, even_up(2 * w));  // two tiles side by side
  EXPECT_EQ(p.height, even_up(h));
  const Result missing = run_cli({"movie", (dir / "sweep").string(), "--tile", "0,7"}, dir);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("no run 7"), std::string::npos) << missing.err;
}

TEST(Movie, WithoutFfmpegOrFramesTheErrorSaysWhatIsMissing) {
  const fs::path dir = test_dir();
  run_ok(small_run(dir / "run"), dir);
  const Result no_ffmpeg =
      run_cli({"movie", (dir / "run").string()}, dir, {"PATH=" + (dir / "empty").string()});
  EXPECT_EQ(no_ffmpeg.status, 1);
  EXPECT_NE(no_ffmpeg.err.find("apt-get install ffmpeg"), std::string::npos) << no_ffmpeg.err;
  EXPECT_FALSE(fs::exists(dir / "run" / "movie.mp4"));
  fs::remove_all(dir / "run" / "frames");
  const Result no_frames = run_cli({"movie", (dir / "run").string()}, dir);
  EXPECT_EQ(no_frames.status, 2);
  EXPECT_NE(no_frames.err.find("output.frame_every"), std::string::npos) << no_frames.err;
  const Result not_a_run = run_cli({"movie", dir.string()}, dir);
  EXPECT_EQ(not_a_run.status, 2);
  EXPECT_NE(not_a_run.err.find("neither a run folder"), std::string::npos) << not_a_run.err;
}

}  // namespace
