// Adds the observers the scenario asks for ([output] and [[outputs]]: cells.csv,
// adhesions.csv, metrics.csv, frames, lattice/substrate/field VTI) to a simulation writing into
// the run folder `out`.
#pragma once

#include <filesystem>

#include "cellmatrix/scenario/outputs_section.hpp"
#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix::cli {

void add_observers(Simulation& simulation, const Scenario& scenario,
                   const std::filesystem::path& out);

}  // namespace cellmatrix::cli
