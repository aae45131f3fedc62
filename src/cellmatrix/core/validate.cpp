#include "cellmatrix/core/validate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "cellmatrix/core/input_files.hpp"

namespace cellmatrix {
namespace {

// ---------------------------------------------------------------------------------------------
// Source locations

bool from_override(const toml::node& node) {
  const auto& source_path = node.source().path;
  return source_path != nullptr && *source_path == kOverrideFile;
}

// An InputError located at `node`. Override nodes were parsed from a one-line snippet, so their
// line says nothing useful: they are reported as file "--set" without a line.
InputError error_at(const toml::node& node, const std::string& file, const std::string& key,
                    const std::string& message) {
  if (from_override(node)) return InputError(kOverrideFile, 0, key, message);
  return InputError(file, static_cast<int>(node.source().begin.line), key, message);
}

std::string join_key(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

// ---------------------------------------------------------------------------------------------
// Building nodes that keep their source region
//
// toml++ deliberately drops the source region when a node is copied; only moves keep it. The
// validated table handed to ParamValues must be a copy (the input is const), yet factories need
// line numbers for their own errors. So a copy is rebuilt from nodes that are parsed, under the
// original source path, from a placeholder literal placed at the original line and column, and
// then given the original value.

// Moves a concrete node out of a parse result into a node of its own.
std::unique_ptr<toml::node> take(toml::node& node) {
  return node.visit([](auto& concrete) -> std::unique_ptr<toml::node> {
    return std::make_unique<std::remove_cvref_t<decltype(concrete)>>(std::move(concrete));
  });
}

const char* placeholder_literal(toml::node_type type) {
  switch (type) {
    case toml::node_type::table:
      return "{}";
    case toml::node_type::array:
      return "[]";
    case toml::node_type::string:
      return "''";
    case toml::node_type::integer:
      return "0";
    case toml::node_type::floating_point:
      return "0.0";
    case toml::node_type::boolean:
      return "false";
    case toml::node_type::date:
      return "1979-05-27";
    case toml::node_type::time:
      return "00:00:00";
    case toml::node_type::date_time:
      return "1979-05-27T00:00:00";
    case toml::node_type::none:
      break;
  }
  throw std::logic_error("placeholder_literal: node without a type");
}

// The value of the document `v = <literal>`, positioned at `where` (same path, line, column).
std::unique_ptr<toml::node> parse_value_at(std::string_view literal,
                                           const toml::source_region& where) {
  std::string doc(where.begin.line > 1 ? where.begin.line - 1 : 0, '\n');
  // "v = " takes 4 columns, so pad to make the value start where the original did.
  if (where.begin.column > 5) doc.append(where.begin.column - 5, ' ');
  doc += "v = ";
  doc += literal;
  toml::table parsed =
      where.path != nullptr ? toml::parse(doc, std::string_view(*where.path)) : toml::parse(doc);
  return take(*parsed.get("v"));
}

// An empty (or zero) node of the same type as `node`, with its source region.
std::unique_ptr<toml::node> empty_like(const toml::node& node) {
  if (node.source().begin.line == 0) {
    return node.visit([](const auto& concrete) -> std::unique_ptr<toml::node> {
      return std::make_unique<std::remove_cvref_t<decltype(concrete)>>();
    });
  }
  return parse_value_at(placeholder_literal(node.type()), node.source());
}

}  // namespace

std::unique_ptr<toml::node> clone_located(const toml::node& node) {
  std::unique_ptr<toml::node> copy = empty_like(node);
  if (const toml::table* table = node.as_table()) {
    toml::table& out = *copy->as_table();
    out.is_inline(table->is_inline());
    for (const auto& [key, child] : *table) {
      out.insert_or_assign(key, std::move(*clone_located(child)));
    }
  } else if (const toml::array* array = node.as_array()) {
    toml::array& out = *copy->as_array();
    for (const toml::node& child : *array) out.push_back(std::move(*clone_located(child)));
  } else {
    node.visit([&copy](const auto& value) {
      using Node = std::remove_cvref_t<decltype(value)>;
      if constexpr (toml::is_value<Node>) {
        auto& out = *copy->as<typename Node::value_type>();
        out = value.get();
        out.flags(value.flags());
      }
    });
  }
  return copy;
}

namespace {

// ---------------------------------------------------------------------------------------------
// Type and bounds checks

const char* toml_type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::string with_article(const toml::node& node) {
  const std::string name = toml_type_name(node);
  const bool vowel = name.find_first_of("aeiou") == 0;
  return (vowel ? "an " : "a ") + name;
}

std::optional<double> number_of(const toml::node& node) {
  if (const auto* real = node.as_floating_point()) return real->get();
  if (const auto* integer = node.as_integer()) return static_cast<double>(integer->get());
  return std::nullopt;
}

// The largest integer parameter without an explicit maximum (INT32_MAX).
constexpr double kLargestCount = 2147483647.0;

// " (unit: Pa)" for a spec with a physical unit, "" otherwise.
std::string unit_note(const ParamSpec& spec) {
  if (spec.unit.empty() || spec.unit == "1") return "";
  return " (unit: " + spec.unit + ")";
}

std::string format_bound(const std::optional<double>& bound, const char* infinity) {
  if (!bound) return infinity;
  // Whole bounds in full (2147483647, not 2.14748e+09); others as the shortest %g.
  if (std::abs(*bound) < 1e16 && *bound == std::floor(*bound)) {
    return std::to_string(static_cast<std::int64_t>(*bound));
  }
  return fmt::format("{:g}", *bound);
}

// "a:b" with two non-empty kind names; whitespace is rejected because kind names never have it
// and ParamValues::kind_pairs splits the key verbatim.
bool is_kind_pair(std::string_view key) {
  const std::size_t colon = key.find(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == key.size()) return false;
  if (key.find(':', colon + 1) != std::string_view::npos) return false;
  return std::none_of(key.begin(), key.end(),
                      [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; });
}

class ValueChecker {
 public:
  explicit ValueChecker(std::string file) : file_(std::move(file)) {}

