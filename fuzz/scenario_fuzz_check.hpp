// The properties the libFuzzer target (fuzz/scenario_fuzzer.cpp) checks on every input, as a
// plain function so that the GoogleTest suite replays the corpus and the found regressions
// through the same code in the ordinary build (tests: FuzzCorpus.*).
#pragma once

#include <string>
#include <string_view>

namespace cellmatrix::fuzz {

// Runs `text` through the path of `cellmatrix validate`: TOML parse, section validation and
// conversion (CPM or Nodal), and the Simulation build, with files named by the scenario
// resolved against `directory`. Returns "" when every property holds, else what broke:
//   - bad input ends in an InputError whose message is non-empty and names a file;
//   - no other exception escapes (those are bugs: the CLI would report them as exit 1);
//   - an accepted scenario's resolved form (the run folder's scenario.toml) is accepted again
//     and resolves to the same text, so that every run folder can be rerun and resumed.
// Memory errors, overflows and undefined behaviour are the sanitizers' to catch.
std::string check_scenario_text(std::string_view text, const std::string& directory);

}  // namespace cellmatrix::fuzz
