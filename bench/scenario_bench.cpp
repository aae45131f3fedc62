// Whole-scenario benchmarks, single-threaded; each prints `bench: NAME VALUE UNIT` lines.
//
//  * cpm_network300: the chapter 2 network layout without substrate (issue 2, §7):
//    scenarios/cpm/network_layout.toml — 300×300, ≈450 cells of 50 sites, Moore copies,
//    order-2 adhesion, relative area constraint, T = 1. Copy attempts per second.
//  * coupled_network300: one coupled MCS of scenarios/ch2/network.toml at 10 kPa (traction →
//    solve → strain → CPM), default solver (and the direct one); and coupled_network1000: the
//    same density on 1000×1000. Milliseconds per MCS, split by phase, the strain error of the
//    last solve against the exact solution, and for 1000² the peak resident memory.
//  * stiffening_network300: scenarios/ch7/stiffening_network.toml, the same network on the
//    power-law stiffening (hyperelastic) matrix, Newton each MCS; ms per MCS and the strain
//    error of the last solve against a Newton solve to 1e-11.
//
// The cells first grow from one-pixel seeds (warm-up, not timed); then blocks of MCS are timed
// and the median block is reported.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/substrate/hyperelastic.hpp"
#include "cellmatrix/substrate/linear_solver.hpp"
#include "cellmatrix/substrate/substrate.hpp"

using namespace cellmatrix;

namespace {

struct BlockTiming {
  double seconds_per_mcs;
  std::map<std::string, double> phase_seconds_per_mcs;
};

// Times `repeats` blocks of `block` MCS after `warmup` MCS; returns the median block.
BlockTiming time_blocks(Simulation& simulation, int warmup, int block, int repeats) {
  simulation.run(warmup);
  std::vector<BlockTiming> blocks;
  for (int r = 0; r < repeats; ++r) {
    std::map<std::string, double> before;
    for (const PhaseTiming& p : simulation.phase_timings()) before[p.name] = p.seconds;
    const auto start = std::chrono::steady_clock::now();
    simulation.run(block);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    BlockTiming t{s / block, {}};
    for (const PhaseTiming& p : simulation.phase_timings()) {
      t.phase_seconds_per_mcs[p.name] = (p.seconds - before[p.name]) / block;
    }
    blocks.push_back(t);
  }
  std::sort(blocks.begin(), blocks.end(), [](const BlockTiming& a, const BlockTiming& b) {
    return a.seconds_per_mcs < b.seconds_per_mcs;
  });
  return blocks[blocks.size() / 2];
}

void cpm_network300() {
  Simulation simulation =
      build_simulation(load_scenario(CELLMATRIX_SOURCE_DIR "/scenarios/cpm/network_layout.toml"));
  const double sites = static_cast<double>(simulation.state().lattice().site_count());
  const BlockTiming t = time_blocks(simulation, 200, 200, 7);
  std::fprintf(stderr, "cpm_network300: %u cells, median of 7 × 200 MCS after 200\n",
               simulation.state().cells().cell_count() - 1);
  std::printf("bench: cpm_network300_mcs_per_s %.4g 1/s\n", 1.0 / t.seconds_per_mcs);
  std::printf("bench: cpm_network300_attempts_per_s %.4g 1/s\n", sites / t.seconds_per_mcs);
}

std::string tolerance_text(double tolerance) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", tolerance);
  return text;
}

// The strain error of the simulation's last solve (a warm-started one at the solver's own
// tolerance) relative to the largest strain, against the exact solution of the same load: the
// direct solver's up to 300² (≈ 180 000 DOFs), beyond that multigrid at tolerance 1e-11 from
// zero (within ~1e-9 of exact, and a direct factor of 1000² would take gigabytes).
double strain_error(const Simulation& simulation) {
  const Substrate& substrate = *simulation.substrate();
  const ElasticProblem& problem = substrate.problem();
  const bool small = problem.mesh.dof_count() <= 400000;
  std::unique_ptr<LinearSolver> exact =
      small ? make_direct_solver() : make_multigrid_solver({1e-11, 10000});
  exact->setup(problem);
  std::vector<double> reference(substrate.total_load().size(), 0.0);
  exact->solve(substrate.total_load(), reference);
  return strain_difference(problem.mesh, reference, substrate.displacement()).relative();
}

// The largest resident set of this process so far, in MB (getrusage's ru_maxrss is in KiB).
double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024.0 / 1e6;
}

