// Cell motility from centroid tracks: the mean square displacement and the dispersion
// coefficient (thesis §2.4.4, eq. 2.10–2.13), and the durotaxis speed (ch. 4, fig. 4.5).
//
// Tracks are centroids (eq. 2.11) in site coordinates, unwrapped across periodic boundaries:
// CellRegistry keeps each cell's moment sums on the image nearest to its centroid, so
// CellShape::centroid_x/y (and the centroids in cells.csv) are already continuous. Tracks read
// from elsewhere can be unwrapped with unwrap_track().
//
// MSD(τ) = ⟨|C(S, t + τ) − C(S, t)|²⟩ over cells S and time origins t (eq. 2.10 with every
// time origin, not only t = 0; the pairs (S, t) are pooled, so a cell weighs by its number of
// origins). Units: sites² and MCS.
//
// D (eq. 2.13): the thesis derives it "from a linear fit on the mean square displacements"
// with MSD = 4Dτ and error bars that are "95 % confidence intervals of linear fits" (fig.
// 2.3E), without saying whether the line has an intercept. The default here fits one
// (FitIntercept::kFree): eq. 2.13 is the long-time slope, and a CPM cell's boundary
// fluctuations add a lag-independent offset to the MSD that a line through the origin would
// turn into a biased slope. The thesis's interval, from the fit's residuals (CiMethod::
// kFitResiduals), treats the MSD points as independent; they are not (one trajectory feeds
// every lag), so that interval is far too narrow. The default (CiMethod::kAcrossCells) fits
// every cell's own MSD and takes D ± t_{n−1}·sd/√n over the n cells, which is exact for
// independent cells; its D is the mean of the cells' slopes/4 (equal to the pooled fit when all
// tracks are sampled alike).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cellmatrix/morphometry/linear_fit.hpp"

namespace cellmatrix::morphometry {

struct TrackPoint {
  std::int64_t mcs = 0;
  double x = 0.0;  // sites
  double y = 0.0;
};

using Track = std::vector<TrackPoint>;  // increasing mcs

// Removes jumps of more than half a period between consecutive points (period 0: walled).
Track unwrap_track(const Track& track, int period_x, int period_y);

struct MsdPoint {
  std::int64_t lag_mcs = 0;
  double msd = 0.0;          // sites²
  std::int64_t samples = 0;  // (cell, origin) pairs
};

// MSD at every lag 1 … max_lag_mcs (MCS) that occurs in the tracks, by increasing lag.
std::vector<MsdPoint> mean_square_displacement(std::span<const Track> tracks,
                                               std::int64_t max_lag_mcs);

enum class CiMethod { kAcrossCells, kFitResiduals };

struct DispersionOptions {
  std::int64_t min_lag_mcs = 1;
  std::int64_t max_lag_mcs = 100;
  FitIntercept intercept = FitIntercept::kFree;
  CiMethod interval = CiMethod::kAcrossCells;
  double confidence = 0.95;
};

struct DispersionFit {
  double d = 0.0;          // sites²/MCS (× spacing² for µm²/MCS)
  double intercept = 0.0;  // sites², of the pooled fit
  Interval interval;       // confidence interval of d
  int cells = 0;
  int degrees_of_freedom = 0;
};

// D from MSD = 4Dτ (+ intercept) over lags min_lag … max_lag. Throws std::invalid_argument
// when there are too few lags (or, across cells, fewer than two usable tracks).
DispersionFit fit_dispersion(std::span<const Track> tracks, const DispersionOptions& options = {});

// D from the thesis's MSD from the origin (eq. 2.10 with t = 0 only): slope/4 of the
// least-squares line (with intercept: a CPM cell's shape fluctuations add a constant) through
// |C(t) − C(0)|² against t − t₀ over the whole track, in sites²/MCS. Least squares is linear in
// the data, so over tracks sampled alike the mean of these slopes is the slope of the fit to
// the ensemble's MSD(t) (eq. 2.13's D). Needs three or more points (std::invalid_argument).
double origin_dispersion(const Track& track);

struct DurotaxisSpeed {
  double fit_um_per_h = 0.0;       // slope of a least-squares line x(t)
  double net_x_um_per_h = 0.0;     // (x_last − x_first) / (t_last − t_first)
  double net_path_um_per_h = 0.0;  // |C_last − C_first| / (t_last − t_first)
};

// The speed up a gradient along +x. One MCS is seconds_per_mcs (t_FA = 10 s in ch. 4), one
// site spacing_um. Needs two or more points.
DurotaxisSpeed durotaxis_speed(const Track& track, double spacing_um, double seconds_per_mcs);

}  // namespace cellmatrix::morphometry
