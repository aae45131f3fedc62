// Progress reporting on stderr: a redrawn bar on a terminal (count, rate, ETA), plain lines
// every ~10 % otherwise (logs, CI). The unit is MCS for a run, "runs" for a sweep.
//
// The rate is measured over a moving window (the last ~10 s), and the first step is left out
// of it once a second one is done: the first MCS carries one-off set-up (a factorisation, the
// first solve) that would otherwise dominate the ETA of the whole run. A resumed run counts
// from the MCS it resumes at: "mcs 11600/20000", the rate and ETA over what is left.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <functional>
#include <string>

namespace cellmatrix::cli {

using ProgressClock = std::function<std::chrono::steady_clock::time_point()>;

// Where the reports go (tests substitute all three).
struct ProgressOutput {
  std::FILE* stream = stderr;
  bool terminal = false;  // redraw one line (a bar) instead of printing lines
  ProgressClock clock = [] { return std::chrono::steady_clock::now(); };
};

class Progress {
 public:
  // Counts from `first` (done before this process: the MCS a run resumes at) to `total`;
  // update() takes the count done so far, `first` included. Quiet: prints nothing.
  Progress(std::int64_t first, std::int64_t total, bool quiet, const char* unit = "MCS");
  Progress(std::int64_t first, std::int64_t total, ProgressOutput output, const char* unit = "MCS");
  void update(std::int64_t done);
  void finish();

  // Units per second over the window, 0 before the first step; seconds left at that rate.
  double rate() const;
  double eta_seconds() const;

 private:
  struct Sample {
    std::chrono::steady_clock::time_point at;
    std::int64_t done;
  };
  void record(std::chrono::steady_clock::time_point now, std::int64_t done);
  void print(std::int64_t done);

  std::int64_t first_;
  std::int64_t total_;
  bool quiet_;
  const char* unit_;
  std::string line_label_;
  ProgressOutput output_;
  std::deque<Sample> window_;
  std::int64_t done_;
  std::chrono::steady_clock::time_point last_draw_;
  std::int64_t next_line_at_;
};

}  // namespace cellmatrix::cli
