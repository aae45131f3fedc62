// `cellmatrix sweep SCENARIO --vary KEY=v1,v2,... [--vary ...] --replicates N [--jobs J]
//  --out DIR [--set KEY=VALUE ...] [--mcs M] [--quiet]`
//
// Every combination of the varied values × N replicates is one ordinary run folder,
// DIR/runs/run_NNNNNN/ (what `cellmatrix run` writes), run on J threads and, when launched by
// mpirun or srun, over the MPI ranks (sweep_mpi.hpp). DIR/runs.csv tracks every run and
// DIR/summary.csv holds the final measures of the finished ones; DIR/sweep.json records what
// was asked, so that the same command resumes a killed sweep and a different one is refused.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

namespace cellmatrix::cli {

// A count option (--mcs, --checkpoint-every, --seed): digits only and at most `largest` (the
// bound of the scenario file's key: 2³¹ − 1 for MCS counts, 2⁶³ − 1 for seeds), so that
// "--mcs -5" is one line ("--mcs: must be a whole number in [0, 2147483647], not '-5'") and
// --mcs/--seed are checked as strictly as the file.
inline CLI::Validator whole_number(std::uint64_t largest = 2147483647u) {
  return CLI::Validator(
      [largest](std::string& text) -> std::string {
        const std::size_t start = !text.empty() && text[0] == '+' ? 1 : 0;
        const bool digits =
            text.size() > start && text.find_first_not_of("0123456789", start) == std::string::npos;
        std::uint64_t value = 0;
        const bool parsed =
            digits && std::from_chars(text.data() + start, text.data() + text.size(), value).ec ==
                          std::errc();
        if (parsed && value <= largest) return std::string();
        return "must be a whole number in [0, " + std::to_string(largest) + "], not '" + text + "'";
      },
      "COUNT", "whole number");
}

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> vary;  // "KEY=v1,v2,..." texts, in order
  int replicates = 1;
  int jobs = 0;  // worker threads per process; 0: the CPUs this process may run on
  std::string out;
  std::vector<std::string> overrides;  // --set texts
  std::int64_t mcs = -1;               // -1: simulation.mcs of the scenario
  bool quiet = false;
  std::int64_t checkpoint_every = 0;  // > 0: each run checkpoints every K MCS (resumable)
};

// Registers the `sweep` subcommand, parsing into `options` (which must outlive the parse).
CLI::App* add_sweep_subcommand(CLI::App& app, SweepOptions& options);

// Exit status: 0 every run done, 1 some run failed (or another failure), 2 bad input.
int sweep_command(const SweepOptions& options);

}  // namespace cellmatrix::cli
