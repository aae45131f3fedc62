#include "cellmatrix/core/param_values.hpp"

#include <optional>
#include <stdexcept>
#include <string_view>

namespace cellmatrix {
namespace {

// Nodes that came from a `--set KEY=VALUE` override carry this source path (see
// core/validate.cpp, which uses the same name). Their line numbers refer to a one-line
// snippet, not to the scenario file, so they are reported as file "--set" without a line.
constexpr std::string_view kOverrideFile = "--set";

bool from_override(const toml::node& node) {
  const auto& source_path = node.source().path;
  return source_path != nullptr && *source_path == kOverrideFile;
}

// A number that validation has checked; integers are accepted where reals are expected
// because TOML users write `temperature = 10` as readily as `10.0`.
std::optional<double> as_number(const toml::node& node) {
  if (const auto* real = node.as_floating_point()) return real->get();
  if (const auto* integer = node.as_integer()) return static_cast<double>(integer->get());
  return std::nullopt;
}

}  // namespace

ParamValues::ParamValues(toml::table table, std::string file, std::string path)
    : table_(std::move(table)), file_(std::move(file)), path_(std::move(path)) {}

const toml::node& ParamValues::node(const std::string& key) const {
  const toml::node* found = table_.get(key);
  if (found == nullptr) {
    // Validation guarantees presence of every spec key, so this is a programming bug (a
    // factory reading a key its spec does not declare), not a user error.
    throw std::logic_error("ParamValues: no key '" + (path_.empty() ? key : path_ + "." + key) +
                           "'");
  }
  return *found;
}

namespace {

[[noreturn]] void throw_wrong_type(const std::string& path, const std::string& key,
                                   const char* expected) {
  throw std::logic_error("ParamValues: '" + (path.empty() ? key : path + "." + key) + "' is not " +
                         expected);
}

}  // namespace

double ParamValues::real(const std::string& key) const {
  if (auto number = as_number(node(key))) return *number;
  throw_wrong_type(path_, key, "a real number");
}

std::int64_t ParamValues::integer(const std::string& key) const {
  if (const auto* value = node(key).as_integer()) return value->get();
  throw_wrong_type(path_, key, "an integer");
}

bool ParamValues::boolean(const std::string& key) const {
  if (const auto* value = node(key).as_boolean()) return value->get();
  throw_wrong_type(path_, key, "a boolean");
}

std::string ParamValues::text(const std::string& key) const {
  if (const auto* value = node(key).as_string()) return value->get();
  throw_wrong_type(path_, key, "a string");
}

std::vector<double> ParamValues::reals(const std::string& key) const {
  const auto* array = node(key).as_array();
  if (array == nullptr) throw_wrong_type(path_, key, "an array");
  std::vector<double> result;
  result.reserve(array->size());
  for (const toml::node& item : *array) {
    auto number = as_number(item);
    if (!number) throw_wrong_type(path_, key, "an array of real numbers");
    result.push_back(*number);
  }
  return result;
}

std::vector<std::string> ParamValues::texts(const std::string& key) const {
  const auto* array = node(key).as_array();
  if (array == nullptr) throw_wrong_type(path_, key, "an array");
  std::vector<std::string> result;
  result.reserve(array->size());
  for (const toml::node& item : *array) {
    const auto* text = item.as_string();
    if (text == nullptr) throw_wrong_type(path_, key, "an array of strings");
    result.push_back(text->get());
  }
  return result;
}

std::map<std::string, double> ParamValues::per_kind(const std::string& key) const {
  const toml::node& value = node(key);
  if (auto number = as_number(value)) return {{"*", *number}};
  const auto* table = value.as_table();
  if (table == nullptr) throw_wrong_type(path_, key, "a number or a table of numbers");
  std::map<std::string, double> result;
  for (const auto& [kind, entry] : *table) {
    auto number = as_number(entry);
    if (!number) throw_wrong_type(path_, key, "a table of numbers");
    result.emplace(std::string(kind.str()), *number);
  }
  return result;
}

std::map<std::pair<std::string, std::string>, double> ParamValues::kind_pairs(
    const std::string& key) const {
  const auto* table = node(key).as_table();
  if (table == nullptr) throw_wrong_type(path_, key, "a kind-pair table");
  std::map<std::pair<std::string, std::string>, double> result;
  for (const auto& [pair_key, entry] : *table) {
    const std::string_view text = pair_key.str();
    const std::size_t colon = text.find(':');
    auto number = as_number(entry);
    if (colon == std::string_view::npos || !number) {
      throw_wrong_type(path_, key, "a kind-pair table of numbers");
    }
    std::string first(text.substr(0, colon));
    std::string second(text.substr(colon + 1));
    // The pair is unordered: J(a,b) = J(b,a), so callers look it up in one canonical order.
    if (second < first) std::swap(first, second);
    result.emplace(std::make_pair(std::move(first), std::move(second)), *number);
  }
  return result;
}

bool ParamValues::has(const std::string& key) const {
  return table_.contains(key);
}

int ParamValues::line_of(const std::string& key) const {
  const toml::node* found = table_.get(key);
  if (found == nullptr || from_override(*found)) return 0;
  return static_cast<int>(found->source().begin.line);
}

InputError ParamValues::error(const std::string& key, const std::string& message) const {
  const std::string full_key = path_.empty() ? key : path_ + "." + key;
  const toml::node* found = table_.get(key);
  // A key without a line of its own (absent, or filled in from the spec default) is reported
  // at the table it belongs to, which is where the user would add or fix it.
  const toml::node& where = (found != nullptr && found->source().begin.line > 0)
                                ? *found
                                : static_cast<const toml::node&>(table_);
  if (from_override(where)) return InputError(std::string(kOverrideFile), 0, full_key, message);
  return InputError(file_, static_cast<int>(where.source().begin.line), full_key, message);
}

}  // namespace cellmatrix
