// `cellmatrix movie DIR`: a movie of a run's PNG frames (frames/mcs_NNNNNN.png), encoded by
// ffmpeg (Debian package ffmpeg). MP4 (H.264, yuv420p, any player and browser) or GIF.
//   - a run folder → RUN_DIR/movie.mp4 (or --out);
//   - a sweep folder → one movie per finished run (RUN_DIR/movie.mp4), or with --tile the
//     chosen runs side by side in one movie (SWEEP_DIR/movie.mp4), as long as the shortest.
// The frames are linked, renumbered 0, 1, 2 ..., into a scratch folder (their MCS need not be
// consecutive); the movie is written to a temporary name and renamed when ffmpeg succeeded, so
// an interrupted encode leaves no half movie. Frames larger than the encoder's comfortable
// size are scaled down to fit 4096 × 4096, and padded to even sizes (yuv420p needs them).
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cellmatrix/io/mcs_files.hpp"
#include "commands.hpp"

extern char** environ;

namespace cellmatrix::cli {
namespace {

namespace fs = std::filesystem;

// ffmpeg on PATH, or nothing.
std::optional<fs::path> find_ffmpeg() {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / "ffmpeg";
    if (end > start && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

// frames/mcs_NNNNNN.png of a run, in MCS order.
std::vector<fs::path> run_frames(const fs::path& run) {
  std::vector<fs::path> frames;
  for (const auto& [mcs, path] : files_by_mcs(run / "frames", "png")) frames.push_back(path);
  if (frames.empty()) {
    throw CommandError(
        2, run.string() + ": no frames (frames/mcs_*.png); run with output.frame_every > 0");
  }
  return frames;
}

// Width and height of a PNG from its IHDR chunk.
std::pair<int, int> png_size(const fs::path& png) {
  std::ifstream in(png, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  if (!in || std::memcmp(header + 12, "IHDR", 4) != 0) {
    throw CommandError(2, png.string() + ": not a PNG image");
  }
  auto be32 = [&](int at) {
    return (header[at] << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) | header[at + 3];
  };
  return {be32(16), be32(20)};
}

// A scratch folder removed on destruction.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "cellmatrix-movie-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw CommandError(1, "cannot create a scratch folder: " + std::string(std::strerror(errno)));
    }
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Links the frames as SCRATCH/NAME/000000.png, 000001.png, ...; returns the ffmpeg pattern.
std::string link_frames(const std::vector<fs::path>& frames, const fs::path& scratch,
                        const std::string& name) {
  const fs::path folder = scratch / name;
  fs::create_directories(folder);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    char file[32];
    std::snprintf(file, sizeof file, "%06zu.png", i);
    fs::create_symlink(fs::absolute(frames[i]), folder / file);
  }
  return (folder / "%06d.png").string();
}

int run_ffmpeg(const fs::path& ffmpeg, std::vector<std::string> args) {
  args.insert(args.begin(), ffmpeg.string());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (const int failed = posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ);
      failed != 0) {
    throw CommandError(1, "cannot start " + ffmpeg.string() + ": " + std::strerror(failed));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw CommandError(1, "waitpid: " + std::string(std::strerror(errno)));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool is_gif(const MovieOptions& options, const fs::path& out) {
  if (!options.format.empty()) return options.format == "gif";
  return out.extension() == ".gif";
}

// The filter that makes a frame encodable: at most 4096 on a side, even sizes.
const char* kFitFilter =
    "scale='min(4096,iw)':'min(4096,ih)':force_original_aspect_ratio=decrease,"
    "pad=ceil(iw/2)*2:ceil(ih/2)*2";

// Encodes the inputs (one frame pattern each; several are tiled in a grid) into `out`.
void encode(const fs::path& ffmpeg, const std::vector<std::string>& patterns,
            std::pair<int, int> tile_size, const fs::path& out, const MovieOptions& options) {
  std::vector<std::string> args{"-hide_banner", "-loglevel", "error", "-nostdin", "-y"};
  char fps[32];
  std::snprintf(fps, sizeof fps, "%g", options.fps);
  for (const std::string& pattern : patterns) {
    args.insert(args.end(), {"-framerate", fps, "-i", pattern});
  }
  std::string filter;
  if (patterns.size() == 1) {
    filter = std::string("[0:v]") + kFitFilter + "[fit]";
  } else {
    // Every tile at the first run's frame size, in a grid of ceil(sqrt(n)) columns.
    const int n = static_cast<int>(patterns.size());
    const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    std::string layout;
    for (int i = 0; i < n; ++i) {
      filter += "[" + std::to_string(i) + ":v]scale=" + std::to_string(tile_size.first) + ":" +
                std::to_string(tile_size.second) + "[t" + std::to_string(i) + "];";
      if (i > 0) layout += "|";
      layout += std::to_string((i % columns) * tile_size.first) + "_" +
                std::to_string((i / columns) * tile_size.second);
    }
    for (int i = 0; i < n; ++i) filter += "[t" + std::to_string(i) + "]";
    filter += "xstack=inputs=" + std::to_string(n) + ":layout=" + layout +
              ":fill=white:shortest=1," + kFitFilter + "[fit]";
  }
  const fs::path partial = out.string() + ".partial";
  // ffmpeg follows links: whatever a killed attempt (or anyone) left at the partial name,
  // a link included, is removed (not followed) so that ffmpeg creates a new file.
  fs::remove(partial);
  if (is_gif(options, out)) {
    filter += ";[fit]split[a][b];[a]palettegen[palette];[b][palette]paletteuse[movie]";
    args.insert(args.end(),
                {"-filter_complex", filter, "-map", "[movie]", "-f", "gif", partial.string()});
  } else {
    args.insert(args.end(),
                {"-filter_complex", filter, "-map", "[fit]", "-c:v", "libx264", "-pix_fmt",
                 "yuv420p", "-movflags", "+faststart", "-f", "mp4", partial.string()});
  }
  const int status = run_ffmpeg(ffmpeg, args);
  if (status != 0) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw CommandError(
        1, "ffmpeg failed (exit " + std::to_string(status) + ") making " + out.string());
  }
  fs::rename(partial, out);
}

std::string default_name(const MovieOptions& options) {
  return options.format == "gif" ? "movie.gif" : "movie.mp4";
}

// The run folders of a sweep folder: the finished ones, or the chosen ones for --tile.
std::vector<fs::path> sweep_runs(const fs::path& sweep, const std::vector<int>& chosen) {
  std::vector<fs::path> runs;
  if (!chosen.empty()) {
    for (int number : chosen) {
      char name[32];
      std::snprintf(name, sizeof name, "run_%06d", number);
      const fs::path run = sweep / "runs" / name;
      if (!fs::is_directory(run)) {
        throw CommandError(
            2, sweep.string() + ": no run " + std::to_string(number) + " (" + run.string() + ")");
      }
      runs.push_back(run);
    }
    return runs;
  }
  if (fs::is_directory(sweep / "runs")) {
    for (const auto& entry : fs::directory_iterator(sweep / "runs")) {
      if (fs::exists(entry.path() / "summary.json")) runs.push_back(entry.path());
    }
  }
  std::sort(runs.begin(), runs.end());
  if (runs.empty()) throw CommandError(2, sweep.string() + ": no finished run to make a movie of");
  return runs;
}

void make_movies(const MovieOptions& options) {
  if (!(options.fps > 0 && options.fps <= 240)) {
    throw CommandError(2, "--fps must be in (0, 240], not " + std::to_string(options.fps));
  }
  if (!options.format.empty() && options.format != "mp4" && options.format != "gif") {
    throw CommandError(2, "--format must be mp4 or gif, not '" + options.format + "'");
  }
  const fs::path dir = options.dir;
  const bool sweep = fs::exists(dir / "runs.csv");
  if (!sweep && !fs::exists(dir / "scenario.toml")) {
    throw CommandError(2, dir.string() +
                              ": neither a run folder (scenario.toml) nor a sweep "
                              "folder (runs.csv)");
  }
  if (!options.tile.empty() && !sweep) throw CommandError(2, "--tile needs a sweep folder");
  const std::optional<fs::path> ffmpeg = find_ffmpeg();
  if (!ffmpeg) {
    throw CommandError(1,
                       "`cellmatrix movie` needs ffmpeg, which is not on PATH (Debian package "
                       "ffmpeg: apt-get install ffmpeg)");
  }
  ScratchDir scratch;
  const auto one_movie = [&](const std::vector<fs::path>& runs, const fs::path& out) {
    std::vector<std::string> patterns;
    std::pair<int, int> tile_size{0, 0};
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::vector<fs::path> frames = run_frames(runs[i]);
      if (i == 0) tile_size = png_size(frames.front());
      patterns.push_back(link_frames(frames, scratch.path(), "run" + std::to_string(i)));
    }
    encode(*ffmpeg, patterns, tile_size, out, options);
    std::printf("%s\n", out.string().c_str());
  };
  if (!sweep) {
    one_movie({dir}, options.out.empty() ? dir / default_name(options) : fs::path(options.out));
    return;
  }
  const std::vector<fs::path> runs = sweep_runs(dir, options.tile);
  if (!options.tile.empty()) {
    one_movie(runs, options.out.empty() ? dir / default_name(options) : fs::path(options.out));
    return;
  }
  if (!options.out.empty()) {
    throw CommandError(2,
                       "--out names one movie: give --tile RUNS for a sweep folder, or each "
                       "run gets RUN_DIR/" +
                           default_name(options));
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    one_movie({runs[i]}, runs[i] / default_name(options));
    fs::remove_all(scratch.path() / "run0");
  }
}

}  // namespace

int movie_command(const MovieOptions& options) {
  try {
    make_movies(options);
    return 0;
  } catch (const CommandError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return e.status;
  } catch (const fs::filesystem_error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace cellmatrix::cli
