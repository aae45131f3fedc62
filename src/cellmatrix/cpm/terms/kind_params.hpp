// Helpers that turn per-kind scenario parameters into tables indexed by KindId.
#pragma once

#include <string>
#include <vector>

#include "cellmatrix/cells/cell_registry.hpp"
#include "cellmatrix/core/param_values.hpp"

namespace cellmatrix {

// A kRealPerKind parameter as a vector indexed by KindId (medium entry = 0). A single number
// applies to every cell kind; a table must name every cell kind and no other name.
std::vector<double> per_kind_values(const ParamValues& values, const std::string& key,
                                    const CellRegistry& cells);

// A kKindPairTable as a symmetric kind_count × kind_count row-major matrix. Every pair that
// can meet must be given (all pairs but medium:medium, which never contributes).
std::vector<double> kind_pair_matrix(const ParamValues& values, const std::string& key,
                                     const CellRegistry& cells);

}  // namespace cellmatrix
