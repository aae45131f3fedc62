// Validated parameter values of one scenario object (a TOML table checked against its
// ObjectSpec, every default filled in). Accessors never fail for a key of the spec: the
// validation (core/validate.hpp) has already checked presence, type and bounds.
// Factories use file()/line_of() to report semantic errors (e.g. an unknown kind name).
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cellmatrix/core/error.hpp"

namespace cellmatrix {

class ParamValues {
 public:
  // table: validated, defaults filled; path: dotted path of the table in the scenario
  // (e.g. "energy.area"), used in error messages.
  ParamValues(toml::table table, std::string file, std::string path);

  double real(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  std::string text(const std::string& key) const;  // kString and kChoice
  std::vector<double> reals(const std::string& key) const;
  std::vector<std::string> texts(const std::string& key) const;  // kStringArray
  // kRealPerKind: value per kind name (a single number is returned under the name "*").
  std::map<std::string, double> per_kind(const std::string& key) const;
  // kKindPairTable: value per unordered pair of kind names (pair sorted: first <= second).
  std::map<std::pair<std::string, std::string>, double> kind_pairs(const std::string& key) const;

  bool has(const std::string& key) const;
  const toml::table& table() const { return table_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  int line_of(const std::string& key) const;  // 0 if unknown
  // An InputError about `key` of this object, located at its line.
  InputError error(const std::string& key, const std::string& message) const;

 private:
  const toml::node& node(const std::string& key) const;

  toml::table table_;
  std::string file_;
  std::string path_;
};

}  // namespace cellmatrix