  // Throws an InputError naming `name` (the full dotted key) if `value` does not fit `spec`.
  void check(const toml::node& value, const ParamSpec& spec, const std::string& name) const {
    switch (spec.type) {
      case ParamType::kReal:
      case ParamType::kInteger:
        check_number(value, spec, name);
        return;
      case ParamType::kBoolean:
        if (!value.is_boolean()) fail_type(value, name, "a boolean");
        return;
      case ParamType::kString:
        if (!value.is_string()) fail_type(value, name, "a string");
        return;
      case ParamType::kChoice:
        check_choice(value, spec, name);
        return;
      case ParamType::kRealArray:
        check_real_array(value, spec, name);
        return;
      case ParamType::kStringArray:
        check_string_array(value, name);
        return;
      case ParamType::kRealPerKind:
        check_real_per_kind(value, spec, name);
        return;
      case ParamType::kKindPairTable:
        check_kind_pair_table(value, spec, name);
        return;
    }
    throw std::logic_error("ValueChecker: unknown ParamType of '" + name + "'");
  }

 private:
  [[noreturn]] void fail(const toml::node& at, const std::string& name,
                         const std::string& message) const {
    throw error_at(at, file_, name, message);
  }

  [[noreturn]] void fail_type(const toml::node& value, const std::string& name,
                              const std::string& expected) const {
    fail(value, name,
         fmt::format("'{}' must be {} (got {})", name, expected, toml_type_name(value)));
  }

  // Numbers of kReal, kInteger and the items of the array and table types; the bounds of the
  // spec apply to every one of them.
  void check_number(const toml::node& value, const ParamSpec& spec, const std::string& name) const {
    if (spec.type == ParamType::kInteger && !value.is_integer()) {
      fail_type(value, name, "an integer");
    }
    const std::optional<double> number = number_of(value);
    if (!number) fail_type(value, name, "a real number");
    // No parameter means anything at inf or nan (an energy or a modulus of inf makes every
    // ΔH nan and the run meaningless), whatever its bounds.
    if (!std::isfinite(*number)) {
      fail(value, name,
           fmt::format("'{}' = {:g} is not a finite number{}", name, *number, unit_note(spec)));
    }
    // Integers are counts, sizes and indices that the model holds in 32 bits: without a stated
    // maximum the largest is 2³¹ − 1 (4294967296 used to wrap to 0).
    const std::optional<double> max =
        spec.max ? spec.max
                 : (spec.type == ParamType::kInteger ? std::optional<double>(kLargestCount)
                                                     : std::nullopt);
    // Written as negated comparisons so that NaN is out of any range.
    const bool below = spec.min && !(*number >= *spec.min);
    const bool above = max && !(*number <= *max);
    if (below || above) {
      const std::string shown = value.is_integer() ? std::to_string(value.as_integer()->get())
                                                   : fmt::format("{:g}", *number);
      fail(value, name,
           fmt::format("'{}' = {} is out of range [{}, {}]{}", name, shown,
                       format_bound(spec.min, "-inf"), format_bound(max, "inf"), unit_note(spec)));
    }
  }

