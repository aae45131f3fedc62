// The progress report's rate, ETA and line count, on a simulated clock.
#include "progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace cellmatrix::cli {
namespace {

using Clock = std::chrono::steady_clock;

// A clock the test advances, and the lines the progress report printed.
struct Bench {
  Clock::time_point now = Clock::time_point{} + std::chrono::hours(1);
  char* text = nullptr;
  std::size_t size = 0;
  std::FILE* stream = open_memstream(&text, &size);

  ~Bench() {
    std::fclose(stream);
    std::free(text);
  }
  ProgressOutput output() {
    return {stream, false, [this] { return now; }};
  }
  void advance(double seconds) {
    now += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }
  std::string printed() {
    std::fflush(stream);
    return std::string(text, size);
  }
};

int count_lines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n' ? 1 : 0;
  return lines;
}

// A run whose first MCS takes 100 s (a factorisation) and every later one 1 s: after 20 MCS
// the ETA of the 180 left is ≈ 180 s. Averaged from the start it would read 20/119 MCS/s and
// ≈ 1070 s.
TEST(Progress, TheFirstStepsSetUpDoesNotDominateTheEta) {
  Bench bench;
  Progress progress(0, 200, bench.output());
  bench.advance(100.0);
  progress.update(1);
  for (int mcs = 2; mcs <= 20; ++mcs) {
    bench.advance(1.0);
    progress.update(mcs);
  }
  EXPECT_NEAR(progress.rate(), 1.0, 1e-9);
  EXPECT_NEAR(progress.eta_seconds(), 180.0, 1e-6);
}

// The rate follows a change of speed within the window (~10 s), not the run's average.
TEST(Progress, TheRateIsMeasuredOverARecentWindow) {
  Bench bench;
  Progress progress(0, 10000, bench.output());
  int mcs = 0;
  for (; mcs < 100; ++mcs) {  // 100 MCS at 1 MCS/s
    bench.advance(1.0);
    progress.update(mcs + 1);
  }
  for (; mcs < 1100; ++mcs) {  // then 1000 MCS at 20 MCS/s (50 s)
    bench.advance(0.05);
    progress.update(mcs + 1);
  }
  EXPECT_NEAR(progress.rate(), 20.0, 1e-6);
}

// A run resumed at MCS 11500 of 20000 counts from there: lines every ~10 % of the 8500 left
// (plus the first and the last), the count never beyond the total, no negative ETA.
TEST(Progress, AResumedRunCountsFromWhereItResumed) {
  Bench bench;
  Progress progress(11500, 20000, bench.output());
  for (int mcs = 11501; mcs <= 20000; ++mcs) {
    bench.advance(0.01);
    progress.update(mcs);
  }
  const std::string text = bench.printed();
  EXPECT_LE(count_lines(text), 12) << text;
  EXPECT_GE(count_lines(text), 10) << text;
  EXPECT_NE(text.find("mcs 11501/20000"), std::string::npos) << text;
  EXPECT_NE(text.find("mcs 20000/20000"), std::string::npos) << text;
  EXPECT_EQ(text.find("ETA -"), std::string::npos) << text;
  EXPECT_EQ(text.find("/8500"), std::string::npos) << text;
  EXPECT_NEAR(progress.rate(), 100.0, 1e-6);
  EXPECT_EQ(progress.eta_seconds(), 0.0);
}

TEST(Progress, NothingToDoPrintsNothing) {
  Bench bench;
  Progress progress(50, 50, bench.output());
  progress.update(50);
  progress.finish();
  EXPECT_EQ(bench.printed(), "");
}

}  // namespace
}  // namespace cellmatrix::cli
