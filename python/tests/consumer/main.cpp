// Builds the default scenario on a small lattice through the installed headers and libraries,
// steps it and prints the number of cells.
#include <cstdio>

#include "cellmatrix/scenario/scenario.hpp"

int main() {
  cellmatrix::ScenarioOptions options;
  options.overrides = {"lattice.width=40", "lattice.height=40"};
  const cellmatrix::Scenario scenario = cellmatrix::load_scenario_text(
      cellmatrix::default_scenario_text(), "<default>", ".", options);
  cellmatrix::Simulation simulation = cellmatrix::build_simulation(scenario);
  simulation.run(2);
  std::printf("consumer: %lld MCS, %d cells\n", static_cast<long long>(simulation.mcs()),
              static_cast<int>(simulation.state().cells().cell_count()) - 1);
  return simulation.mcs() == 2 ? 0 : 1;
}