  void check_choice(const toml::node& value, const ParamSpec& spec, const std::string& name) const {
    std::string allowed;
    for (const std::string& choice : spec.choices) {
      if (!allowed.empty()) allowed += ", ";
      allowed += "\"" + choice + "\"";
    }
    const auto* text = value.as_string();
    if (text == nullptr) {
      fail(value, name,
           fmt::format("'{}' must be one of {} (got {})", name, allowed, toml_type_name(value)));
    }
    if (std::find(spec.choices.begin(), spec.choices.end(), text->get()) == spec.choices.end()) {
      fail(value, name,
           fmt::format("'{}' must be one of {} (got \"{}\")", name, allowed, text->get()));
    }
  }

  void check_real_array(const toml::node& value, const ParamSpec& spec,
                        const std::string& name) const {
    const toml::array* array = value.as_array();
    if (array == nullptr) fail_type(value, name, "an array of real numbers");
    for (std::size_t i = 0; i < array->size(); ++i) {
      check_number(*array->get(i), spec, fmt::format("{}[{}]", name, i));
    }
  }

  void check_string_array(const toml::node& value, const std::string& name) const {
    const toml::array* array = value.as_array();
    if (array == nullptr) fail_type(value, name, "an array of strings");
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& item = *array->get(i);
      if (!item.is_string()) fail_type(item, fmt::format("{}[{}]", name, i), "a string");
    }
  }

  void check_real_per_kind(const toml::node& value, const ParamSpec& spec,
                           const std::string& name) const {
    if (value.is_number()) {
      check_number(value, spec, name);
      return;
    }
    const toml::table* table = value.as_table();
    if (table == nullptr) {
      fail_type(value, name, "a real number or a table of real numbers per kind");
    }
    for (const auto& [kind, entry] : *table) check_number(entry, spec, join_key(name, kind.str()));
  }

  void check_kind_pair_table(const toml::node& value, const ParamSpec& spec,
                             const std::string& name) const {
    const toml::table* table = value.as_table();
    if (table == nullptr) {
      fail_type(value, name, "a table of real numbers per kind pair, like {\"a:b\" = 1.0}");
    }
    // "a:b" and "b:a" are the same unordered pair; giving both is ambiguous.
    std::map<std::pair<std::string_view, std::string_view>, std::string_view> seen;
    for (const auto& [key, entry] : *table) {
      const std::string_view pair = key.str();
      const std::string entry_name = join_key(name, pair);
      if (!is_kind_pair(pair)) {
        fail(entry, entry_name,
             fmt::format("'{}': key \"{}\" is not a kind pair (expected \"kind:kind\")", name,
                         pair));
      }
      check_number(entry, spec, entry_name);
      const std::size_t colon = pair.find(':');
      std::pair<std::string_view, std::string_view> kinds{pair.substr(0, colon),
                                                          pair.substr(colon + 1)};
      if (kinds.second < kinds.first) std::swap(kinds.first, kinds.second);
      const auto [it, inserted] = seen.emplace(kinds, pair);
      if (!inserted) {
        fail(entry, entry_name,
             fmt::format("'{}' gives the pair {}:{} twice (\"{}\" and \"{}\")", name, kinds.first,
                         kinds.second, it->second, pair));
      }
    }
  }

  std::string file_;
};

// Sort key that puts entries in the order the user wrote them; overrides come after the file.
std::tuple<bool, toml::source_index, toml::source_index> source_order(const toml::node& node) {
  return {from_override(node), node.source().begin.line, node.source().begin.column};
}

// The spec default of `param`, parsed as the single value "v" of a table. A spec whose default
// does not parse or fails its own checks is a programming error.
toml::table parse_default(const ObjectSpec& spec, const ParamSpec& param) {
  const std::string where = "spec '" + spec.type + "': default of '" + param.key + "'";
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + param.default_toml);
  } catch (const toml::parse_error& e) {
    throw std::logic_error(where + " is not a TOML value: " + std::string(e.description()));
  }
  const toml::node* value = parsed.get("v");
  if (value == nullptr || parsed.size() != 1) {
    throw std::logic_error(where + " is not a single TOML value");
  }
  try {
    ValueChecker("<default>").check(*value, param, param.key);
  } catch (const InputError& e) {
    throw std::logic_error(where + " is invalid: " + e.what());
  }
  return parsed;
}

