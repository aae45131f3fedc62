// libFuzzer target for the TOML → validated-scenario path (issue 15), built with clang under
// ASan + UBSan by `make libfuzzer` (CMake option CELLMATRIX_LIBFUZZER). Every input goes
// through fuzz::check_scenario_text; a broken property aborts with its description, so that
// libFuzzer keeps the input as a crash artifact.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "cellmatrix/core/memory_budget.hpp"
#include "scenario_fuzz_check.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  // A scenario may ask for any lattice: one of 46000² sites must be refused by the budget
  // check, not allocated. 256 MiB keeps every accepted build fast and far below -rss_limit_mb.
  cellmatrix::set_memory_budget_bytes(std::uint64_t{256} << 20);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string broken = cellmatrix::fuzz::check_scenario_text(text, CELLMATRIX_FUZZ_INPUTS);
  if (!broken.empty()) {
    std::fprintf(stderr, "scenario_fuzzer: %s\n", broken.c_str());
    std::abort();
  }
  return 0;
}
