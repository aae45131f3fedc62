// The substrate's linear solvers as a registry: one entry per `substrate.solver` name, with
// its documentation and the [substrate] keys it reads. A new solver is its LinearSolver plus
// one entry in solver_registry.cpp; the scenario's `solver` choices, `describe` and the check
// that no key is set for a solver that ignores it all come from here.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cellmatrix/substrate/linear_solver.hpp"

namespace cellmatrix {

struct SolverEntry {
  std::string name;
  std::string doc;
  std::vector<std::string> keys;  // the [substrate] keys it reads (tolerance, max_iterations)
  std::function<std::unique_ptr<LinearSolver>(const IterativeSolverParams&)> make;
  // `tolerance` when the scenario leaves it at 0 (iterative solvers only).
  double default_tolerance = 0.0;

  bool reads(std::string_view key) const;
};

const std::vector<SolverEntry>& solver_registry();
const SolverEntry* find_solver(std::string_view name);
std::vector<std::string> solver_names();
// The keys some solver reads but `solver` does not.
std::vector<std::string> keys_unread_by(const SolverEntry& solver);

}  // namespace cellmatrix