// ---------------------------------------------------------------------------------------------
// Overrides

std::string trim(std::string_view text) {
  constexpr std::string_view kSpace = " \t\r\n";
  const std::size_t first = text.find_first_not_of(kSpace);
  if (first == std::string_view::npos) return {};
  const std::size_t last = text.find_last_not_of(kSpace);
  return std::string(text.substr(first, last - first + 1));
}

// An override node: parsed under the source path "--set", so that validation can tell it apart
// from the nodes of the scenario file.
std::unique_ptr<toml::node> parse_override_value(const std::string& text) {
  try {
    toml::table parsed = toml::parse("v = " + text, std::string_view(kOverrideFile));
    // More than one key means the text smuggled in a line break and further keys; that is not
    // one value, so it is taken verbatim as a string like any other non-TOML text.
    if (parsed.size() == 1 && parsed.contains("v")) return take(*parsed.get("v"));
  } catch (const toml::parse_error&) {
    // Not a TOML literal: a bare word such as `cell` in `--set init.0.kind=cell`.
  }
  toml::table parsed = toml::parse("v = ''", std::string_view(kOverrideFile));
  std::unique_ptr<toml::node> value = take(*parsed.get("v"));
  *value->as_string() = text;
  return value;
}

std::unique_ptr<toml::node> new_override_table() {
  toml::table parsed = toml::parse("v = {}", std::string_view(kOverrideFile));
  std::unique_ptr<toml::node> table = take(*parsed.get("v"));
  // Written out as a [section] in the resolved scenario, like a table of the file.
  table->as_table()->is_inline(false);
  return table;
}

std::optional<std::size_t> parse_index(std::string_view text) {
  std::size_t index = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), index);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return index;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // One row of the Levenshtein table at a time: row[j] = distance(a[0, i), b[0, j)).
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

toml::table load_toml_file(const std::string& path) {
  const std::string cannot_open = "cannot open scenario file: ";
  // An ifstream happily "opens" a directory and then reads nothing, and blocks on a FIFO;
  // say what is wrong instead.
  if (const std::string problem = input_file_problem(path); !problem.empty()) {
    throw InputError(path, 0, "", cannot_open + "it " + problem);
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path, 0, "",
                     cannot_open + (errno != 0 ? std::strerror(errno) : "cannot be read"));
  }
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", cannot_open + "read error");
  try {
    return toml::parse(content.str(), std::string_view(path));
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<int>(e.source().begin.line), "",
                     std::string(e.description()));
  }
}

void check_keys_and_values(const toml::table& table, const ObjectSpec& spec,
                           const std::string& file, const std::string& path,
                           const std::vector<std::string>& ignored_keys) {
  std::map<std::string_view, const ParamSpec*> params;
  std::vector<std::string> spec_keys;
  for (const ParamSpec& param : spec.params) {
    params.emplace(param.key, &param);
    spec_keys.push_back(param.key);
  }
  const ValueChecker checker(file);

  // toml::table iterates alphabetically; report the first problem in the order the user wrote
  // the keys, which is the order in which they will fix them.
  std::vector<std::pair<std::string_view, const toml::node*>> entries;
  for (const auto& [key, value] : table) entries.emplace_back(key.str(), &value);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return source_order(*a.second) < source_order(*b.second);
  });
  for (const auto& [key, value] : entries) {
    const std::string name = join_key(path, key);
    const auto param = params.find(key);
    if (param != params.end()) {
      checker.check(*value, *param->second, name);
      continue;
    }
    if (std::find(ignored_keys.begin(), ignored_keys.end(), key) != ignored_keys.end()) continue;
    std::string message = "unknown key '" + name + "'";
    // An init-capture: clang before 16 (the libFuzzer build) cannot capture a binding.
    const auto renamed = std::find_if(spec.renamed_keys.begin(), spec.renamed_keys.end(),
                                      [&key = key](const auto& r) { return r.first == key; });
    if (renamed != spec.renamed_keys.end()) {
      message += " (renamed '" + join_key(path, renamed->second) + "')";
    } else if (auto suggestion = closest_match(std::string(key), spec_keys)) {
      message += " (did you mean '" + join_key(path, *suggestion) + "'?)";
    }
    throw error_at(*value, file, name, message);
  }
}

