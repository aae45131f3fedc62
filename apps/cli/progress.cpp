#include "progress.hpp"

#include <unistd.h>

#include <cctype>
#include <cstdio>

namespace cellmatrix::cli {
namespace {

double seconds_between(std::chrono::steady_clock::time_point a,
                       std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Decimals of a rate: slow rates (a sweep's runs/s, a large coupled run's MCS/s) would read 0.
int rate_digits(double rate) {
  return rate < 10 ? 2 : 0;
}

// The plain lines start with the unit in lower case: "mcs 10/100 ...", "runs 3/8 ...".
std::string lower_case(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

}  // namespace

Progress::Progress(std::int64_t total_mcs, bool quiet, const char* unit)
    : total_(total_mcs),
      quiet_(quiet),
      unit_(unit),
      line_label_(lower_case(unit)),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

void Progress::update(std::int64_t done) {
  if (quiet_ || total_ <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = seconds_between(start_, now);
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  if (terminal_) {
    if (done < total_ && seconds_between(last_draw_, now) < 0.1) return;
    last_draw_ = now;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / total_);
    std::fprintf(stderr, "\r[%.*s%*s] %lld/%lld %s  %.*f %s/s  ETA %.0f s ", filled,
                 "##############################", kWidth - filled, "",
                 static_cast<long long>(done), static_cast<long long>(total_), unit_,
                 rate_digits(rate), rate, unit_, eta);
    std::fflush(stderr);
    return;
  }
  if (done < next_line_at_ && done < total_) return;
  next_line_at_ = done + std::max<std::int64_t>(1, total_ / 10);
  std::fprintf(stderr, "%s %lld/%lld  %.*f %s/s  ETA %.0f s\n", line_label_.c_str(),
               static_cast<long long>(done), static_cast<long long>(total_), rate_digits(rate),
               rate, unit_, eta);
}

void Progress::finish() {
  if (!quiet_ && terminal_ && total_ > 0) std::fprintf(stderr, "\n");
}

}  // namespace cellmatrix::cli
