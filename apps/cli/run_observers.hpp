// Adds the observers the scenario's [output] section asks for (cells.csv, adhesions.csv,
// metrics.csv, frames, lattice/substrate/field VTI) to a simulation writing into the run
// folder `out`.
#pragma once

#include <filesystem>

#include "cellmatrix/analysis/metrics_observer.hpp"
#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix::cli {

void add_observers(Simulation& simulation, const Scenario& scenario,
                   const std::filesystem::path& out);

// The columns and context of metrics.csv for this scenario: output.metrics (or, when empty,
// default_metrics()), seconds_per_mcs and the stretch angle. `cellmatrix analyze` uses the
// same, so that analysis.csv matches metrics.csv.
MetricsSettings metrics_settings(const Scenario& scenario);

}  // namespace cellmatrix::cli
