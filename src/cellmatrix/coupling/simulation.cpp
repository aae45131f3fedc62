#include "cellmatrix/coupling/simulation.hpp"

#include <limits>
#include <stdexcept>

#include "cellmatrix/core/build_info.hpp"
#include "cellmatrix/core/stream_ids.hpp"
#include "cellmatrix/io/atomic_file.hpp"

namespace cellmatrix {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Every field as raw bytes, by name (the registry's order, which is the name order).
void save_fields(const FieldRegistry& fields, CheckpointWriter& out) {
  out.write(static_cast<std::uint64_t>(fields.entries().size()));
  for (const auto& [name, field] : fields.entries()) {
    out.write_string(name);
    const std::span<const std::byte> bytes = field->raw_bytes();
    out.write_raw_array(bytes.data(), bytes.size() / field->value_size(), field->value_size());
  }
}

void load_fields(FieldRegistry& fields, CheckpointReader& in) {
  const auto count = in.read<std::uint64_t>();
  if (count != fields.entries().size()) {
    in.fail(std::to_string(count) + " fields, this simulation has " +
            std::to_string(fields.entries().size()));
  }
  for (const auto& [name, field] : fields.entries()) {
    const std::string stored = in.read_string();
    if (stored != name) in.fail("field '" + stored + "' where this simulation has '" + name + "'");
    const std::span<std::byte> bytes = field->raw_bytes();
    in.read_raw_array_into(bytes.data(), bytes.size() / field->value_size(), field->value_size());
  }
}

// A section for an optional component: a presence flag, then the component's state.
template <class Component>
void save_optional(CheckpointWriter& out, std::string_view section, const Component* component) {
  out.begin_section(section);
  out.write(static_cast<std::uint8_t>(component != nullptr));
  if (component != nullptr) component->save_state(out);
  out.end_section();
}

template <class Component>
void load_optional(CheckpointReader& in, std::string_view section, Component* component) {
  in.begin_section(section);
  const bool stored = in.read<std::uint8_t>() != 0;
  if (stored != (component != nullptr)) {
    in.fail(stored ? "the checkpoint has one, this simulation has none"
                   : "this simulation has one, the checkpoint has none");
  }
  if (component != nullptr) component->load_state(in);
  in.end_section();
}

std::string indexed_section(std::string_view kind, std::size_t index, std::string_view name) {
  return std::string(kind) + " " + std::to_string(index) + " " + std::string(name);
}

}  // namespace

CpmSweep::CpmSweep(std::unique_ptr<MetropolisSampler> sampler, double temperature)
    : sampler_(std::move(sampler)), temperature_(temperature) {}

void CpmSweep::apply(SimulationContext& context) {
  RandomStream random(context.seed, stream_number(StreamId::kMetropolis),
                      static_cast<std::uint64_t>(context.mcs));
  totals_ += sampler_->sweep(context.state, context.hamiltonian, temperature_, random);
}

void CpmSweep::save_state(CheckpointWriter& out) const {
  out.write_string(sampler_->name());
  out.write(totals_);
  sampler_->save_state(out);
}

void CpmSweep::load_state(CheckpointReader& in) {
  const std::string sampler = in.read_string();
  if (sampler != sampler_->name()) {
    in.fail("the sampler is '" + sampler + "', this simulation's '" +
            std::string(sampler_->name()) + "'");
  }
  totals_ = in.read<SweepStatistics>();
  sampler_->load_state(in);
}

Simulation::Simulation(CpmState state, std::unique_ptr<FieldRegistry> fields,
                       Hamiltonian hamiltonian, std::uint64_t seed)
    : state_(std::move(state)),
      fields_(std::move(fields)),
      hamiltonian_(std::make_unique<Hamiltonian>(std::move(hamiltonian))),
      seed_(seed) {}

void Simulation::add_phase(std::unique_ptr<Operation> phase) {
  timings_.push_back({std::string(phase->name()), 0.0});
  phases_.push_back(std::move(phase));
}

void Simulation::add_observer(std::unique_ptr<Observer> observer, Trigger trigger) {
  observers_.emplace_back(std::move(observer), trigger);
}

std::vector<std::string> Simulation::phase_names() const {
  std::vector<std::string> names;
  for (const auto& p : phases_) names.emplace_back(p->name());
  return names;
}

const CpmSweep* Simulation::cpm_sweep() const {
  for (const auto& p : phases_) {
    if (const auto* sweep = dynamic_cast<const CpmSweep*>(p.get())) return sweep;
  }
  return nullptr;
}

void Simulation::step() {
  SimulationContext context{state_, *hamiltonian_, *fields_, seed_, mcs_};
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    phases_[i]->apply(context);
    timings_[i].seconds += seconds_since(start);
  }
  ++mcs_;
}

