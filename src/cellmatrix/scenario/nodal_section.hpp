// Nodal scenarios: a scenario file with a [nodal] table runs the 1D Nodal/FurinA model of
// thesis chapter 5 (nodal/nodal_model.hpp) instead of a lattice/CPM simulation.
//
//   [nodal]
//   furin = 1e-6                     # F, FurinA level, mol/L (table 5.1: 0 to 5e-6)
//   influx_mol_per_m2_s = 1.66e-16   # P (see nodal_model.hpp on the calibrated value)
//   production = "michaelis_menten"  # michaelis_menten (eq. 5.1) | linearised (eq. 5.9)
//   dx_um = 1                        # Δx; L/Δx must be a whole number
//   dt_s = 15                        # Δt; t_end and profile_every whole multiples of it
//   t_end_min = 360
//   profile_every_min = 30           # profiles.csv cadence (0: t = 0 and t_end only)
//
// Every other key is a parameter of table 5.1 with its unit in its name (`cellmatrix describe
// nodal`). A Nodal scenario has only [nodal] (and [provenance], which run folders carry and
// input ignores); any other section is an unknown-section error.
#pragma once

#include <toml++/toml.h>

#include <cstddef>
#include <string>
#include <vector>

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/nodal/nodal_model.hpp"

namespace cellmatrix {

const ObjectSpec& nodal_spec();

struct NodalScenario {
  std::string file;   // as given on the command line
  ParamValues nodal;  // the validated [nodal] table, every default filled in
  nodal::NodalParameters parameters;
  nodal::Production production;
  std::size_t steps;         // time steps of dt_s to t_end
  std::size_t record_every;  // steps between recorded profiles (0: t = 0 and t_end only)

  // {nodal = ...}: the run folder's scenario.toml (without [provenance]).
  toml::table resolved() const;
};

// True if the scenario root has a [nodal] key (the Nodal model rather than a CPM scenario).
bool is_nodal_scenario(const toml::table& root);
// The same for a file; false if it cannot be read or parsed (the CPM loader then reports why).
bool is_nodal_scenario_file(const std::string& path);

// Applies `overrides` ("KEY=VALUE" texts, as --set), validates and converts. Throws InputError
// naming the file, the line and the key on any problem, like load_scenario().
NodalScenario load_nodal_scenario(const std::string& path,
                                  const std::vector<std::string>& overrides = {});
NodalScenario load_nodal_scenario_table(toml::table root, const std::string& file,
                                        const std::vector<std::string>& overrides = {});

}  // namespace cellmatrix
