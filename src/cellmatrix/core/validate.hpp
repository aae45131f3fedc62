// Scenario input: reading TOML files, checking object tables against their ObjectSpec, and
// `--set KEY=VALUE` overrides from the command line.
//
// Error locations: nodes read from a file keep their line (toml++ source regions), and the
// validation reports them against the file name it is given. Nodes written by
// apply_override() carry the source path kOverrideFile ("--set"), so errors about them read
// `error: --set: ...` (file "--set", line 0) instead of pointing at an unrelated file line.
// ParamValues (core/param_values.cpp) follows the same rule.
#pragma once

#include <toml++/toml.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"

namespace cellmatrix {

// Pseudo file name of values given with --set.
inline constexpr char kOverrideFile[] = "--set";

// Reads and parses a TOML file. Throws InputError(path, 0, "", "cannot open scenario file:
// ...") if it cannot be read and InputError(path, line, "", description) if it is malformed.
toml::table load_toml_file(const std::string& path);

// Checks `table` (the scenario object at dotted `path`, e.g. "energy.area"; "" for the root)
// against `spec`: unknown keys (keys in `ignored_keys` are allowed and kept as they are),
// types, bounds and required keys; then fills in the defaults of absent optional keys.
// Throws InputError for the first problem in file order.
// The first half of validate_object: unknown keys, types and bounds, but not missing keys.
// A scenario runs it over every section first, so that a typo is reported before a missing
// key of another section.
void check_keys_and_values(const toml::table& table, const ObjectSpec& spec,
                           const std::string& file, const std::string& path,
                           const std::vector<std::string>& ignored_keys = {"type"});

// A deep copy of `node` that keeps the source regions of the node and all its children (a
// plain toml++ copy drops them), so that errors about the copy still name their lines.
std::unique_ptr<toml::node> clone_located(const toml::node& node);

ParamValues validate_object(const toml::table& table, const ObjectSpec& spec,
                            const std::string& file, const std::string& path,
                            const std::vector<std::string>& ignored_keys = {"type"});

// One `--set KEY=VALUE` argument.
struct Override {
  std::string path;        // dotted; numeric components index arrays ("init.0.count")
  std::string value_text;  // a TOML value literal, or a bare word taken as a string
};

// Splits at the first '=' and trims both sides. Throws InputError("--set", 0, "", ...) for
// text without '=' or with an empty key.
Override parse_override(const std::string& text);

// Sets the value at `change.path` in `root`, creating missing intermediate tables. Throws
// InputError("--set", 0, path, ...) for a missing array element or a path through a value.
void apply_override(toml::table& root, const Override& change);

// TOML text of `table` (used to write the resolved scenario). Floats are written with 17
// significant digits (toml++ as packaged by Debian), so they read back bit-exactly.
std::string format_toml(const toml::table& table);

// The candidate nearest to `word` by edit distance, if it is close enough to be a plausible
// typo: distance <= max(2, word length / 3). Ties go to the earlier candidate.
std::optional<std::string> closest_match(const std::string& word,
                                         const std::vector<std::string>& candidates);
// " (did you mean 'X'?)" for the closest match X of `word`, else `otherwise`: the tail of every
// "unknown NAME" message.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates,
                         const std::string& otherwise = "");

}  // namespace cellmatrix
