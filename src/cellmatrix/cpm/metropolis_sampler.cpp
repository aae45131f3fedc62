#include "cellmatrix/cpm/metropolis_sampler.hpp"

#include <cmath>
#include <stdexcept>

namespace cellmatrix {
namespace {

// Evaluates an attempt between two different cells and applies it if accepted.
inline bool try_copy(CpmState& state, const Hamiltonian& hamiltonian, double temperature,
                     const CopyAttempt& attempt, RandomStream& random, SweepStatistics& stats) {
  ++stats.evaluated;
  if (!hamiltonian.allows(attempt, state)) {
    ++stats.vetoed;
    return false;
  }
  const double delta = hamiltonian.delta_energy(attempt, state);
  const double yield = hamiltonian.yield_energy(attempt, state);
  if (!metropolis_accepts(delta + yield, temperature, random)) return false;
  state.copy_site(attempt.target, attempt.source_cell);
  ++stats.accepted;
  stats.accepted_delta_energy += delta;
  return true;
}

std::vector<Offset> checked_directions(const Neighbourhood& stencil) {
  if (stencil.size() == 0 || stencil.size() > 255) {
    throw std::invalid_argument("copy neighbourhood must have 1..255 sites");
  }
  return stencil.offsets();
}

}  // namespace

SweepStatistics& SweepStatistics::operator+=(const SweepStatistics& o) {
  attempts += o.attempts;
  evaluated += o.evaluated;
  vetoed += o.vetoed;
  accepted += o.accepted;
  accepted_delta_energy += o.accepted_delta_energy;
  return *this;
}

PlainSampler::PlainSampler(const Lattice& lattice, const Neighbourhood& copy_stencil)
    : offsets_(lattice.padded_offsets(copy_stencil)), directions_(checked_directions(copy_stencil)) {}

SweepStatistics PlainSampler::sweep(CpmState& state, const Hamiltonian& hamiltonian,
                                    double temperature, RandomStream& random) {
  SweepStatistics stats;
  const Lattice& lattice = state.lattice();
  const std::int64_t n = lattice.site_count();
  const auto k = static_cast<std::uint32_t>(offsets_.size());
  for (std::int64_t i = 0; i < n; ++i) {
    ++stats.attempts;
    const SiteIndex target = lattice.index_of_nth(random.below(static_cast<std::uint32_t>(n)));
    const std::uint32_t direction = random.below(k);
    const SiteIndex source = target + offsets_[direction];
    const CellId source_cell = lattice.at(source);
    const CellId target_cell = lattice.at(target);
    if (source_cell == kOutsideLattice || source_cell == target_cell) continue;
    const CopyAttempt attempt{source,
                              target,
                              source_cell,
                              target_cell,
                              directions_[direction].dx,
                              directions_[direction].dy};
    try_copy(state, hamiltonian, temperature, attempt, random, stats);
  }
  return stats;
}

BoundarySampler::BoundarySampler(const Lattice& lattice, const Neighbourhood& copy_stencil)
    : offsets_(lattice.padded_offsets(copy_stencil)), directions_(checked_directions(copy_stencil)) {}

int BoundarySampler::count_unlike(const Lattice& lattice, SiteIndex site) const {
  const CellId own = lattice.at(site);
  int count = 0;
  for (SiteIndex offset : offsets_) {
    const CellId other = lattice.at(site + offset);
    count += static_cast<int>(other != own && other != kOutsideLattice);
  }
  return count;
}

void BoundarySampler::set_unlike_count(SiteIndex site, int count) {
  const int old = unlike_count_[site];
  unlike_count_[site] = static_cast<std::uint8_t>(count);
  unlike_pairs_ += count - old;
  if (old == 0 && count > 0) {
    position_[site] = static_cast<SiteIndex>(boundary_.size());
    boundary_.push_back(site);
  } else if (old > 0 && count == 0) {
    const SiteIndex slot = position_[site];
    const SiteIndex last = boundary_.back();
    boundary_[slot] = last;
    position_[last] = slot;
    boundary_.pop_back();
    position_[site] = -1;
  }
}

void BoundarySampler::rebuild(const CpmState& state) {
  const Lattice& lattice = state.lattice();
  const std::size_t padded = lattice.padded_size();
  unlike_count_.assign(padded, 0);
  position_.assign(padded, -1);
  boundary_.clear();
  unlike_pairs_ = 0;
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const SiteIndex site = lattice.index(x, y);
      set_unlike_count(site, count_unlike(lattice, site));
    }
  }
  synced_version_ = state.version();
}

// After σ(target) changed from old_cell to new_cell: only the target and its copy
// neighbours change their unlike counts (the stencil is symmetric).
void BoundarySampler::after_copy(const CpmState& state, SiteIndex target, CellId old_cell,
                                 CellId new_cell) {
  const Lattice& lattice = state.lattice();
  int target_count = 0;
  for (SiteIndex offset : offsets_) {
    const SiteIndex neighbour = target + offset;
    const CellId other = lattice.at(neighbour);
    if (other == kOutsideLattice) continue;
    target_count += static_cast<int>(other != new_cell);
    const int change = static_cast<int>(other != new_cell) - static_cast<int>(other != old_cell);
    if (change != 0) {
      const SiteIndex real = lattice.real_site(neighbour);
      set_unlike_count(real, unlike_count_[real] + change);
    }
  }
  set_unlike_count(target, target_count);
  synced_version_ = state.version();
}

SweepStatistics BoundarySampler::sweep(CpmState& state, const Hamiltonian& hamiltonian,
                                       double temperature, RandomStream& random) {
  if (synced_version_ != state.version()) rebuild(state);
  SweepStatistics stats;
  const Lattice& lattice = state.lattice();
  const auto k = static_cast<std::uint32_t>(offsets_.size());
  const double pairs_per_attempt = static_cast<double>(k) * static_cast<double>(lattice.site_count());
  std::uint64_t remaining = static_cast<std::uint64_t>(lattice.site_count());
  while (remaining > 0) {
    if (unlike_pairs_ == 0) break;
    const double p_effective = static_cast<double>(unlike_pairs_) / pairs_per_attempt;
    const std::uint64_t skipped = random.geometric(p_effective);
    if (skipped >= remaining) break;
    remaining -= skipped + 1;
    stats.attempts += skipped + 1;
    // Uniform over unlike pairs, by rejection from (boundary site, direction).
    SiteIndex target, source;
    CellId target_cell, source_cell;
    std::uint32_t direction;
    do {
      target = boundary_[random.below(static_cast<std::uint32_t>(boundary_.size()))];
      direction = random.below(k);
      source = target + offsets_[direction];
      source_cell = lattice.at(source);
      target_cell = lattice.at(target);
    } while (source_cell == kOutsideLattice || source_cell == target_cell);
    const CopyAttempt attempt{source,
                              target,
                              source_cell,
                              target_cell,
                              directions_[direction].dx,
                              directions_[direction].dy};
    if (try_copy(state, hamiltonian, temperature, attempt, random, stats)) {
      after_copy(state, target, target_cell, source_cell);
    }
  }
  stats.attempts += remaining;
  return stats;
}

std::unique_ptr<MetropolisSampler> make_sampler(SamplerKind kind, const Lattice& lattice,
                                                const Neighbourhood& copy_stencil) {
  if (kind == SamplerKind::kPlain) return std::make_unique<PlainSampler>(lattice, copy_stencil);
  return std::make_unique<BoundarySampler>(lattice, copy_stencil);
}

}  // namespace cellmatrix
