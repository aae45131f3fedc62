// Parameter specifications: one per parameter of every registered scenario object.
//
// A spec drives scenario validation (types, bounds, unknown keys), `cellmatrix describe`,
// the resolved scenario written to each run folder (defaults filled in) and the docs.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace cellmatrix {

enum class ParamType {
  kReal,          // TOML float or integer
  kInteger,       // TOML integer
  kBoolean,       // TOML boolean
  kString,        // free text (e.g. a file name)
  kChoice,        // one of `choices`
  kRealArray,     // array of numbers, e.g. a position [x, y]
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
};

const char* param_type_name(ParamType type);

}  // namespace cellmatrix
