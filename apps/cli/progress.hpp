// Progress reporting on stderr: a redrawn bar on a terminal (MCS, MCS/s, ETA), plain lines
// every ~10 % otherwise (logs, CI). The unit is MCS for a run, "runs" for a sweep.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace cellmatrix::cli {

class Progress {
 public:
  Progress(std::int64_t total_mcs, bool quiet, const char* unit = "MCS");
  void update(std::int64_t done_mcs);
  void finish();

 private:
  std::int64_t total_;
  bool quiet_;
  const char* unit_;
  std::string line_label_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::int64_t next_line_at_ = 0;
};

}  // namespace cellmatrix::cli
