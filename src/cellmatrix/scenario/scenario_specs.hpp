// The specs of the scenario's fixed sections ([simulation], [lattice], [cpm], [[kinds]],
// [output]), for the section registry (section_registry.cpp).
#pragma once

#include <map>
#include <string>

#include "cellmatrix/core/param_spec.hpp"

namespace cellmatrix {

const std::map<std::string, ObjectSpec>& fixed_section_specs();
const ObjectSpec& kind_spec();

}  // namespace cellmatrix
