#include "scenario_fuzz_check.hpp"

#include <toml++/toml.h>

#include <exception>
#include <optional>

#include "cellmatrix/core/error.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/scenario/nodal_section.hpp"
#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix::fuzz {
namespace {

constexpr const char* kFile = "fuzz.toml";
constexpr const char* kResolvedFile = "resolved.toml";

// "" if `e` is a well-formed bad-input report.
std::string check_input_error(const InputError& e) {
  if (e.file().empty()) return "InputError without a file: " + e.located_message();
  if (std::string_view(e.what()).empty()) return "InputError without a message: " + e.file();
  return "";
}

// The resolved text reloads (through `load`) and resolves to itself.
template <typename Load>
std::string check_round_trip(const std::string& resolved, Load load) {
  try {
    const std::string again = format_toml(load(resolved).resolved());
    if (again != resolved)
      return "the resolved scenario resolves differently:\n" + resolved +
             "\n---- after reloading ----\n" + again;
  } catch (const InputError& e) {
    return "the resolved scenario is refused: " + e.located_message() + "\n" + resolved;
  }
  return "";
}

std::optional<toml::table> parse_quietly(std::string_view text) {
  try {
    return toml::parse(text, std::string_view(kFile));
  } catch (const toml::parse_error&) {
    return std::nullopt;
  }
}

// Text that does not parse must be refused by the loader's own parse (an InputError at its line).
std::string check_unparsable(std::string_view text, const std::string& directory) {
  (void)load_scenario_text(std::string(text), kFile, directory);
  return "text that TOML cannot parse was accepted";
}

std::string check_nodal(toml::table root) {
  const auto load = [](const std::string& text) {
    return load_nodal_scenario_table(toml::parse(text, std::string_view(kResolvedFile)),
                                     kResolvedFile);
  };
  return check_round_trip(format_toml(load_nodal_scenario_table(std::move(root), kFile).resolved()),
                          load);
}

std::string check_cpm(toml::table root, const std::string& directory) {
  const Scenario scenario = load_scenario_table(std::move(root), kFile, directory);
  const auto load = [&directory](const std::string& resolved) {
    return load_scenario_text(resolved, kResolvedFile, directory);
  };
  if (std::string broken = check_round_trip(format_toml(scenario.resolved()), load);
      !broken.empty()) {
    return broken;
  }
  (void)build_simulation(scenario);
  return "";
}

}  // namespace

std::string check_scenario_text(std::string_view text, const std::string& directory) {
  try {
    // Parsed once: the loaders take the table (load_scenario_text is this parse and
    // load_scenario_table).
    std::optional<toml::table> root = parse_quietly(text);
    if (!root) return check_unparsable(text, directory);
    if (is_nodal_scenario(*root)) return check_nodal(std::move(*root));
    return check_cpm(std::move(*root), directory);
  } catch (const InputError& e) {
    return check_input_error(e);
  } catch (const std::exception& e) {
    return std::string("an exception other than InputError escaped: ") + e.what();
  }
}

}  // namespace cellmatrix::fuzz
