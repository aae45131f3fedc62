// Stress-released latent factor (stress_release.hpp): the rate law, mass conservation, and a
// scenario whose matrix stress feeds a chemical field.
#include "cellmatrix/coupling/stress_release.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cellmatrix/coupling/field_phase.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/testing.hpp"

namespace cellmatrix {
namespace {

// Under a constant stress σ_h the pool decays as L₀ e^(−k(σ_h) t), k = k_r σ_h/(σ_h + σ_r),
// exactly at the end of every MCS (the release integrates the MCS in closed form); what L
// loses is what the source receives; unstressed sites keep their pool.
TEST(StressRelease, ExponentialReleaseAtConstantStressConservesMass) {
  const Lattice lattice(6, 4, Boundary::kWall, Boundary::kWall, 1);
  const LatticeGeometry geometry(lattice);
  SiteField<double> latent(geometry, 0.0), stress(geometry, 0.0);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 6; ++x) {
      latent.at(x, y) = 2.0;
      stress.at(x, y) = x < 3 ? 300.0 : 0.0;  // left half in tension
    }
  }
  StressRelease release({1e-3, 100.0}, latent, stress);
  const double k = 1e-3 * 300.0 / 400.0, duration = 3.0;
  std::vector<double> source(latent.values().size(), 0.0);
  double released = 0.0;
  for (int mcs = 1; mcs <= 50; ++mcs) {
    std::fill(source.begin(), source.end(), 0.0);
    release.release(duration, source);
    released += source[static_cast<std::size_t>(geometry.index(1, 2))] * duration;
    ASSERT_NEAR(latent.at(1, 2), 2.0 * std::exp(-k * duration * mcs), 1e-14) << mcs;
    ASSERT_EQ(latent.at(4, 2), 2.0);
    ASSERT_EQ(source[static_cast<std::size_t>(geometry.index(4, 2))], 0.0);
  }
  EXPECT_NEAR(released + latent.at(1, 2), 2.0, 1e-14);
  EXPECT_DOUBLE_EQ(release.rate_at(100.0), 0.5e-3);  // half the rate at σ_r
}

const std::string kScenario =
    std::string(CELLMATRIX_SOURCE_DIR) + "/scenarios/ch7/tgfb_branching.toml";
const ScenarioOptions kSmall{
    {"lattice.width=60", "lattice.height=60", "init.0.count=12", "fields.tgfb.start_mcs=0",
     "output.frame_every=0", "output.field_vti_every=0", "output.cells_every=0",
     "output.metrics_every=0"},
    {},
    {}};

// The tissue's traction stretches the matrix around it; the released TGF-β is the field's only
// source, so the ledger's secreted amount equals what the latent pool lost, and TGF-β appears.
TEST(StressRelease, AScenarioReleasesWhatThePoolLoses) {
  Simulation sim = build_simulation(load_scenario(kScenario, kSmall));
  const auto& latent = sim.fields().get<double>("tgfb_latent");
  const double initial = latent.real_sum();
  sim.run(20);
  const double remaining = latent.real_sum();
  const FieldPhase* phase = sim.phase<FieldPhase>();
  ASSERT_NE(phase, nullptr);
  ASSERT_NE(phase->stress_release(), nullptr);
  const double secreted = phase->field().ledger().secreted;
  EXPECT_GT(initial - remaining, 0.0);
  // The ledger sums s·dt over 15 steps per MCS: the same amount to round-off.
  EXPECT_NEAR(secreted, initial - remaining, 1e-9 * initial);
  EXPECT_GT(phase->field().total(), 0.0);
}

TEST(StressRelease, ALatentPoolNeedsASubstrate) {
  const std::string text = R"(
[lattice]
width = 20
height = 20
[[kinds]]
name = "cell"
target_area = 10
[fields.tgfb]
latent = 1
release_rate = 1e-3
)";
  const std::string error = build_error(load_scenario_text(text, "latent.toml", "."));
  EXPECT_NE(error.find("needs a [substrate]"), std::string::npos) << error;
}

}  // namespace
}  // namespace cellmatrix