void Simulation::observe(std::int64_t last_mcs) {
  if (last_observed_ == mcs_) return;
  const auto start = std::chrono::steady_clock::now();
  const Observation observation{state_, *hamiltonian_, mcs_};
  bool any = false;
  for (auto& [observer, trigger] : observers_) {
    if (trigger.fires(mcs_, last_mcs)) {
      observer->observe(observation);
      any = true;
    }
  }
  if (any) last_observed_ = mcs_;
  observer_seconds_ += seconds_since(start);
}

void Simulation::run_observing(std::int64_t mcs, std::int64_t observed_as_last,
                               const std::function<void(std::int64_t)>& on_step) {
  const std::int64_t end = mcs_ + mcs;
  prepare();
  observe(observed_as_last);
  while (mcs_ < end) {
    step();
    observe(observed_as_last);
    if (on_step) on_step(mcs_);
  }
}

void Simulation::run(std::int64_t mcs, const std::function<void(std::int64_t)>& on_step) {
  run_observing(mcs, mcs_ + mcs, on_step);
}

void Simulation::advance(std::int64_t mcs, const std::function<void(std::int64_t)>& on_step) {
  // No MCS is the last one: observers fire on their triggers only.
  run_observing(mcs, std::numeric_limits<std::int64_t>::max(), on_step);
}

void Simulation::finish() {
  for (auto& [observer, trigger] : observers_) observer->finish();
}

CheckpointHeader Simulation::checkpoint_header() const {
  CheckpointHeader header;
  header.cellmatrix_version = CELLMATRIX_VERSION;
  header.git_hash = CELLMATRIX_GIT_HASH;
  header.scenario_hash = scenario_hash_;
  header.lattice_width = state_.lattice().width();
  header.lattice_height = state_.lattice().height();
  header.mcs = mcs_;
  header.seed = seed_;
  return header;
}

void Simulation::check_header(const CheckpointHeader& header, const std::string& source,
                              BuildCheck build) const {
  const CheckpointHeader own = checkpoint_header();
  auto fail = [&](const std::string& what, const std::string& theirs, const std::string& ours) {
    throw std::runtime_error("checkpoint " + source + ": written by " + what + " " + theirs +
                             ", this simulation has " + ours);
  };
  if (header.cellmatrix_version != own.cellmatrix_version) {
    fail("cellmatrix", header.cellmatrix_version, own.cellmatrix_version);
  }
  if (build == BuildCheck::kSameBuild && header.git_hash != own.git_hash) {
    fail("the build of git commit", header.git_hash, own.git_hash);
  }
  if (header.scenario_hash != own.scenario_hash) {
    fail("a scenario with hash", "'" + header.scenario_hash + "'",
         "'" + own.scenario_hash + "' (another scenario?)");
  }
  if (header.seed != own.seed) {
    fail("a run with seed", std::to_string(header.seed), std::to_string(own.seed));
  }
  if (header.lattice_width != own.lattice_width || header.lattice_height != own.lattice_height) {
    fail("a run on a lattice of",
         std::to_string(header.lattice_width) + " x " + std::to_string(header.lattice_height),
         std::to_string(own.lattice_width) + " x " + std::to_string(own.lattice_height));
  }
}

// MCS, observation bookkeeping, timings, and the phase and observer lists (for a clear error
// when the simulation was put together differently).
void Simulation::save_bookkeeping(CheckpointWriter& out) const {
  out.begin_section("simulation");
  out.write(seed_);
  out.write(mcs_);
  out.write(last_observed_);
  out.write(observer_seconds_);
  out.write(static_cast<std::uint64_t>(phases_.size()));
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    out.write_string(timings_[i].name);
    out.write(timings_[i].seconds);
  }
  out.write(static_cast<std::uint64_t>(observers_.size()));
  for (const auto& [observer, trigger] : observers_) {
    out.write_string(observer->name());
    out.write(trigger.every);
  }
  out.end_section();
}

