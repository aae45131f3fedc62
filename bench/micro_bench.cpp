// Micro-benchmarks: ΔH per energy term, the connectivity test, and one MCS of the network
// layout (300×300, ≈450 cells of 50 sites) with each sampler.
#include <benchmark/benchmark.h>

#include <vector>

#include "cellmatrix/core/stream_ids.hpp"
#include "cellmatrix/coupling/cell_sources.hpp"
#include "cellmatrix/fields/reaction_diffusion.hpp"
#include "cellmatrix/nodal/nodal_model.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/substrate/linear_solver.hpp"
#include "cellmatrix/traction/fma_traction.hpp"

using namespace cellmatrix;

namespace {

Simulation grown_network() {
  Simulation s =
      build_simulation(load_scenario(CELLMATRIX_SOURCE_DIR "/scenarios/cpm/network_layout.toml"));
  s.run(200);
  return s;
}

// Copy attempts between different cells, sampled from the grown network.
std::vector<CopyAttempt> boundary_attempts(const CpmState& state, std::size_t count) {
  const Lattice& lattice = state.lattice();
  RandomStream random(1, stream_number(StreamId::kStatisticalTest), 0);
  const auto moore = Neighbourhood::of_order(2).offsets();
  std::vector<CopyAttempt> attempts;
  while (attempts.size() < count) {
    const SiteIndex target =
        lattice.index_of_nth(random.below(static_cast<std::uint32_t>(lattice.site_count())));
    const Offset d = moore[random.below(8)];
    const SiteIndex source = target + lattice.padded_offset(d);
    const CellId s = lattice.at(source), t = lattice.at(target);
    if (s == kOutsideLattice || s == t) continue;
    attempts.push_back({source, target, s, t, d.dx, d.dy});
  }
  return attempts;
}

void BM_TermDelta(benchmark::State& bench_state, std::size_t term_index) {
  const Simulation sim = grown_network();
  const auto attempts = boundary_attempts(sim.state(), 4096);
  const EnergyTerm& term = *sim.hamiltonian().terms().at(term_index);
  bench_state.SetLabel(std::string(term.name()));
  std::size_t i = 0;
  for (auto _ : bench_state) {
    benchmark::DoNotOptimize(term.delta_energy(attempts[i++ & 4095], sim.state()));
  }
}
BENCHMARK_CAPTURE(BM_TermDelta, adhesion, 0);
BENCHMARK_CAPTURE(BM_TermDelta, area_relative, 1);

void BM_Connectivity(benchmark::State& bench_state) {
  const Simulation sim = grown_network();
  const auto attempts = boundary_attempts(sim.state(), 4096);
  const CopyConstraint& constraint = *sim.hamiltonian().constraints().at(0);
  std::size_t i = 0;
  for (auto _ : bench_state) {
    benchmark::DoNotOptimize(constraint.allows(attempts[i++ & 4095], sim.state()));
  }
}
BENCHMARK(BM_Connectivity);

void BM_Mcs(benchmark::State& bench_state, SamplerKind kind) {
  Simulation sim = grown_network();
  auto sampler = make_sampler(kind, sim.state().lattice(), Neighbourhood::of_order(2));
  std::uint64_t mcs = 0;
  for (auto _ : bench_state) {
    RandomStream random(1, stream_number(StreamId::kMetropolis), mcs++);
    benchmark::DoNotOptimize(sampler->sweep(sim.state(), sim.hamiltonian(), 1.0, random));
  }
  bench_state.counters["attempts/s"] = benchmark::Counter(
      static_cast<double>(sim.state().lattice().site_count()) * bench_state.iterations(),
      benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Mcs, boundary, SamplerKind::kBoundary)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Mcs, plain, SamplerKind::kPlain)->Unit(benchmark::kMillisecond);

// The line-of-sight FMA traction (ch. 3 eq. 3.10) of every cell of the grown 300×300
// network (≈ 450 cells of ≈ 50 sites). The 1000-node focal-adhesion cell is timed in the
// scenario bench (fa_figure2_stall_forces_ms).
void BM_FmaLineOfSight(benchmark::State& bench_state) {
  const Simulation sim = grown_network();
  const FmaTraction traction(FmaParams{});
  std::vector<Vec2> force(traction_node_count(sim.state().lattice()));
  for (auto _ : bench_state) {
    traction.compute(sim.state(), force);
    benchmark::DoNotOptimize(force.data());
  }
}
BENCHMARK(BM_FmaLineOfSight)->Unit(benchmark::kMillisecond);

// One substrate solve of a 300×300 (or 1000×1000) fixed-border problem with random interior
// loads, per solver (setup/factorisation excluded).
void BM_SubstrateSolve(benchmark::State& bench_state, const char* solver_name) {
  const int n = static_cast<int>(bench_state.range(0));
  ElasticProblem problem;
  problem.mesh = {n, n, 2.5e-6};
  problem.youngs_modulus = ElementModuli(n, n, 10e3);
  problem.fixed = fixed_border(problem.mesh);
  std::vector<double> load(static_cast<std::size_t>(problem.mesh.dof_count()), 0.0);
  RandomStream random(1, stream_number(StreamId::kStatisticalTest), 0);
  for (std::size_t d = 0; d < load.size(); ++d) {
    if (!problem.fixed[d]) load[d] = 1e-6 * (random.uniform() - 0.5);
  }
  std::unique_ptr<LinearSolver> solver;
  const std::string name = solver_name;
  if (name == "direct") solver = make_direct_solver();
  if (name == "multigrid") solver = make_multigrid_solver({1e-8, 1000});
  if (name == "jacobi_pcg") solver = make_jacobi_pcg_solver({1e-5, 100000});
  solver->setup(problem);
  std::vector<double> u(load.size(), 0.0);
  int iterations = 0;
  for (auto _ : bench_state) {
    std::fill(u.begin(), u.end(), 0.0);
    iterations = solver->solve(load, u).iterations;
  }
  bench_state.counters["iterations"] = iterations;
}
BENCHMARK_CAPTURE(BM_SubstrateSolve, direct, "direct")->Arg(300)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SubstrateSolve, jacobi_pcg, "jacobi_pcg")
    ->Arg(300)
    ->Unit(benchmark::kMillisecond);

