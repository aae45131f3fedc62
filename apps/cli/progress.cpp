#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>

namespace cellmatrix::cli {
namespace {

// The rate is measured over about this long (seconds).
constexpr double kWindowSeconds = 10.0;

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

ProgressOutput standard_error() {
  ProgressOutput output;
  output.terminal = isatty(STDERR_FILENO) != 0;
  return output;
}

}  // namespace

Progress::Progress(std::int64_t first, std::int64_t total, bool quiet, const char* unit)
    : Progress(first, total, standard_error(), unit) {
  quiet_ = quiet;
}

Progress::Progress(std::int64_t first, std::int64_t total, ProgressOutput output, const char* unit)
    : first_(std::min(first, total)),
      total_(total),
      quiet_(false),
      unit_(unit),
      line_label_(lower_case(unit)),
      output_(std::move(output)),
      done_(first_),
      last_draw_(output_.clock()),
      next_line_at_(first_) {
  window_.push_back({last_draw_, first_});
}

void Progress::record(std::chrono::steady_clock::time_point now, std::int64_t done) {
  done_ = done;
  window_.push_back({now, done});
  // The first step's one-off set-up leaves the window once a second step is done.
  if (window_.size() > 2 && window_.front().done == first_ && window_[1].done == first_ + 1) {
    window_.pop_front();
  }
  // Keep the oldest sample within the window (and at least one before the newest).
  while (window_.size() > 2 && seconds_between(window_[1].at, now) >= kWindowSeconds) {
    window_.pop_front();
  }
}

double Progress::rate() const {
  if (window_.size() < 2) return 0.0;
  const double seconds = seconds_between(window_.front().at, window_.back().at);
  const auto steps = static_cast<double>(window_.back().done - window_.front().done);
  return seconds > 0 ? steps / seconds : 0.0;
}

double Progress::eta_seconds() const {
  const double r = rate();
  return r > 0 ? static_cast<double>(total_ - done_) / r : 0.0;
}

void Progress::update(std::int64_t done) {
  if (total_ <= first_) return;
  record(output_.clock(), std::clamp(done, first_, total_));
  if (!quiet_) print(done_);
}

void Progress::print(std::int64_t done) {
  const auto now = window_.back().at;
  if (output_.terminal) {
    if (done < total_ && seconds_between(last_draw_, now) < 0.1) return;
    last_draw_ = now;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / total_);
    std::fprintf(output_.stream, "\r[%.*s%*s] %lld/%lld %s  %.*f %s/s  ETA %.0f s ", filled,
                 "##############################", kWidth - filled, "",
                 static_cast<long long>(done), static_cast<long long>(total_), unit_,
                 rate_digits(rate()), rate(), unit_, eta_seconds());
    std::fflush(output_.stream);
    return;
  }
  if (done < next_line_at_ && done < total_) return;
  next_line_at_ = done + std::max<std::int64_t>(1, (total_ - first_) / 10);
  std::fprintf(output_.stream, "%s %lld/%lld  %.*f %s/s  ETA %.0f s\n", line_label_.c_str(),
               static_cast<long long>(done), static_cast<long long>(total_), rate_digits(rate()),
               rate(), unit_, eta_seconds());
}

void Progress::finish() {
  if (!quiet_ && output_.terminal && total_ > first_) std::fprintf(output_.stream, "\n");
}

}  // namespace cellmatrix::cli