// The coupled network (scenarios/ch2/network.toml) on size² sites with `solver` (empty: the
// scenario's default) and `tolerance` (0: the default).
// With report_peak_rss, the process's peak resident memory before the strain-error check (whose
// exact reference solve would count otherwise): the run's own when it is the process's first.
void coupled(const char* name, int size, const std::string& solver, double tolerance, int warmup,
             int block, int repeats, bool report_peak_rss = false) {
  ScenarioOptions options;
  options.overrides = {"lattice.width=" + std::to_string(size),
                       "lattice.height=" + std::to_string(size)};
  if (!solver.empty()) options.overrides.push_back("substrate.solver=" + solver);
  if (tolerance > 0) {
    options.overrides.push_back("substrate.tolerance=" + tolerance_text(tolerance));
  }
  const auto setup_start = std::chrono::steady_clock::now();
  Simulation simulation =
      build_simulation(load_scenario(CELLMATRIX_SOURCE_DIR "/scenarios/ch2/network.toml", options));
  const double setup =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - setup_start).count();
  const BlockTiming t = time_blocks(simulation, warmup, block, repeats);
  std::fprintf(
      stderr, "%s: %u cells, %s solver, setup %.2f s, median of %d × %d MCS after %d:", name,
      simulation.state().cells().cell_count() - 1,
      std::string(simulation.substrate()->solver().name()).c_str(), setup, repeats, block, warmup);
  for (const auto& [phase, seconds] : t.phase_seconds_per_mcs) {
    std::fprintf(stderr, " %s %.2f ms", phase.c_str(), 1e3 * seconds);
  }
  const Substrate& substrate = *simulation.substrate();
  std::fprintf(stderr, " (%.2f iterations per solve)\n",
               static_cast<double>(substrate.total_iterations()) / std::max(substrate.solves(), 1));
  std::printf("bench: %s_ms_per_mcs %.4g ms\n", name, 1e3 * t.seconds_per_mcs);
  for (const auto& [phase, seconds] : t.phase_seconds_per_mcs) {
    std::printf("bench: %s_%s_ms %.4g ms\n", name, phase.c_str(), 1e3 * seconds);
  }
  if (report_peak_rss) std::printf("bench: %s_peak_rss_mb %.0f MB\n", name, peak_rss_mb());
  std::printf("bench: %s_strain_error %.2g 1\n", name, strain_error(simulation));
}

// The strain error of the last hyperelastic (Newton) solve relative to the largest strain,
// against a Newton solve of the same load to 1e-11 from rest, preconditioned by the direct
// factor (quadratic convergence: exact to rounding).
double hyperelastic_strain_error(const Simulation& simulation) {
  const Substrate& substrate = *simulation.substrate();
  const ElasticProblem& problem = substrate.problem();
  HyperelasticParams tight = substrate.hyperelasticity()->params();
  tight.tolerance = 1e-11;
  tight.max_iterations = 100;
  std::unique_ptr<LinearSolver> direct = make_direct_solver();
  direct->setup(problem);
  std::vector<double> reference(substrate.total_load().size(), 0.0);
  HyperelasticSolver(tight).solve(problem, *direct, substrate.total_load(), reference);
  return strain_difference(problem.mesh, reference, substrate.displacement()).relative();
}

// scenarios/ch7/stiffening_network.toml: the 300² network on the power-law stiffening matrix,
// Newton each MCS (multigrid-preconditioned flexible CG).
void stiffening_network300() {
  Simulation simulation = build_simulation(
      load_scenario(CELLMATRIX_SOURCE_DIR "/scenarios/ch7/stiffening_network.toml"));
  const BlockTiming t = time_blocks(simulation, 50, 10, 3);
  const Substrate& substrate = *simulation.substrate();
  std::fprintf(stderr,
               "stiffening_network300: median of 3 × 10 MCS after 50: %.2f Newton and %.1f CG "
               "iterations per solve\n",
               static_cast<double>(substrate.hyperelasticity()->total_newton_iterations()) /
                   substrate.solves(),
               static_cast<double>(substrate.total_iterations()) / substrate.solves());
  std::printf("bench: stiffening_network300_ms_per_mcs %.4g ms\n", 1e3 * t.seconds_per_mcs);
  for (const auto& [phase, seconds] : t.phase_seconds_per_mcs) {
    std::printf("bench: stiffening_network300_%s_ms %.4g ms\n", phase.c_str(), 1e3 * seconds);
  }
  std::printf("bench: stiffening_network300_strain_error %.2g 1\n",
              hyperelastic_strain_error(simulation));
}

// One MCS of the chapter 4 Figure 2 set-up: 200×200, one spreading cell, 50 kPa, model M2
// (stall forces → adhesion sub-steps → solve → strain → CPM → re-seed).
void fa_figure2() {
  ScenarioOptions options;
  options.overrides = {"substrate.youngs_modulus=50000"};
  Simulation simulation = build_simulation(
      load_scenario(CELLMATRIX_SOURCE_DIR "/scenarios/ch4/m2_elongation.toml", options));
  const BlockTiming t = time_blocks(simulation, 50, 20, 5);
  std::fprintf(stderr, "fa_figure2: median of 5 × 20 MCS after 50:");
  for (const auto& [phase, seconds] : t.phase_seconds_per_mcs) {
    std::fprintf(stderr, " %s %.2f ms", phase.c_str(), 1e3 * seconds);
  }
  std::fprintf(stderr, "\n");
  std::printf("bench: fa_figure2_ms_per_mcs %.4g ms\n", 1e3 * t.seconds_per_mcs);
  for (const auto& [phase, seconds] : t.phase_seconds_per_mcs) {
    std::printf("bench: fa_figure2_%s_ms %.4g ms\n", phase.c_str(), 1e3 * seconds);
  }
  std::printf("bench: fa_figure2_strain_error %.2g 1\n", strain_error(simulation));
}

