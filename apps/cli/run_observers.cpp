// Observers of a run folder: the scenario's [output] shorthand and [[outputs]] tables, through
// the output registry (scenario/outputs_section.hpp).
#include "run_observers.hpp"

#include "cellmatrix/scenario/outputs_section.hpp"

namespace cellmatrix::cli {

void add_observers(Simulation& simulation, const Scenario& s, const std::filesystem::path& out) {
  add_outputs(simulation, s, out);
}

}  // namespace cellmatrix::cli
