// Checkpoint and restart: a run interrupted by a checkpoint and resumed in a fresh simulation
// must continue bit for bit like the uninterrupted run. Every scenario is shrunk with overrides
// so that the whole file runs in a few seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cellmatrix/coupling/cell_division.hpp"
#include "cellmatrix/coupling/field_phase.hpp"
#include "cellmatrix/coupling/mechanics_phases.hpp"
#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix {
namespace {

struct Case {
  std::string name;
  std::string file;  // relative to the source tree
  std::vector<std::string> overrides;
  std::int64_t before = 0;  // MCS before the checkpoint
  std::int64_t after = 0;   // MCS after it
};

Scenario scenario_of(const Case& c) {
  return load_scenario(std::string(CELLMATRIX_SOURCE_DIR) + "/" + c.file,
                       ScenarioOptions{c.overrides, {}, {}});
}

Simulation build(const Case& c) {
  Simulation sim = build_simulation(scenario_of(c));
  sim.set_scenario_hash(content_hash(c.file + "|" + [&] {
    std::string joined;
    for (const std::string& o : c.overrides) joined += o + ";";
    return joined;
  }()));
  return sim;
}

std::filesystem::path checkpoint_path(const std::string& name) {
  return std::filesystem::path(::testing::TempDir()) / ("cellmatrix_" + name + ".ckpt");
}

// Bitwise equality (== would equate −0 and +0 and fail on equal NaNs).
template <class T>
bool same_bits(std::span<const T> a, std::span<const T> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}
template <class T>
bool same_bits(const T& a, const T& b) {
  return same_bits(std::span<const T>(&a, 1), std::span<const T>(&b, 1));
}

void expect_same_cpm(const Simulation& a, const Simulation& b) {
  const Lattice& la = a.state().lattice();
  const Lattice& lb = b.state().lattice();
  EXPECT_TRUE(
      same_bits(std::span(la.data(), la.padded_size()), std::span(lb.data(), lb.padded_size())))
      << "lattice spins differ";
  EXPECT_EQ(a.state().version(), b.state().version());
  const CellRegistry& ca = a.state().cells();
  const CellRegistry& cb = b.state().cells();
  ASSERT_EQ(ca.cell_count(), cb.cell_count());
  int differing = 0;
  for (CellId c = 0; c < ca.cell_count(); ++c) {
    differing += ca.kind(c) != cb.kind(c) || !same_bits(ca.target_area(c), cb.target_area(c)) ||
                 ca.moments(c) != cb.moments(c);
  }
  EXPECT_EQ(differing, 0) << "cells with other kind, target area or moments";
  const SweepStatistics& sa = a.cpm_sweep()->totals();
  const SweepStatistics& sb = b.cpm_sweep()->totals();
  EXPECT_EQ(sa.attempts, sb.attempts);
  EXPECT_EQ(sa.evaluated, sb.evaluated);
  EXPECT_EQ(sa.vetoed, sb.vetoed);
  EXPECT_EQ(sa.accepted, sb.accepted);
  EXPECT_TRUE(same_bits(sa.accepted_delta_energy, sb.accepted_delta_energy));
  if (const auto* boundary = dynamic_cast<const BoundarySampler*>(&a.cpm_sweep()->sampler())) {
    const auto& other = dynamic_cast<const BoundarySampler&>(b.cpm_sweep()->sampler());
    EXPECT_EQ(boundary->unlike_pairs(), other.unlike_pairs());
    EXPECT_EQ(boundary->boundary_size(), other.boundary_size());
  }
}

void expect_same_fields(const Simulation& a, const Simulation& b) {
  const auto& fa = a.fields().entries();
  const auto& fb = b.fields().entries();
  ASSERT_EQ(fa.size(), fb.size());
  for (auto ia = fa.begin(), ib = fb.begin(); ia != fa.end(); ++ia, ++ib) {
    EXPECT_EQ(ia->first, ib->first);
    const FieldBase& left = *ia->second;
    const FieldBase& right = *ib->second;
    EXPECT_TRUE(same_bits(left.raw_bytes(), right.raw_bytes())) << "field " << ia->first;
  }
  const auto* pa = a.phase<FieldPhase>();
  const auto* pb = b.phase<FieldPhase>();
  ASSERT_EQ(pa == nullptr, pb == nullptr);
  if (pa != nullptr) {
    EXPECT_TRUE(same_bits(pa->field().ledger(), pb->field().ledger()));
  }
}

void expect_same_mechanics(const Simulation& a, const Simulation& b) {
  ASSERT_EQ(a.substrate() == nullptr, b.substrate() == nullptr);
  if (a.substrate() != nullptr) {
    const Substrate& sa = *a.substrate();
    const Substrate& sb = *b.substrate();
    EXPECT_TRUE(same_bits(std::span(sa.displacement()), std::span(sb.displacement())))
        << "substrate displacement differs";
    EXPECT_TRUE(same_bits(std::span(sa.total_load()), std::span(sb.total_load())));
    EXPECT_EQ(sa.solves(), sb.solves());
    EXPECT_EQ(sa.total_iterations(), sb.total_iterations());
    EXPECT_TRUE(same_bits(sa.max_residual(), sb.max_residual()));
    EXPECT_EQ(sa.last_report().iterations, sb.last_report().iterations);
    EXPECT_TRUE(same_bits(sa.last_report().relative_residual, sb.last_report().relative_residual));
  }
  if (const auto* ta = a.phase<TractionPhase>()) {
    EXPECT_TRUE(same_bits(std::span(ta->nodal_force()),
                          std::span(b.phase<TractionPhase>()->nodal_force())));
  }
  ASSERT_EQ(a.adhesions() == nullptr, b.adhesions() == nullptr);
  if (a.adhesions() != nullptr) {
    const FocalAdhesionModel& ma = *a.adhesions();
    const FocalAdhesionModel& mb = *b.adhesions();
    EXPECT_TRUE(same_bits(ma.force(), mb.force())) << "adhesion forces differ";
    EXPECT_TRUE(same_bits(ma.stall_force(), mb.stall_force()));
    EXPECT_TRUE(same_bits(ma.carried_force(), mb.carried_force()));
    EXPECT_TRUE(same_bits(ma.bound_totals(), mb.bound_totals()));
    EXPECT_TRUE(same_bits(ma.free_pools(), mb.free_pools()));
  }
}

void expect_same(const Simulation& a, const Simulation& b) {
  EXPECT_EQ(a.mcs(), b.mcs());
  expect_same_cpm(a, b);
  expect_same_fields(a, b);
  expect_same_mechanics(a, b);
}

// A: before + after MCS straight. B: `before` MCS, checkpoint. C: fresh, read, `after` MCS.
// Returns A, for checks that the case exercises what it is meant to.
Simulation expect_bit_identical_continuation(const Case& c) {
  SCOPED_TRACE(c.name);
  Simulation straight = build(c);
  straight.run(c.before + c.after);

  const std::filesystem::path path = checkpoint_path(c.name);
  {
    Simulation interrupted = build(c);
    interrupted.run(c.before);
    interrupted.write_checkpoint(path);
    // The continuation changes the configuration, so the comparison is not trivial.
    EXPECT_GT(straight.cpm_sweep()->totals().accepted, interrupted.cpm_sweep()->totals().accepted);
  }
  Simulation resumed = build(c);
  const CheckpointHeader header = resumed.read_checkpoint(path);
  EXPECT_EQ(header.mcs, c.before);
  EXPECT_EQ(resumed.mcs(), c.before);
  resumed.run(c.after);
  expect_same(straight, resumed);
  std::filesystem::remove(path);
  return straight;
}

// A 40 × 40 periodic lattice with cells seeded everywhere (the disc covers it): cells straddle
// the seams, so the unwrapped moments are exercised.
Case cell_sorting() {
  return {"cell_sorting",
          "scenarios/cpm/cell_sorting.toml",
          {"lattice.width=40", "lattice.height=40", "lattice.boundary_x=periodic",
           "lattice.boundary_y=periodic", "init.0.count=40", "init.0.radius=40", "init.0.rounds=8"},
          40,
          40};
}

Case network_multigrid() {
  return {"network",
          "scenarios/ch2/network.toml",
          {"lattice.width=48", "lattice.height=48", "substrate.solver=multigrid"},
          8,
          8};
}

Case m2_elongation() {
  return {"m2_elongation",
          "scenarios/ch4/m2_elongation.toml",
          {"lattice.width=40", "lattice.height=40", "init.0.area=120"},
          6,
          6};
}

Case branching() {
  return {
      "branching",
      "scenarios/ch6/branching.toml",
      {"lattice.width=50", "lattice.height=50", "init.0.count=20", "fields.inhibitor.start_mcs=4"},
      8,
      8};
}

// Growth and division (issue 17): cells are born on both sides of the checkpoint.
Case proliferation() {
  return {
      "proliferation",
      "scenarios/ch7/branching_proliferation.toml",
      {"lattice.width=50", "lattice.height=50", "init.0.count=20", "fields.inhibitor.start_mcs=4",
       "proliferation.growth_rate=2", "proliferation.division_area=56"},
      8,
      8};
}

// A substrate with memory (issue 17): the viscoelastic history crosses the checkpoint.
Case viscoelastic_network() {
  return {"viscoelastic_network",
          "scenarios/ch7/viscoelastic_network.toml",
          {"lattice.width=48", "lattice.height=48"},
          8,
          8};
}

// Stress-released TGF-β (issue 17): the latent pool is a field and crosses the checkpoint.
Case tgfb_branching() {
  return {"tgfb_branching",
          "scenarios/ch7/tgfb_branching.toml",
          {"lattice.width=50", "lattice.height=50", "init.0.count=20", "fields.tgfb.start_mcs=4"},
          8,
          8};
}

// Matrix remodelling (issue 17): the density and the remodelled E cross the checkpoint, and
// the restored substrate sets its solver up on the remodelled E.
Case remodelling_network() {
  return {"remodelling_network",
          "scenarios/ch7/remodelling_network.toml",
          {"lattice.width=48", "lattice.height=48", "substrate.remodelling_every=3"},
          8,
          8};
}

// The hyperelastic matrix (issue 17): Newton warm-starts from the displacement, which crosses
// the checkpoint with the Newton counters.
Case stiffening_network() {
  return {"stiffening_network",
          "scenarios/ch7/stiffening_network.toml",
          {"lattice.width=48", "lattice.height=48"},
          8,
          8};
}

// Cells whose (unwrapped) moments a recount of the lattice would not reproduce.
int cells_unlike_a_recount(const CpmState& state, const Neighbourhood& perimeter) {
  const std::vector<CellMoments> recount = count_moments(state.lattice(), state.cells(), perimeter);
  int differing = 0;
  for (CellId c = 1; c < state.cells().cell_count(); ++c) {
    differing += recount[c] != state.cells().moments(c);
  }
  return differing;
}

TEST(Checkpoint, CellSortingOnAPeriodicLatticeContinuesBitForBit) {
  const Case c = cell_sorting();
  // The test only means something if restoring the moments matters: some cell crosses a
  // periodic seam and carries an unwrapping that a recount would not give.
  Simulation probe = build(c);
  probe.run(c.before);
  EXPECT_GT(cells_unlike_a_recount(probe.state(), Neighbourhood::of_order(4)), 0);
  expect_bit_identical_continuation(c);
}

TEST(Checkpoint, CheckpointBeforeTheFirstMcsContinuesBitForBit) {
  Case c = cell_sorting();
  c.name = "cell_sorting_at_0";
  c.after += c.before;
  c.before = 0;
  expect_bit_identical_continuation(c);
}

TEST(Checkpoint, NetworkWithMultigridSubstrateContinuesBitForBit) {
  const Simulation sim = expect_bit_identical_continuation(network_multigrid());
  EXPECT_GT(sim.substrate()->total_iterations(), 0);  // iterative, warm-started
}

TEST(Checkpoint, FocalAdhesionsContinueBitForBit) {
  const Simulation sim = expect_bit_identical_continuation(m2_elongation());
  const auto force = sim.adhesions()->force();
  EXPECT_TRUE(std::any_of(force.begin(), force.end(), [](Vec2 f) { return f.x != 0.0; }));
}

TEST(Checkpoint, BranchingWithAFieldContinuesBitForBit) {
  const Simulation sim = expect_bit_identical_continuation(branching());
  EXPECT_GT(sim.phase<FieldPhase>()->field().ledger().secreted, 0.0);
}

TEST(Checkpoint, ViscoelasticSubstrateContinuesBitForBit) {
  const Simulation sim = expect_bit_identical_continuation(viscoelastic_network());
  ASSERT_NE(sim.substrate()->viscoelasticity(), nullptr);
}

TEST(Checkpoint, StressReleasedFieldContinuesBitForBit) {
  const Simulation sim = expect_bit_identical_continuation(tgfb_branching());
  EXPECT_GT(sim.phase<FieldPhase>()->field().ledger().secreted, 0.0);
}

TEST(Checkpoint, RemodelledMatrixContinuesBitForBit) {
  const Simulation sim = expect_bit_identical_continuation(remodelling_network());
  EXPECT_NE(sim.fields().get<double>("youngs_modulus").at(24, 24), 10000.0);
}

TEST(Checkpoint, HyperelasticSubstrateContinuesBitForBit) {
  const Simulation sim = expect_bit_identical_continuation(stiffening_network());
  ASSERT_NE(sim.substrate()->hyperelasticity(), nullptr);
  EXPECT_GE(sim.substrate()->hyperelasticity()->total_newton_iterations(), 16);
}

TEST(Checkpoint, ProliferatingTissueContinuesBitForBit) {
  const Case c = proliferation();
  Simulation probe = build(c);
  probe.run(c.before);
  const std::int64_t before = probe.phase<ProliferationPhase>()->divisions();
  const Simulation sim = expect_bit_identical_continuation(c);
  EXPECT_GT(before, 0);
  EXPECT_GT(sim.phase<ProliferationPhase>()->divisions(), before);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

// Records the MCS it observed; saves the record, as an observer with output would save its
// file position.
class RecordingObserver final : public Observer {
 public:
  explicit RecordingObserver(std::vector<std::int64_t>& seen) : seen_(seen) {}
  std::string_view name() const override { return "recorder"; }
  void observe(const Observation& observation) override { seen_.push_back(observation.mcs); }
  void finish() override {}
  void save_state(CheckpointWriter& out) const override { out.write_array(seen_); }
  void load_state(CheckpointReader& in) override { in.read_array(seen_); }

 private:
  std::vector<std::int64_t>& seen_;
};

// The CLI's way: checkpoints from run()'s on_step callback inside one long run. Observers see
// the same MCS as without the interruption: none twice, none missing.
TEST(Checkpoint, ObserversContinueWithoutRepeatsOrGaps) {
  const Case c = cell_sorting();
  constexpr std::int64_t kTotal = 20, kCheckpointAt = 10;
  auto with_observers = [&](std::vector<std::int64_t>& every_five,
                            std::vector<std::int64_t>& every_three) {
    Simulation sim = build(c);
    sim.add_observer(std::make_unique<RecordingObserver>(every_five), Trigger{5});
    sim.add_observer(std::make_unique<RecordingObserver>(every_three), Trigger{3});
    return sim;
  };
  std::vector<std::int64_t> straight_five, straight_three;
  Simulation straight = with_observers(straight_five, straight_three);
  straight.run(kTotal);

  const std::filesystem::path path = checkpoint_path("observers");
  {
    std::vector<std::int64_t> five, three;
    Simulation interrupted = with_observers(five, three);
    interrupted.run(kTotal, [&](std::int64_t done) {
      if (done == kCheckpointAt) interrupted.write_checkpoint(path);
    });
  }
  std::vector<std::int64_t> resumed_five, resumed_three;
  Simulation resumed = with_observers(resumed_five, resumed_three);
  resumed.read_checkpoint(path);
  resumed.run(kTotal - resumed.mcs());
  EXPECT_EQ(resumed_five, straight_five);
  EXPECT_EQ(resumed_three, straight_three);
  EXPECT_EQ(straight_five, (std::vector<std::int64_t>{0, 5, 10, 15, 20}));
  expect_same(straight, resumed);

  // Observers are part of the layout: a simulation without them cannot take the checkpoint.
  Simulation bare = build(c);
  const std::string message = error_of([&] { bare.read_checkpoint(path); });
  EXPECT_NE(message.find("observers"), std::string::npos) << message;
  std::filesystem::remove(path);
}

TEST(Checkpoint, AnotherScenarioIsAClearError) {
  const Case c = cell_sorting();
  const std::filesystem::path path = checkpoint_path("other_scenario");
  Simulation written = build(c);
  written.run(2);
  written.write_checkpoint(path);

  Case hotter = c;
  hotter.overrides.push_back("cpm.temperature=8");
  Simulation other = build(hotter);
  std::string message = error_of([&] { other.read_checkpoint(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("scenario"), std::string::npos) << message;

  // Without a scenario hash the layout checks still refuse another scenario.
  Simulation network = build(network_multigrid());
  network.set_scenario_hash(written.scenario_hash());
  message = error_of([&] { network.read_checkpoint(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("lattice"), std::string::npos) << message;

  Case smaller_cells = c;
  smaller_cells.overrides.push_back("kinds.0.target_area=30");
  Simulation same_hash = build(smaller_cells);
  same_hash.set_scenario_hash(written.scenario_hash());
  message = error_of([&] { same_hash.read_checkpoint(path); });
  EXPECT_NE(message.find("section 'cpm_state'"), std::string::npos) << message;
  std::filesystem::remove(path);
}

TEST(Checkpoint, TruncatedOrCorruptFileIsAnError) {
  const Case c = network_multigrid();
  const std::filesystem::path path = checkpoint_path("corrupt");
  Simulation written = build(c);
  written.run(1);
  written.write_checkpoint(path);
  const auto size = std::filesystem::file_size(path);
  std::vector<char> bytes(size);
  std::ifstream(path, std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(size));

  auto rewrite = [&](const std::vector<char>& contents) {
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(contents.data(), static_cast<std::streamsize>(contents.size()));
  };
  std::vector<char> corrupt = bytes;
  corrupt[size / 2] ^= 0x01;
  rewrite(corrupt);
  Simulation reader = build(c);
  std::string message = error_of([&] { reader.read_checkpoint(path); });
  EXPECT_NE(message.find("checksum"), std::string::npos) << message;
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;

  rewrite(std::vector<char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(size / 3)));
  message = error_of([&] { reader.read_checkpoint(path); });
  EXPECT_NE(message.find("checksum"), std::string::npos) << message;

  rewrite(bytes);  // intact again: reads
  Simulation intact = build(c);
  EXPECT_EQ(intact.read_checkpoint(path).mcs, 1);
  std::filesystem::remove(path);
}

TEST(Checkpoint, WriteIsAtomicAndLeavesNoTempFile) {
  const Case c = network_multigrid();
  const auto dir = std::filesystem::path(::testing::TempDir()) / "cellmatrix_ckpt_atomic";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Simulation sim = build(c);
  sim.write_checkpoint(dir / "checkpoint.bin");
  sim.run(1);
  sim.write_checkpoint(dir / "checkpoint.bin");  // replaces the first
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(names, std::vector<std::string>{"checkpoint.bin"});
  Simulation fresh = build(c);
  EXPECT_EQ(fresh.read_checkpoint(dir / "checkpoint.bin").mcs, 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cellmatrix
