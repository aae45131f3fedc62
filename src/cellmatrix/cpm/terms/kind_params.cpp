#include "cellmatrix/cpm/terms/kind_params.hpp"

namespace cellmatrix {
namespace {

KindId require_kind(const ParamValues& values, const std::string& key, const CellRegistry& cells,
                    const std::string& name) {
  const KindId kind = cells.find_kind(name);
  if (kind == cells.kind_count()) {
    std::string known;
    for (const CellKind& k : cells.kinds()) known += (known.empty() ? "" : ", ") + k.name;
    throw values.error(key, "unknown cell kind '" + name + "' in '" + values.path() + "." + key +
                                "' (kinds: " + known + ")");
  }
  return kind;
}

}  // namespace

std::vector<double> per_kind_values(const ParamValues& values, const std::string& key,
                                    const CellRegistry& cells) {
  std::vector<double> out(cells.kind_count(), 0.0);
  const auto given = values.per_kind(key);
  if (given.size() == 1 && given.begin()->first == "*") {
    for (KindId k = 1; k < cells.kind_count(); ++k) out[k] = given.begin()->second;
    return out;
  }
  std::vector<bool> seen(cells.kind_count(), false);
  for (const auto& [name, value] : given) {
    const KindId kind = require_kind(values, key, cells, name);
    if (kind == kMediumKind) {
      throw values.error(key, "'" + values.path() + "." + key + "' cannot be set for the medium");
    }
    out[kind] = value;
    seen[kind] = true;
  }
  for (KindId k = 1; k < cells.kind_count(); ++k) {
    if (!seen[k]) {
      throw values.error(key, "'" + values.path() + "." + key + "' has no value for kind '" +
                                  cells.kinds()[k].name + "'");
    }
  }
  return out;
}

std::vector<double> kind_pair_matrix(const ParamValues& values, const std::string& key,
                                     const CellRegistry& cells) {
  const std::size_t n = cells.kind_count();
  std::vector<double> matrix(n * n, 0.0);
  std::vector<bool> seen(n * n, false);
  for (const auto& [pair, value] : values.kind_pairs(key)) {
    const KindId a = require_kind(values, key, cells, pair.first);
    const KindId b = require_kind(values, key, cells, pair.second);
    matrix[a * n + b] = matrix[b * n + a] = value;
    seen[a * n + b] = seen[b * n + a] = true;
  }
  for (KindId a = 0; a < n; ++a) {
    for (KindId b = a; b < n; ++b) {
      if (a == kMediumKind && b == kMediumKind) continue;
      if (!seen[a * n + b]) {
        throw values.error(key, "'" + values.path() + "." + key + "' has no value for the pair '" +
                                    cells.kinds()[a].name + ":" + cells.kinds()[b].name + "'");
      }
    }
  }
  return matrix;
}

}  // namespace cellmatrix
