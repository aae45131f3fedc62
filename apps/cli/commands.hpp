// The CLI's commands. Each returns the process exit status: 0 success, 2 bad input
// (scenario errors are printed as one line `error: FILE:LINE: message`), 1 other failures.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cellmatrix::cli {

// A failure a command reports as one line `error: <what>` with its exit status (2 bad
// input, 1 other).
struct CommandError : std::runtime_error {
  CommandError(int status, const std::string& message)
      : std::runtime_error(message), status(status) {}
  int status;
};

struct RunOptions {
  std::string scenario;  // empty: the built-in default
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  std::optional<std::int64_t> mcs;
  std::string out;  // run folder; empty: runs/<scenario name>
  bool quiet = false;
  std::int64_t checkpoint_every = 0;  // > 0: RUN_DIR/checkpoint.bin every K MCS
  std::string resume;                 // non-empty: continue this run folder from its checkpoint
  bool overwrite = false;             // an existing run folder at `out` is emptied first
};

int run_command(const RunOptions& options);
int validate_command(const std::string& scenario, const std::vector<std::string>& overrides);
int describe_command(const std::string& type);

// `analyze RUN_DIR` (analyze_command.cpp): the measures of a run folder's saved lattices into
// analysis.csv (the columns of metrics.csv) and analysis.json (the series' measures).
struct AnalyzeOptions {
  std::string run_dir;
  std::vector<std::string> measures;  // empty: the scenario's output.metrics, without H_cum
  std::string out;                    // analysis.csv path (analysis.json beside it); empty: RUN_DIR
  bool tracks_only = false;           // analysis.json from cells.csv/metrics.csv, no frames
};
int analyze_command(const AnalyzeOptions& options);

// `movie DIR` (movie_command.cpp): the run's frames as an MP4 or GIF through ffmpeg; a sweep
// folder gives one movie per run, or with `tile` the chosen runs side by side.
struct MovieOptions {
  std::string dir;     // a run folder or a sweep folder
  std::string out;     // the movie; empty: DIR/movie.mp4 (movie.gif for --format gif)
  std::string format;  // "mp4" | "gif"; empty: from the --out extension, else mp4
  double fps = 10.0;
  std::vector<int> tile;  // sweep: the runs to tile into one movie
};
int movie_command(const MovieOptions& options);

// `report DIR` (report_command.cpp): DIR/report.html, one self-contained page of a run (frames,
// movie, time series, parameters, timings, provenance) or of a sweep (every summary measure
// against the varied key, mean ± SD and n).
struct ReportOptions {
  std::string dir;
  std::string out;  // empty: DIR/report.html
};
int report_command(const ReportOptions& options);

// Nodal scenarios (a [nodal] table, thesis ch. 5; nodal_command.cpp). --seed and --mcs are
// refused (exit 2): the model is deterministic and runs for nodal.t_end_min.
bool is_nodal_scenario(const std::string& file);  // false for "" (the built-in default)
int nodal_run_command(const RunOptions& options);
int nodal_validate_command(const std::string& scenario, const std::vector<std::string>& overrides);

}  // namespace cellmatrix::cli
