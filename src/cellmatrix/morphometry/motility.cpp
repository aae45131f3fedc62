#include "cellmatrix/morphometry/motility.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace cellmatrix::morphometry {

namespace {

struct LagSums {
  double sum = 0.0;
  std::int64_t count = 0;
};

// Sums per lag, indexed by the lag in MCS (lags never exceed the tracks' time span).
void add_track(const Track& track, std::int64_t max_lag, std::vector<LagSums>& lags) {
  for (std::size_t i = 0; i < track.size(); ++i) {
    for (std::size_t j = i + 1; j < track.size(); ++j) {
      const std::int64_t lag = track[j].mcs - track[i].mcs;
      if (lag > max_lag) break;
      const double dx = track[j].x - track[i].x;
      const double dy = track[j].y - track[i].y;
      LagSums& s = lags[static_cast<std::size_t>(lag)];
      s.sum += dx * dx + dy * dy;
      ++s.count;
    }
  }
}

std::int64_t time_span(std::span<const Track> tracks) {
  std::int64_t span = 0;
  for (const Track& t : tracks) {
    if (!t.empty()) span = std::max(span, t.back().mcs - t.front().mcs);
  }
  return span;
}

std::vector<MsdPoint> to_points(const std::vector<LagSums>& lags) {
  std::vector<MsdPoint> out;
  for (std::size_t lag = 1; lag < lags.size(); ++lag) {
    const LagSums& s = lags[lag];
    if (s.count > 0) {
      out.push_back(
          {static_cast<std::int64_t>(lag), s.sum / static_cast<double>(s.count), s.count});
    }
  }
  return out;
}

int parameter_count(FitIntercept intercept) {
  return intercept == FitIntercept::kFree ? 2 : 1;
}

// Fits the MSD over the options' lag window; false when it holds too few lags.
bool fit_msd(const std::vector<MsdPoint>& msd, const DispersionOptions& o, LinearFit& fit) {
  std::vector<double> lag, value;
  for (const MsdPoint& p : msd) {
    if (p.lag_mcs < o.min_lag_mcs || p.lag_mcs > o.max_lag_mcs) continue;
    lag.push_back(static_cast<double>(p.lag_mcs));
    value.push_back(p.msd);
  }
  if (static_cast<int>(lag.size()) <= parameter_count(o.intercept)) return false;
  fit = fit_line(lag, value, o.intercept);
  return true;
}

double track_dispersion(const Track& track, const DispersionOptions& o, bool& usable) {
  LinearFit fit;
  usable = fit_msd(mean_square_displacement(std::span(&track, 1), o.max_lag_mcs), o, fit);
  return fit.slope / 4.0;
}

void across_cells(std::span<const Track> tracks, const DispersionOptions& o, DispersionFit& out) {
  std::vector<double> per_cell;
  for (const Track& t : tracks) {
    bool usable = false;
    const double d = track_dispersion(t, o, usable);
    if (usable) per_cell.push_back(d);
  }
  if (per_cell.size() < 2) throw std::invalid_argument("fit_dispersion: fewer than two tracks");
  const auto n = static_cast<double>(per_cell.size());
  const double mean = std::accumulate(per_cell.begin(), per_cell.end(), 0.0) / n;
  double squares = 0.0;
  for (double d : per_cell) squares += (d - mean) * (d - mean);
  const double error = std::sqrt(squares / (n - 1.0) / n);
  out.d = mean;
  out.cells = static_cast<int>(per_cell.size());
  out.degrees_of_freedom = out.cells - 1;
  out.interval = t_interval(mean, error, out.degrees_of_freedom, o.confidence);
}

}  // namespace

Track unwrap_track(const Track& track, int period_x, int period_y) {
  Track out = track;
  const auto unwrap = [](double previous, double& value, int period) {
    if (period > 0) value -= period * std::round((value - previous) / period);
  };
  for (std::size_t i = 1; i < out.size(); ++i) {
    unwrap(out[i - 1].x, out[i].x, period_x);
    unwrap(out[i - 1].y, out[i].y, period_y);
  }
  return out;
}

std::vector<MsdPoint> mean_square_displacement(std::span<const Track> tracks,
                                               std::int64_t max_lag_mcs) {
  const std::int64_t max_lag = std::min(max_lag_mcs, time_span(tracks));
  std::vector<LagSums> lags(static_cast<std::size_t>(std::max<std::int64_t>(max_lag, 0)) + 1);
  for (const Track& t : tracks) add_track(t, max_lag, lags);
  return to_points(lags);
}

DispersionFit fit_dispersion(std::span<const Track> tracks, const DispersionOptions& options) {
  DispersionFit out;
  LinearFit pooled;
  if (!fit_msd(mean_square_displacement(tracks, options.max_lag_mcs), options, pooled)) {
    throw std::invalid_argument("fit_dispersion: too few lags in the fit window");
  }
  out.intercept = pooled.intercept;
  if (options.interval == CiMethod::kAcrossCells) {
    across_cells(tracks, options, out);
    return out;
  }
  out.d = pooled.slope / 4.0;
  out.cells = static_cast<int>(tracks.size());
  out.degrees_of_freedom = pooled.degrees_of_freedom;
  out.interval =
      t_interval(out.d, pooled.slope_error / 4.0, pooled.degrees_of_freedom, options.confidence);
  return out;
}

double origin_dispersion(const Track& track) {
  if (track.size() < 3)
    throw std::invalid_argument("origin_dispersion: needs three or more points");
  std::vector<double> t, squared;
  for (const TrackPoint& p : track) {
    t.push_back(static_cast<double>(p.mcs - track.front().mcs));
    const double dx = p.x - track.front().x, dy = p.y - track.front().y;
    squared.push_back(dx * dx + dy * dy);
  }
  return fit_line(t, squared).slope / 4.0;
}

DurotaxisSpeed durotaxis_speed(const Track& track, double spacing_um, double seconds_per_mcs) {
  if (track.size() < 2) throw std::invalid_argument("durotaxis_speed: needs two or more points");
  std::vector<double> hours, x_um;
  for (const TrackPoint& p : track) {
    hours.push_back(static_cast<double>(p.mcs) * seconds_per_mcs / 3600.0);
    x_um.push_back(p.x * spacing_um);
  }
  DurotaxisSpeed out;
  const double elapsed = hours.back() - hours.front();
  if (track.size() >= 3) out.fit_um_per_h = fit_line(hours, x_um).slope;
  const double dx = (track.back().x - track.front().x) * spacing_um;
  const double dy = (track.back().y - track.front().y) * spacing_um;
  out.net_x_um_per_h = dx / elapsed;
  out.net_path_um_per_h = std::hypot(dx, dy) / elapsed;
  if (track.size() == 2) out.fit_um_per_h = out.net_x_um_per_h;
  return out;
}

}  // namespace cellmatrix::morphometry
