// Issue 5: branching by autocrine inhibition (thesis ch. 6, fig. 6.2) lowers the tissue's
// compactness (eq. 6.12), and the chemical field is what does it.
//
// The ch. 6 scenario (scenarios/ch6/branching.toml: T = 50, J_01 = 50, J_11 = 20, λ = 50,
// χ = 250, the inhibitor field from MCS 100) shrunk to 200 × 200 sites and 200 cells (the
// Eden-grown disc then has radius ≈ 56 sites; the thesis's 450 × 450 with 1000 cells needs
// ~10⁴ MCS), run for 2000 MCS, against a control with χ = 0 (the field is still computed but
// does not act on the cells).
//
// Measured by hand for seeds 1–8 (compactness at MCS 0 → 2000):
//   χ = 250: 0.962–0.982 → 0.654–0.704 (mean 0.682, sd 0.017)
//   χ = 0:   0.962–0.982 → 0.918–0.946 (mean 0.937, sd 0.008)
// The control roughens a little at T = 50 but stays compact; with the field the tissue
// branches. The test asks, for seeds 1 and 2, that the branching run ends at least 0.1 below
// its start and at least 0.1 below the control of the same seed: the smallest observed gaps
// are 0.27 and 0.21, and the seed-to-seed sd of the gap (≈ 0.02) puts the 0.1 bound more than
// 5 sd away. Four runs of ≈ 2 s each (Release): labelled slow.
#include <gtest/gtest.h>

#include <string>

#include "cellmatrix/morphometry/compactness.hpp"
#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix {
namespace {

constexpr int kMcs = 2000;
constexpr double kMargin = 0.1;

struct CompactnessRun {
  double start = 0.0;
  double end = 0.0;
};

CompactnessRun run_branching(std::uint64_t seed, double chi) {
  ScenarioOptions options;
  options.seed = seed;
  options.mcs = kMcs;
  options.overrides = {"lattice.width=200", "lattice.height=200", "init.0.count=200",
                       "energy.inhibition.chi=" + std::to_string(chi)};
  Simulation simulation = build_simulation(
      load_scenario(std::string(CELLMATRIX_SOURCE_DIR) + "/scenarios/ch6/branching.toml", options));
  CompactnessRun out;
  out.start = morphometry::tissue_compactness(simulation.state().lattice());
  simulation.run(kMcs);
  out.end = morphometry::tissue_compactness(simulation.state().lattice());
  return out;
}

TEST(BranchingCompactness, InhibitorLowersCompactnessAgainstStartAndControl) {
  for (std::uint64_t seed : {1u, 2u}) {
    const CompactnessRun branching = run_branching(seed, 250.0);
    const CompactnessRun control = run_branching(seed, 0.0);
    RecordProperty("seed_" + std::to_string(seed),
                   std::to_string(branching.start) + " -> " + std::to_string(branching.end) +
                       " (control " + std::to_string(control.end) + ")");
    EXPECT_GT(branching.start, 0.9) << "seed " << seed;  // the Eden-grown disc is compact
    EXPECT_DOUBLE_EQ(control.start, branching.start);    // same seed, same initial tissue
    EXPECT_LT(branching.end, branching.start - kMargin) << "seed " << seed;
    EXPECT_LT(branching.end, control.end - kMargin) << "seed " << seed;
  }
}

}  // namespace
}  // namespace cellmatrix