ParamValues validate_object(const toml::table& table, const ObjectSpec& spec,
                            const std::string& file, const std::string& path,
                            const std::vector<std::string>& ignored_keys) {
  check_keys_and_values(table, spec, file, path, ignored_keys);
  for (const ParamSpec& param : spec.params) {
    if (param.default_toml.empty() && !table.contains(param.key)) {
      const std::string name = join_key(path, param.key);
      throw error_at(table, file, name, "missing required key '" + name + "'");
    }
  }

  std::unique_ptr<toml::node> resolved = clone_located(table);
  toml::table& resolved_table = *resolved->as_table();
  for (const ParamSpec& param : spec.params) {
    if (resolved_table.contains(param.key)) continue;
    // Inserted as a copy, which has no source region: a default is in no file, and
    // ParamValues::error() reports it at the line of the table it was added to.
    const toml::table parsed = parse_default(spec, param);
    resolved_table.insert_or_assign(param.key, *parsed.get("v"));
  }
  // Moving (not copying) the table keeps the source regions for ParamValues::line_of().
  return ParamValues(std::move(resolved_table), file, path);
}

Override parse_override(const std::string& text) {
  const std::size_t equals = text.find('=');
  Override result;
  if (equals != std::string::npos) {
    result.path = trim(std::string_view(text).substr(0, equals));
    result.value_text = trim(std::string_view(text).substr(equals + 1));
  }
  if (result.path.empty()) {
    throw InputError(kOverrideFile, 0, "", "expected KEY=VALUE, got '" + text + "'");
  }
  return result;
}

void apply_override(toml::table& root, const Override& change) {
  const std::vector<std::string> parts = split_path(change.path);
  if (std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); })) {
    throw InputError(kOverrideFile, 0, change.path, "invalid key '" + change.path + "'");
  }
  toml::node* current = &root;
  std::string walked;  // dotted path of `current`, for messages
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (toml::table* table = current->as_table()) {
      if (last) {
        table->insert_or_assign(part, std::move(*parse_override_value(change.value_text)));
        return;
      }
      if (!table->contains(part)) {
        // A numeric next component means the user expects an array here; creating a table
        // keyed "0" would hide the mistake until validation reports a baffling unknown key.
        const std::optional<std::size_t> next_index = parse_index(parts[i + 1]);
        if (next_index) {
          throw InputError(
              kOverrideFile, 0, change.path,
              fmt::format("no element {} in '{}'", *next_index, join_key(walked, part)));
        }
        table->insert(part, std::move(*new_override_table()));
      }
      current = table->get(part);
    } else if (toml::array* array = current->as_array()) {
      const std::optional<std::size_t> index = parse_index(part);
      if (!index) {
        throw InputError(
            kOverrideFile, 0, change.path,
            "'" + walked + "' is an array: expected an element number, got '" + part + "'");
      }
      if (*index >= array->size()) {
        throw InputError(kOverrideFile, 0, change.path,
                         fmt::format("no element {} in '{}'", *index, walked));
      }
      if (last) {
        array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(*index),
                       std::move(*parse_override_value(change.value_text)));
        return;
      }
      current = array->get(*index);
    } else {
      throw InputError(kOverrideFile, 0, change.path,
                       fmt::format("'{}' is {}, not a table", walked, with_article(*current)));
    }
    walked = join_key(walked, part);
  }
}

std::string format_toml(const toml::table& table) {
  std::ostringstream out;
  // Without indentation: nested [a.b] sections are flush left, as people write them.
  out << toml::toml_formatter(
      table, toml::toml_formatter::default_flags & ~toml::format_flags::indentation);
  std::string text = std::move(out).str();
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

std::optional<std::string> closest_match(const std::string& word,
                                         const std::vector<std::string>& candidates) {
  const std::string* best = nullptr;
  std::size_t best_distance = 0;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = edit_distance(word, candidate);
    if (best == nullptr || distance < best_distance) {
      best = &candidate;
      best_distance = distance;
    }
  }
  if (best == nullptr || best_distance > std::max<std::size_t>(2, word.size() / 3)) {
    return std::nullopt;
  }
  return *best;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates,
                         const std::string& otherwise) {
  const std::optional<std::string> near = closest_match(word, candidates);
  return near ? " (did you mean '" + *near + "'?)" : otherwise;
}

}  // namespace cellmatrix
