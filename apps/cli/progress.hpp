// Progress reporting on stderr: a redrawn bar on a terminal (MCS, MCS/s, ETA), plain lines
// every ~10 % otherwise (logs, CI).
#pragma once

#include <chrono>
#include <cstdint>

namespace cellmatrix::cli {

class Progress {
 public:
  Progress(std::int64_t total_mcs, bool quiet);
  void update(std::int64_t done_mcs);
  void finish();

 private:
  std::int64_t total_;
  bool quiet_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::int64_t next_line_at_ = 0;
};

}  // namespace cellmatrix::cli