void Simulation::load_bookkeeping(CheckpointReader& in) {
  in.begin_section("simulation");
  if (in.read<std::uint64_t>() != seed_) in.fail("another seed");
  mcs_ = in.read<std::int64_t>();
  last_observed_ = in.read<std::int64_t>();
  observer_seconds_ = in.read<double>();
  std::string stored_phases;
  std::vector<double> seconds;
  for (auto n = in.read<std::uint64_t>(); n > 0; --n) {
    stored_phases.append(stored_phases.empty() ? "" : ", ").append(in.read_string());
    seconds.push_back(in.read<double>());
  }
  const std::vector<std::string> names = phase_names();
  std::string own_phases;
  for (const std::string& name : names)
    own_phases.append(own_phases.empty() ? "" : ", ").append(name);
  if (stored_phases != own_phases || seconds.size() != names.size()) {
    in.fail("phases [" + stored_phases + "], this simulation has [" + own_phases + "]");
  }
  for (std::size_t i = 0; i < seconds.size(); ++i) timings_[i].seconds = seconds[i];
  const auto observers = in.read<std::uint64_t>();
  if (observers != observers_.size()) {
    in.fail(std::to_string(observers) + " observers, this simulation has " +
            std::to_string(observers_.size()) + " (add the observers before reading)");
  }
  for (const auto& [observer, trigger] : observers_) {
    const std::string name = in.read_string();
    const auto every = in.read<std::int64_t>();
    if (name != observer->name() || every != trigger.every) {
      in.fail("observer '" + name + "' every " + std::to_string(every) +
              " where this simulation has '" + std::string(observer->name()) + "' every " +
              std::to_string(trigger.every));
    }
  }
  in.end_section();
}

void Simulation::save_components(CheckpointWriter& out) const {
  out.begin_section("cpm_state");
  state_.save_state(out);
  out.end_section();
  out.begin_section("fields");
  save_fields(*fields_, out);
  out.end_section();
  save_optional(out, "substrate", substrate_.get());
  save_optional(out, "adhesions", adhesions_.get());
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    out.begin_section(indexed_section("phase", i, phases_[i]->name()));
    phases_[i]->save_state(out);
    out.end_section();
  }
  for (std::size_t i = 0; i < observers_.size(); ++i) {
    const Observer& observer = *observers_[i].first;
    out.begin_section(indexed_section("observer", i, observer.name()));
    observer.save_state(out);
    out.end_section();
  }
}

void Simulation::load_components(CheckpointReader& in) {
  in.begin_section("cpm_state");
  state_.load_state(in);
  in.end_section();
  in.begin_section("fields");
  load_fields(*fields_, in);
  in.end_section();
  load_optional(in, "substrate", substrate_.get());
  load_optional(in, "adhesions", adhesions_.get());
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    in.begin_section(indexed_section("phase", i, phases_[i]->name()));
    phases_[i]->load_state(in);
    in.end_section();
  }
  for (std::size_t i = 0; i < observers_.size(); ++i) {
    Observer& observer = *observers_[i].first;
    in.begin_section(indexed_section("observer", i, observer.name()));
    observer.load_state(in);
    in.end_section();
  }
  if (!in.at_end()) in.fail("unexpected section '" + in.peek_section() + "' after the last one");
}

void Simulation::write_checkpoint(const std::filesystem::path& path) const {
  CheckpointWriter out;
  save_bookkeeping(out);
  save_components(out);
  write_binary_atomically(path, encode_checkpoint(checkpoint_header(), out.body()));
}

void Simulation::verify_checkpoint(const std::filesystem::path& path, BuildCheck build) const {
  const DecodedCheckpoint checkpoint = read_checkpoint_file(path);
  check_header(checkpoint.header, path.string(), build);
}

CheckpointHeader Simulation::read_checkpoint(const std::filesystem::path& path, BuildCheck build) {
  DecodedCheckpoint checkpoint = read_checkpoint_file(path);
  check_header(checkpoint.header, path.string(), build);
  CheckpointReader in(std::move(checkpoint.body), path.string());
  load_bookkeeping(in);
  load_components(in);
  if (mcs_ != checkpoint.header.mcs) in.fail("the MCS of the header and the body differ");
  return checkpoint.header;
}

}  // namespace cellmatrix
