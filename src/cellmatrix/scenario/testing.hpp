// Test helper: the error building a scenario gives.
#pragma once

#include <string>

#include "cellmatrix/core/error.hpp"
#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix {

// The located message ("file:line: ...") of the InputError that building `scenario` throws,
// or "no error" when it builds.
inline std::string build_error(const Scenario& scenario) {
  try {
    build_simulation(scenario);
  } catch (const InputError& e) {
    return e.located_message();
  }
  return "no error";
}

}  // namespace cellmatrix
