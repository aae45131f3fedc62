// Micro-benchmarks: ΔH per energy term, the connectivity test, and one MCS of the network
// layout (300×300, ≈450 cells of 50 sites) with each sampler.
#include <benchmark/benchmark.h>

#include <vector>

#include "cellmatrix/core/stream_ids.hpp"
#include "cellmatrix/scenario/scenario.hpp"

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

}  // namespace

BENCHMARK_MAIN();
