#include "cellmatrix/core/param_spec.hpp"

namespace cellmatrix {

const char* param_type_name(ParamType type) {
  switch (type) {
    case ParamType::kReal:
      return "real";
    case ParamType::kInteger:
      return "integer";
    case ParamType::kBoolean:
      return "boolean";
    case ParamType::kString:
      return "string";
    case ParamType::kChoice:
      return "choice";
    case ParamType::kRealArray:
      return "real array";
    case ParamType::kStringArray:
      return "string array";
    case ParamType::kRealPerKind:
      return "real per kind";
    case ParamType::kKindPairTable:
      return "kind-pair table";
  }
  // Only reachable with a value cast from outside the enum; keeps -Wreturn-type quiet.
  return "unknown";
}

}  // namespace cellmatrix
