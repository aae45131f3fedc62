// Statistical check of the focal-adhesion model (issue 4 §6; thesis fig. 4.2): after a short
// run, a cell spreads more on a stiff substrate (50 kPa) than on a soft one (1 kPa).
//
// Model M1 (scenarios/ch4/m1_spreading.toml) on 120 × 120 sites, 80 MCS, seeds 1–3 per
// stiffness. On 1 kPa adhesions stay nascent and the 317-site disc barely spreads (344–418
// sites with these seeds), on 50 kPa it spreads to ≈ 780–900 sites (fig. 4.2C: the final area
// is reached within 30–60 min = 180–360 MCS; the plateau ratio is ≈ 2.6). The test asks every
// stiff-substrate area to exceed 1.5× every soft-substrate area: the worst pair of these seeds
// is 1.86×, so the bound leaves ≈ 20 % headroom, while a model in which stiffness did not
// matter (ratio ≈ 1, spread of single runs ≈ ±15 %) fails it. Seeds are fixed, so the outcome
// is deterministic.
#include <gtest/gtest.h>

#include <algorithm>

#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix {
namespace {

std::int64_t area_after(double youngs_modulus, std::uint64_t seed) {
  ScenarioOptions options;
  options.seed = seed;
  options.overrides = {"lattice.width=120", "lattice.height=120",
                       "substrate.youngs_modulus=" + std::to_string(youngs_modulus)};
  Simulation simulation = build_simulation(
      load_scenario(CELLMATRIX_SOURCE_DIR "/scenarios/ch4/m1_spreading.toml", options));
  simulation.run(80);
  return simulation.state().cells().area(1);
}

TEST(FocalAdhesions, CellsSpreadMoreOnStiffSubstrates) {
  std::int64_t soft_max = 0, stiff_min = 1 << 30;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    soft_max = std::max(soft_max, area_after(1000.0, seed));
    stiff_min = std::min(stiff_min, area_after(50000.0, seed));
  }
  EXPECT_GT(stiff_min, 1.5 * static_cast<double>(soft_max))
      << "soft max " << soft_max << ", stiff min " << stiff_min;
}

}  // namespace
}  // namespace cellmatrix