// One MCS of the ch. 6 field: 450 × 450, cells in a disc of radius 126 sites, 15 forward-Euler
// steps of 0.2 s (thesis table 6.1).
void BM_ReactionDiffusion450(benchmark::State& bench_state) {
  const int n = 450;
  Lattice lattice(n, n, Boundary::kWall, Boundary::kWall, 10);
  CpmState state(lattice, CellRegistry({{"medium", 0}, {"epithelial", 50}}, 0, 0),
                 Neighbourhood::of_order(1));
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double dx = x - n / 2.0, dy = y - n / 2.0;
      if (dx * dx + dy * dy <= 126.0 * 126.0) {
        state.copy_site(state.lattice().index(x, y), state.add_cell(1));
      }
    }
  }
  SiteField<double> field(LatticeGeometry(state.lattice()), 0.0);
  ReactionDiffusionParams params;
  params.diffusion = 1.5e-12;
  params.spacing = 2e-6;
  CellSources sources({{0.0, 5e-4}, {}, 5e-3, DecayRegion::kMedium});
  params.max_rate = sources.max_rate();
  ReactionDiffusion rd(params, state.lattice(), field);
  sources.update(state, rd);
  for (auto _ : bench_state) rd.advance(0.2, 15);
}
BENCHMARK(BM_ReactionDiffusion450)->Unit(benchmark::kMillisecond);

// The whole ch. 5 Nodal/FurinA run at scenarios/ch5/nodal.toml's values: 1001 nodes, 1440
// backward-Euler steps of 15 s to 360 min (table 5.1), Newton on the reduced S_e system,
// readouts every step, profiles every 30 min. bench/run_benchmarks.sh reports its median as
// `bench: nodal360_ms`.
void BM_NodalRun360min(benchmark::State& bench_state) {
  nodal::NodalParameters params;
  params.influx_mol_per_m2_s = nodal::kCalibratedInfluxMolPerM2S;
  int newton_iterations = 0;
  for (auto _ : bench_state) {
    const nodal::NodalRun run = nodal::simulate(params, nodal::Production::kMichaelisMenten, 120);
    newton_iterations = run.max_newton_iterations;
    benchmark::DoNotOptimize(run.x_signal_um.data());
  }
  bench_state.counters["newton_iterations_max"] = newton_iterations;
}
BENCHMARK(BM_NodalRun360min)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
