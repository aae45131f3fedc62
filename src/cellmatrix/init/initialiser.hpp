// Initial configurations: each [[init]] table of a scenario places cells on the lattice, in
// the order the tables appear. Randomness comes from the kInitialiser stream with the
// table's position as substream, so adding an output never changes the configuration.
//
//   disc       one cell of `area` sites (the sites nearest to `center`)            ch. 4
//   pair       two cells of `area` sites, `distance` sites apart along `angle_deg`  ch. 2, 3
//   scatter    `count` cells (or each site seeded with probability
//              density/target_area, the original code's rule) in a region           ch. 2, 3
//   eden_disc  `count` one-site cells scattered in a disc, then `rounds` of Eden
//              growth confined to the disc                                          ch. 6
//   image      cell ids read from a PNG (grey value or RGB = id) or CSV file        any
#pragma once

#include <functional>
#include <vector>

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/core/random.hpp"
#include "cellmatrix/cpm/cpm_state.hpp"

namespace cellmatrix {

struct InitialiserFactory {
  ObjectSpec spec;
  // Places cells into `state`; `scenario_dir` resolves relative file names.
  std::function<void(const ParamValues&, CpmState&, RandomStream&, const std::string& scenario_dir)>
      apply;
};

const std::vector<InitialiserFactory>& initialiser_registry();
const InitialiserFactory* find_initialiser(const std::string& type);

// Geometry helpers, exposed for tests.
// The `area` real sites nearest to (cx, cy) that are medium, nearest first (ties by angle).
std::vector<SiteIndex> nearest_medium_sites(const CpmState& state, double cx, double cy, int area);
// One Eden round inside a disc: every medium site in the disc with a von Neumann cell
// neighbour joins one of those neighbours, chosen uniformly (synchronous update).
int eden_growth_round(CpmState& state, double cx, double cy, double radius, RandomStream& random);

}  // namespace cellmatrix
