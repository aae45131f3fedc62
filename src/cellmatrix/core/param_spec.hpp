// Parameter specifications: one per parameter of every registered scenario object.
//
// A spec drives scenario validation (types, bounds, unknown keys), `cellmatrix describe`,
// the resolved scenario written to each run folder (defaults filled in) and the docs.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cellmatrix {

enum class ParamType {
  kReal,          // TOML float or integer
  kInteger,       // TOML integer
  kBoolean,       // TOML boolean
  kString,        // free text (e.g. a file name)
  kChoice,        // one of `choices`
  kRealArray,     // array of numbers, e.g. a position [x, y]
  kStringArray,   // array of strings, e.g. measure names ["compactness", "branch_count"]
  kRealPerKind,   // a number for every cell kind: either one number for all kinds, or an
                  // inline table {kind_name = number, ...} covering every non-medium kind
  kKindPairTable  // inline table {"a:b" = number, ...} over unordered pairs of kind names
};

struct ParamSpec {
  std::string key;
  ParamType type = ParamType::kReal;
  std::string unit;           // "1" for dimensionless; "sites", "µm", "Pa", "MCS", ...
  std::optional<double> min;  // inclusive bounds, checked on every number (also array items)
  std::optional<double> max;
  std::string default_toml;  // default as a TOML value literal ("1.0", "\"moore\"", "[0, 0]");
                             // empty = the key is required
  std::string doc;           // one line
  std::vector<std::string> choices;  // kChoice only
};

// What a `type = "..."` selects: one factory in one registry, with its parameters.
struct ObjectSpec {
  std::string type;
  std::string doc;  // one line: what it is, with the thesis equation
  std::vector<ParamSpec> params;
  // Keys that were renamed (old name → new name), so that an old scenario gets told the new
  // name instead of a bare "unknown key".
  std::vector<std::pair<std::string, std::string>> renamed_keys = {};
};

const char* param_type_name(ParamType type);

// A ParamSpec from positional arguments (GCC warns on designated initialisers that leave
// members out, so specs are built through this one helper).
inline ParamSpec make_param(std::string key, ParamType type, std::string unit,
                            std::optional<double> min, std::optional<double> max,
                            std::string default_toml, std::string doc,
                            std::vector<std::string> choices = {}) {
  return {std::move(key),          type,           std::move(unit),   min, max,
          std::move(default_toml), std::move(doc), std::move(choices)};
}

}  // namespace cellmatrix
