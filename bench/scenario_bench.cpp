// Whole-run benchmark of the chapter 2 network layout without substrate (issue 2, §7):
// 300×300 sites, ≈450 cells of target area 50, Moore copy neighbourhood, order-2 adhesion,
// relative area constraint, T = 1 — scenarios/cpm/network_layout.toml.
//
// The cells first grow from one-pixel seeds (warm-up, not timed); then `repeats` blocks of
// `block` MCS are timed on one thread and the median is reported. Prints one line per headline
// figure: `bench: NAME VALUE UNIT`.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "cellmatrix/scenario/scenario.hpp"

using namespace cellmatrix;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const int warmup = argc > 1 ? std::atoi(argv[1]) : 200;
  const int block = argc > 2 ? std::atoi(argv[2]) : 200;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 7;
  const Scenario scenario =
      load_scenario(CELLMATRIX_SOURCE_DIR "/scenarios/cpm/network_layout.toml");
  Simulation simulation = build_simulation(scenario);
  simulation.run(warmup);
  const double sites = static_cast<double>(simulation.state().lattice().site_count());
  std::vector<double> seconds_per_mcs;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    simulation.run(block);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    seconds_per_mcs.push_back(s / block);
  }
  const double per_mcs = median(seconds_per_mcs);
  std::fprintf(stderr, "network300: %u cells, %d warm-up MCS, median of %d × %d MCS\n",
               simulation.state().cells().cell_count() - 1, warmup, repeats, block);
  std::printf("bench: cpm_network300_mcs_per_s %.4g 1/s\n", 1.0 / per_mcs);
  std::printf("bench: cpm_network300_attempts_per_s %.4g 1/s\n", sites / per_mcs);
  return 0;
}
