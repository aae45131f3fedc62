#include "cellmatrix/morphometry/linear_fit.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <stdexcept>

namespace cellmatrix::morphometry {

LinearFit fit_line(std::span<const double> x, std::span<const double> y, FitIntercept intercept) {
  if (x.size() != y.size()) throw std::invalid_argument("fit_line: x and y differ in length");
  const bool free = intercept == FitIntercept::kFree;
  const int parameters = free ? 2 : 1;
  const auto n = static_cast<double>(x.size());
  if (static_cast<int>(x.size()) <= parameters) {
    throw std::invalid_argument("fit_line: too few points");
  }
  double mx = 0.0, my = 0.0;
  if (free) {
    for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
    mx /= n;
    my /= n;
  }
  // Centred sums (about the means, or about 0 through the origin).
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (sxx == 0.0) throw std::invalid_argument("fit_line: all x are equal");
  LinearFit fit;
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  fit.degrees_of_freedom = static_cast<int>(x.size()) - parameters;
  double residuals = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - fit.intercept - fit.slope * x[i];
    residuals += r * r;
  }
  fit.slope_error = std::sqrt(residuals / fit.degrees_of_freedom / sxx);
  return fit;
}

double student_t_quantile(double confidence, double degrees_of_freedom) {
  const boost::math::students_t distribution(degrees_of_freedom);
  return boost::math::quantile(distribution, 0.5 * (1.0 + confidence));
}

Interval t_interval(double estimate, double error, double degrees_of_freedom, double confidence) {
  const double half = student_t_quantile(confidence, degrees_of_freedom) * error;
  return {estimate - half, estimate + half};
}

}  // namespace cellmatrix::morphometry
