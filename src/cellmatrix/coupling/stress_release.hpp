// A latent factor bound to the matrix and released by matrix stress (issue 17; the ch. 6
// discussion and §7: TGF-β is stored in the matrix in a latent form and activated when cells
// pull on it, Wipff et al. 2007, J. Cell Biol. 179:1311). Per site, the latent amount L obeys
//     dL/dt = −k(σ_h) L,   k(σ_h) = k_r · σ_h / (σ_h + σ_r),
// σ_h the hydrostatic stress of the substrate (eq. 4.12: tension only), k_r the release rate
// at high stress and σ_r the stress of half that rate; what L loses is the source of the free
// field c, which diffuses and decays as any field (reaction_diffusion.hpp) and inhibits
// extensions through the chemoinhibition term (eq. 6.11). Over an MCS of length T (the field's
// steps × dt) the stress is that of the MCS's solve, so the release is exact for it:
// ΔL = L(1 − e^(−kT)), added to the field's source as the uniform rate ΔL/T over the MCS's
// steps (mass conserved: Σ released = Σ lost by L).
//
//   [fields.tgfb]
//   latent = 1.0              # L at t = 0 on every site (concentration units)
//   release_rate = 1e-3       # k_r, 1/s
//   release_stress = 1000     # σ_r, Pa
#pragma once

#include <span>

#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

struct StressReleaseParams {
  double rate = 0.0;         // k_r, 1/s
  double half_stress = 1.0;  // σ_r, Pa
};

class StressRelease {
 public:
  // `latent` (the pool L, changed) and `hydrostatic_stress` (read) must outlive this object
  // and share the field's geometry.
  StressRelease(StressReleaseParams params, SiteField<double>& latent,
                const SiteField<double>& hydrostatic_stress);
  // Releases one MCS of length `duration` (s) from L and adds ΔL/duration to `source` (per
  // padded site, real sites only).
  void release(double duration, std::span<double> source);
  // k(σ_h) in 1/s.
  double rate_at(double hydrostatic_stress) const {
    return params_.rate * hydrostatic_stress / (hydrostatic_stress + params_.half_stress);
  }

 private:
  StressReleaseParams params_;
  SiteField<double>& latent_;
  const SiteField<double>& stress_;
};

}  // namespace cellmatrix
