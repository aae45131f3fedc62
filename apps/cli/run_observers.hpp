// Adds the observers the scenario's [output] section asks for (cells.csv, adhesions.csv,
// frames, lattice/substrate/field VTI) to a simulation writing into the run folder `out`.
#pragma once

#include <filesystem>

#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix::cli {

void add_observers(Simulation& simulation, const Scenario& scenario,
                   const std::filesystem::path& out);

}  // namespace cellmatrix::cli
