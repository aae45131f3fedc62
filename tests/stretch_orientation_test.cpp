// Statistical check of strain sensing (issue 3 §6; thesis fig. 2.1): under a vertical uniaxial
// stretch and without traction, single cells elongate vertically.
//
// n = 40 replicates (seeds 1..40) of one cell on 60 × 60 sites, stretched along y (θ = 0°,
// 1000 Pa on 10 kPa: a 10 % strain), λ_dur = 10, 300 MCS. Orientation is axial, so the doubled
// angles are averaged: mean direction ½·atan2(Σ sin 2θ, Σ cos 2θ) and resultant length R.
// Without a stretch the orientations are uniform and R ≈ 1/sqrt(n) ≈ 0.16 (Rayleigh test:
// P(R > 0.45) = exp(−nR²) ≈ 3e-4), so R > 0.45 shows a real alignment. With the stretch R is
// about 0.7 (sd ≈ 0.08 over seeds), so the bound has a ~3σ margin; with R ≥ 0.45 the circular
// standard error of the mean axis is below ~10°, and a 25° band around 90° still rejects
// horizontal or diagonal alignment. The control run without stretch must NOT pass the bound,
// so the test can fail.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix {
namespace {

struct AxialMean {
  double angle_deg;
  double resultant;
};

AxialMean orientation_after_stretch(double stretch_stress) {
  const std::string text = R"(
[simulation]
mcs = 300
[lattice]
width = 60
height = 60
[cpm]
temperature = 1.0
frozen_border = 1
[[kinds]]
name = "cell"
target_area = 50
[energy.adhesion]
J = { "cell:medium" = 1.25, "cell:cell" = 2.5 }
[energy.area]
type = "area_relative"
lambda = 500
[energy.durotaxis]
lambda = 10
site_rule = "target_extension_source_retraction"
[substrate]
youngs_modulus = 10000
boundary = "stretch"
stretch_angle_deg = 0
stretch_stress = )" + std::to_string(stretch_stress) +
                           R"(
[[init]]
type = "disc"
kind = "cell"
area = 20
)";
  double sum_cos = 0, sum_sin = 0;
  const int n = 40;
  for (int seed = 1; seed <= n; ++seed) {
    ScenarioOptions options;
    options.seed = static_cast<std::uint64_t>(seed);
    Simulation simulation =
        build_simulation(load_scenario_text(text, "stretch.toml", ".", options));
    simulation.run(300);
    const double theta =
        simulation.state().cells().shape(1).orientation_deg * std::numbers::pi / 180;
    sum_cos += std::cos(2 * theta);
    sum_sin += std::sin(2 * theta);
  }
  double mean = 0.5 * std::atan2(sum_sin, sum_cos) * 180 / std::numbers::pi;
  if (mean < 0) mean += 180;
  return {mean, std::hypot(sum_cos, sum_sin) / n};
}

TEST(StrainSensing, CellsElongateAlongAVerticalStretch) {
  const AxialMean stretched = orientation_after_stretch(1000.0);
  EXPECT_GT(stretched.resultant, 0.45);
  EXPECT_NEAR(stretched.angle_deg, 90.0, 25.0);
  const AxialMean control = orientation_after_stretch(0.0);
  std::printf("stretched: %.1f deg, R = %.2f; control: %.1f deg, R = %.2f\n", stretched.angle_deg,
              stretched.resultant, control.angle_deg, control.resultant);
  EXPECT_LT(control.resultant, 0.45);
}

}  // namespace
}  // namespace cellmatrix
