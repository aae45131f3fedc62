// Ordinary least-squares straight line y = a + b·x (or y = b·x through the origin), with the
// standard error of the slope and Student-t confidence intervals. Two parameters have a closed
// form, so this needs no linear-algebra library; the t quantile is Boost.Math's.
#pragma once

#include <span>

namespace cellmatrix::morphometry {

enum class FitIntercept { kFree, kThroughOrigin };

struct LinearFit {
  double slope = 0.0;
  double intercept = 0.0;      // 0 through the origin
  double slope_error = 0.0;    // standard error of the slope (from the residuals)
  int degrees_of_freedom = 0;  // points − parameters
};

// Needs at least parameters + 1 points with distinct x (throws std::invalid_argument).
LinearFit fit_line(std::span<const double> x, std::span<const double> y,
                   FitIntercept intercept = FitIntercept::kFree);

// The two-sided Student-t quantile t_{(1+confidence)/2, dof}.
double student_t_quantile(double confidence, double degrees_of_freedom);

struct Interval {
  double low = 0.0;
  double high = 0.0;
  bool contains(double v) const { return low <= v && v <= high; }
};

// estimate ± t·error.
Interval t_interval(double estimate, double error, double degrees_of_freedom, double confidence);

}  // namespace cellmatrix::morphometry
