#include "cellmatrix/morphometry/motility.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cellmatrix/core/random.hpp"
#include "cellmatrix/core/stream_ids.hpp"

namespace cellmatrix::morphometry {
namespace {

TEST(LinearFit, ExactLineAndStudentQuantile) {
  const std::vector<double> x{1, 2, 3, 4}, y{3, 5, 7, 9};
  const LinearFit free = fit_line(x, y);
  EXPECT_NEAR(free.slope, 2.0, 1e-12);
  EXPECT_NEAR(free.intercept, 1.0, 1e-12);
  EXPECT_NEAR(free.slope_error, 0.0, 1e-12);
  EXPECT_EQ(free.degrees_of_freedom, 2);
  // Through the origin: slope Σxy/Σx² = 70/30.
  EXPECT_NEAR(fit_line(x, y, FitIntercept::kThroughOrigin).slope, 70.0 / 30.0, 1e-12);
  EXPECT_NEAR(student_t_quantile(0.95, 10.0), 2.228139, 1e-6);  // tables: t_{0.975, 10}
  EXPECT_NEAR(student_t_quantile(0.95, 1e6), 1.959966, 1e-5);
  EXPECT_THROW(fit_line(std::vector<double>{1, 1, 1}, std::vector<double>{1, 2, 3}),
               std::invalid_argument);
}

TEST(Msd, BallisticTrackHasQuadraticMsd) {
  Track track;
  for (int t = 0; t <= 20; ++t) track.push_back({t * 10, 0.3 * t, -0.4 * t});  // 0.5 per frame
  const std::vector<MsdPoint> msd = mean_square_displacement(std::span(&track, 1), 50);
  ASSERT_EQ(msd.size(), 5u);  // lags 10 … 50
  for (const MsdPoint& p : msd) {
    const double frames = static_cast<double>(p.lag_mcs) / 10.0;
    EXPECT_NEAR(p.msd, 0.25 * frames * frames, 1e-12);
    EXPECT_EQ(p.samples, 21 - static_cast<int>(frames));
  }
}

TEST(Msd, UnwrapRemovesPeriodicJumps) {
  const Track wrapped{{0, 98.5, 1.0}, {1, 99.5, 0.5}, {2, 0.5, 99.5}, {3, 1.5, 98.5}};
  const Track track = unwrap_track(wrapped, 100, 100);
  EXPECT_DOUBLE_EQ(track[2].x, 100.5);
  EXPECT_DOUBLE_EQ(track[3].x, 101.5);
  EXPECT_DOUBLE_EQ(track[2].y, -0.5);
  EXPECT_DOUBLE_EQ(unwrap_track(wrapped, 0, 0)[2].x, 0.5);  // walled: left alone
}

// `cells` lattice random walks of `steps` unit steps (MSD(τ) = τ exactly in expectation, so
// D = 1/4), optionally with an independent uniform jitter of ±`jitter` on every recorded
// position (a lag-independent offset of 2·(2·jitter²/3) on the MSD, like a CPM cell's boundary
// fluctuations).
std::vector<Track> random_walks(int cells, int steps, double jitter, std::uint64_t seed) {
  RandomStream random(seed, stream_number(StreamId::kStatisticalTest), 0);
  std::vector<Track> tracks(static_cast<std::size_t>(cells));
  for (Track& track : tracks) {
    int x = 0, y = 0;
    for (int t = 0; t <= steps; ++t) {
      track.push_back({t, x + jitter * (2.0 * random.uniform() - 1.0),
                       y + jitter * (2.0 * random.uniform() - 1.0)});
      switch (random.below(4)) {
        case 0:
          ++x;
          break;
        case 1:
          --x;
          break;
        case 2:
          ++y;
          break;
        default:
          --y;
          break;
      }
    }
  }
  return tracks;
}

// The intervals of `replicates` data sets of 40 walks of 100 steps (seeds 1000, 1001, …).
std::vector<Interval> intervals(const DispersionOptions& options, double jitter, int replicates) {
  std::vector<Interval> out;
  for (int r = 0; r < replicates; ++r) {
    out.push_back(fit_dispersion(random_walks(40, 100, jitter, 1000 + r), options).interval);
  }
  return out;
}

// Fraction of the intervals that cover `value`.
double coverage(const std::vector<Interval>& intervals, double value) {
  const auto covered = std::count_if(intervals.begin(), intervals.end(),
                                     [&](const Interval& i) { return i.contains(value); });
  return static_cast<double>(covered) / static_cast<double>(intervals.size());
}

DispersionOptions lags_1_to_10() {
  DispersionOptions o;
  o.min_lag_mcs = 1;
  o.max_lag_mcs = 10;
  return o;
}

// 200 replicate data sets of 40 walks (fixed seeds 1000 … 1199). A correct 95 % interval
// covers the true D = 1/4 in a binomial(200, 0.95) number of them: sd 1.5 %, so coverage
// below 0.90 (3.2 sd low, p ≈ 1e-3) or above 0.99 (2.6 sd high, p ≈ 5e-3) means a wrong
// interval. The same intervals cover a value 15 % off (what a biased estimator would centre
// on) in well under half of the replicates, so the test has the power to see such a bias.
// Measured: 0.970 for D, 0.110 for 1.15·D, 0.165 for D/1.15.
TEST(Dispersion, IntervalAcrossCellsCoversTheTrueD) {
  const std::vector<Interval> across = intervals(lags_1_to_10(), 0.0, 200);
  const double c = coverage(across, 0.25);
  EXPECT_GE(c, 0.90);
  EXPECT_LE(c, 0.99);
  EXPECT_LT(coverage(across, 0.25 * 1.15), 0.5);
  EXPECT_LT(coverage(across, 0.25 / 1.15), 0.5);
}

// With position noise the MSD has an intercept: the default line with an intercept still
// covers D, a line through the origin is biased (its slope absorbs the offset: 1 + c·Στ/Στ²
// = 1.19 times the true one for c = 4/3 over lags 1 … 10) and does not. Measured: 0.95, 0.00.
TEST(Dispersion, InterceptAbsorbsPositionNoise) {
  DispersionOptions o = lags_1_to_10();
  EXPECT_GE(coverage(intervals(o, 1.0, 100), 0.25), 0.88);  // binomial(100, 0.95): 3 sd low
  o.intercept = FitIntercept::kThroughOrigin;
  EXPECT_LT(coverage(intervals(o, 1.0, 100), 0.25), 0.5);
}

// The thesis's interval from the residuals of one fit to the pooled MSD ignores that the
// points of an MSD curve are correlated; it is far too narrow to cover D 95 % of the time
// (measured: 0.11).
TEST(Dispersion, ResidualIntervalIsTooNarrow) {
  DispersionOptions o = lags_1_to_10();
  o.interval = CiMethod::kFitResiduals;
  EXPECT_LT(coverage(intervals(o, 0.0, 200), 0.25), 0.8);
  const DispersionFit fit = fit_dispersion(random_walks(40, 100, 0.0, 7), o);
  EXPECT_NEAR(fit.d, 0.25, 0.05);
  EXPECT_EQ(fit.degrees_of_freedom, 8);
}

TEST(Dispersion, RejectsTooFewLagsOrTracks) {
  const std::vector<Track> one = random_walks(1, 20, 0.0, 3);
  EXPECT_THROW(fit_dispersion(one, lags_1_to_10()), std::invalid_argument);  // one track
  DispersionOptions narrow = lags_1_to_10();
  narrow.max_lag_mcs = 2;
  EXPECT_THROW(fit_dispersion(random_walks(5, 20, 0.0, 3), narrow), std::invalid_argument);
}

// x(t) = 2 + 0.05·mcs sites, 2.5 µm per site, 10 s per MCS: 0.0125 µm/s = 45 µm/h.
TEST(Durotaxis, SpeedInMicrometresPerHour) {
  Track track;
  for (int t = 0; t <= 100; t += 10) track.push_back({t, 2.0 + 0.05 * t, 7.0});
  const DurotaxisSpeed v = durotaxis_speed(track, 2.5, 10.0);
  EXPECT_NEAR(v.fit_um_per_h, 45.0, 1e-9);
  EXPECT_NEAR(v.net_x_um_per_h, 45.0, 1e-9);
  EXPECT_NEAR(v.net_path_um_per_h, 45.0, 1e-9);
  track.back().y = 7.0 + 0.05 * 100 * 0.75;  // net path 5 sites → 6.25 with a y step
  EXPECT_NEAR(durotaxis_speed(track, 2.5, 10.0).net_path_um_per_h, 45.0 * 1.25, 1e-9);
  EXPECT_THROW(durotaxis_speed(Track{{0, 0, 0}}, 2.5, 10.0), std::invalid_argument);
}

// A track whose squared distance from its start is exactly 4Dt (D = 0.05, heading in a fixed
// direction): the fit returns D to rounding (1e-12 relative).
TEST(Dispersion, FromTheOriginIsTheSlopeOfTheSquaredDistance) {
  Track track;
  for (int k = 0; k <= 50; ++k) {
    const double t = 10.0 * k;
    const double r = std::sqrt(4.0 * 0.05 * t);
    track.push_back({static_cast<std::int64_t>(t), 3.0 + 0.6 * r, 7.0 - 0.8 * r});
  }
  EXPECT_NEAR(origin_dispersion(track), 0.05, 0.05 * 1e-12);
  EXPECT_THROW(origin_dispersion(Track(track.begin(), track.begin() + 2)), std::invalid_argument);
}

}  // namespace
}  // namespace cellmatrix::morphometry
