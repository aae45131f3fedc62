#include "cellmatrix/coupling/stress_release.hpp"

#include <cmath>

namespace cellmatrix {

StressRelease::StressRelease(StressReleaseParams params, SiteField<double>& latent,
                             const SiteField<double>& hydrostatic_stress)
    : params_(params), latent_(latent), stress_(hydrostatic_stress) {}

void StressRelease::release(double duration, std::span<double> source) {
  const LatticeGeometry& geometry = latent_.geometry();
  for (int y = 0; y < geometry.height; ++y) {
    for (int x = 0; x < geometry.width; ++x) {
      const SiteIndex i = geometry.index(x, y);
      double& latent = latent_[i];
      if (latent <= 0.0) continue;
      // −expm1(−kT) = 1 − e^(−kT) without the cancellation of small kT.
      const double released = -latent * std::expm1(-rate_at(stress_[i]) * duration);
      latent -= released;
      source[static_cast<std::size_t>(i)] += released / duration;
    }
  }
}

}  // namespace cellmatrix