// The fig. 4.5 durotaxis set-up (500×200, gradient 20 Pa/µm, multigrid): ms per MCS once the
// cell has spread (MCS 300-400), and the 10000-MCS run time this projects (issue 4 target: under
// 15 minutes). The cell's area stays near its plateau (≈ 800-1000 sites) for the whole run, so
// the per-MCS cost after spreading is representative.
void durotaxis() {
  Simulation simulation =
      build_simulation(load_scenario(CELLMATRIX_SOURCE_DIR "/scenarios/ch4/durotaxis.toml"));
  const BlockTiming t = time_blocks(simulation, 300, 20, 5);
  std::fprintf(stderr, "durotaxis: median of 5 × 20 MCS after 300:");
  for (const auto& [phase, seconds] : t.phase_seconds_per_mcs) {
    std::fprintf(stderr, " %s %.2f ms", phase.c_str(), 1e3 * seconds);
  }
  std::fprintf(stderr, "\n");
  std::printf("bench: durotaxis_ms_per_mcs %.4g ms\n", 1e3 * t.seconds_per_mcs);
  std::printf("bench: durotaxis10000_projected_min %.3g min\n", 1e4 * t.seconds_per_mcs / 60);
  std::printf("bench: durotaxis_strain_error %.2g 1\n", strain_error(simulation));
}

// One MCS of the chapter 6 branching set-up: 450×450, ≈1000 cells, 15 field steps of 0.2 s and
// one CPM sweep (timed after the 100 settling MCS, when the field runs).
void branching450() {
  Simulation simulation =
      build_simulation(load_scenario(CELLMATRIX_SOURCE_DIR "/scenarios/ch6/branching.toml"));
  const BlockTiming t = time_blocks(simulation, 120, 50, 5);
  std::fprintf(stderr, "branching450: median of 5 × 50 MCS after 120:");
  for (const auto& [phase, seconds] : t.phase_seconds_per_mcs) {
    std::fprintf(stderr, " %s %.2f ms", phase.c_str(), 1e3 * seconds);
  }
  std::fprintf(stderr, "\n");
  std::printf("bench: branching450_ms_per_mcs %.4g ms\n", 1e3 * t.seconds_per_mcs);
}

}  // namespace

int main(int argc, char** argv) {
  // Optional argument: run only the benchmarks whose name contains it.
  const std::string only = argc > 1 ? argv[1] : "";
  // `cost_curve SIZE`: only the coupled network on SIZE² with the default solver, in a process
  // of its own so that its peak RSS is its own (scripts/cost_curve.py).
  if (only == "cost_curve" && argc > 2) {
    const int size = std::atoi(argv[2]);
    const std::string name = "cost_curve_" + std::to_string(size);
    coupled(name.c_str(), size, "", 0.0, 60, size >= 1000 ? 3 : 10, 3, true);
    return 0;
  }
  auto wanted = [&](const char* name) { return only.empty() || std::strstr(name, only.c_str()); };
  // First, so that the process's peak resident memory is this run's own.
  if (wanted("coupled_network1000")) {
    coupled("coupled_network1000", 1000, "", 0.0, 20, 5, 3, true);
  }
  if (wanted("cpm_network300")) cpm_network300();
  // The default solver (multigrid at its default tolerance), and the direct one beside it.
  if (wanted("coupled_network300")) coupled("coupled_network300", 300, "", 0.0, 100, 20, 5);
  if (wanted("coupled_network300_direct")) {
    coupled("coupled_network300_direct", 300, "direct", 0.0, 100, 20, 5);
  }
  if (wanted("fa_figure2")) fa_figure2();
  if (wanted("durotaxis")) durotaxis();
  if (wanted("stiffening_network300")) stiffening_network300();
  if (wanted("branching450")) branching450();
  // Not in `make bench`: the coupled 300² network with multigrid over a range of tolerances,
  // for choosing the default (ms/MCS against the strain error).
  if (only == "tolerance_scan") {
    for (const double tolerance : {1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 1e-5}) {
      coupled(("scan_" + tolerance_text(tolerance)).c_str(), 300, "multigrid", tolerance, 100, 20,
              3);
    }
  }
  return 0;
}
