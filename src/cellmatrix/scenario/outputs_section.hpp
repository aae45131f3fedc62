// What the run folder receives: the [output] shorthand (cells_every, frame_every, vti_every,
// substrate_vti_every, field_vti_every, metrics_every and the frame and metrics options) and
// the [[outputs]] tables, both built through the output registry (analysis/output_registry.hpp).
// The shorthand's observers come first, in the order the run folder always had (cells,
// adhesions, metrics, frames, field VTI, substrate VTI, lattice VTI), then [[outputs]] in file
// order. An [[outputs]] table replaces the shorthand's output of its type (they would write
// the same files), and a type appears in [[outputs]] at most once.
#pragma once

#include <filesystem>

#include "cellmatrix/analysis/metrics_observer.hpp"
#include "cellmatrix/analysis/output_registry.hpp"
#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix {

const ObjectSpec& output_shorthand_spec();

// What the observers of `simulation` (built from `s`) may read.
OutputSources output_sources(Simulation& simulation, const Scenario& s);

// The problems of [[outputs]] that only the built simulation reveals (build_simulation calls
// it, before any run folder exists).
void check_outputs(Simulation& simulation, const Scenario& s);

// Adds every observer of the scenario, writing under the run folder `out`.
void add_outputs(Simulation& simulation, const Scenario& s, const std::filesystem::path& out);

// One more output of `type` (an output registry type) writing under `out`, from its options
// (`every` and the type's keys; validated against its spec, errors naming `source` as the
// file), checked against the simulation like an [[outputs]] table. The Python API's
// add_output.
void add_output(Simulation& simulation, const Scenario& s, const std::string& type,
                const toml::table& options, const std::filesystem::path& out,
                const std::string& source);

// The columns and context of metrics.csv for the [output] shorthand of `simulation` (built
// from `s`), as the metrics output computes them. `cellmatrix analyze` uses the same, so that
// analysis.csv matches metrics.csv.
MetricsSettings metrics_settings(Simulation& simulation, const Scenario& s);

}  // namespace cellmatrix
