// The CLI's commands. Each returns the process exit status: 0 success, 2 bad input
// (scenario errors are printed as one line `error: FILE:LINE: message`), 1 other failures.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cellmatrix::cli {

struct RunOptions {
  std::string scenario;  // empty: the built-in default
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  std::optional<std::int64_t> mcs;
  std::string out;  // run folder; empty: runs/<scenario name>
  bool quiet = false;
};

int run_command(const RunOptions& options);
int validate_command(const std::string& scenario, const std::vector<std::string>& overrides);
int describe_command(const std::string& type);

}  // namespace cellmatrix::cli
