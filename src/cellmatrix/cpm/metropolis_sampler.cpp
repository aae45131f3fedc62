#include "cellmatrix/cpm/metropolis_sampler.hpp"

#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cellmatrix/core/checkpoint_archive.hpp"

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
  const CopyCost cost = hamiltonian.copy_cost(attempt, state);
  const double yield = hamiltonian.yield_energy(attempt, state);
  if (!metropolis_accepts(cost.total + yield, temperature, random)) return false;
  state.copy_site(attempt.target, attempt.source_cell);
  hamiltonian.notify_accepted(attempt, state);
  ++stats.accepted;
  stats.accepted_delta_energy += cost.delta_energy;
  stats.accepted_bias_work += cost.bias;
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
  accepted_bias_work += o.accepted_bias_work;
  return *this;
}

PlainSampler::PlainSampler(const Lattice& lattice, const Neighbourhood& copy_stencil)
    : offsets_(lattice.padded_offsets(copy_stencil)),
      directions_(checked_directions(copy_stencil)) {}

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
    : offsets_(lattice.padded_offsets(copy_stencil)),
      directions_(checked_directions(copy_stencil)) {}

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
  if (old == count) return;
  unlike_count_[site] = static_cast<std::uint8_t>(count);
  unlike_pairs_ += count - old;
  if (old > 0) {  // swap-remove from its list
    std::vector<SiteIndex>& list = sites_with_[old];
    const SiteIndex slot = position_[site];
    const SiteIndex last = list.back();
    list[slot] = last;
    position_[last] = slot;
    list.pop_back();
    position_[site] = -1;
  }
  if (count > 0) {
    position_[site] = static_cast<SiteIndex>(sites_with_[count].size());
    sites_with_[count].push_back(site);
  }
}

std::size_t BoundarySampler::boundary_size() const {
  std::size_t n = 0;
  for (const auto& list : sites_with_) n += list.size();
  return n;
}

void BoundarySampler::rebuild(const CpmState& state) {
  const Lattice& lattice = state.lattice();
  const std::size_t padded = lattice.padded_size();
  unlike_count_.assign(padded, 0);
  position_.assign(padded, -1);
  sites_with_.assign(offsets_.size() + 1, {});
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

// The next effective attempt: how many ineffective attempts precede it, and a uniformly
// random unlike (target, source) pair from one random number r ∈ [0, U): the list of sites
// with u unlike neighbours (weight u·|list|), the site (r / u) and its (r mod u)-th unlike
// neighbour (found by resolve()).
BoundarySampler::Candidate BoundarySampler::draw_candidate(RandomStream& random,
                                                           double log_not_effective) const {
  Candidate c;
  c.skipped = random.geometric_with_log(log_not_effective);
  std::uint64_t r = random.below_u64(static_cast<std::uint64_t>(unlike_pairs_));
  std::size_t u = 1;
  for (;; ++u) {
    const std::uint64_t weight = u * sites_with_[u].size();
    if (r < weight) break;
    r -= weight;
  }
  c.target = sites_with_[u][r / u];
  c.which = static_cast<std::uint32_t>(r % u);
  return c;
}

CopyAttempt BoundarySampler::resolve(const Lattice& lattice, const Candidate& c) const {
  const CellId target_cell = lattice.at(c.target);
  std::size_t direction = 0;
  if (offsets_.size() <= 64) {
    // Branch-free: a bit mask of the unlike neighbours, then its (which)-th set bit.
    std::uint64_t unlike = 0;
    for (std::size_t d = 0; d < offsets_.size(); ++d) {
      const CellId other = lattice.at(c.target + offsets_[d]);
      unlike |= static_cast<std::uint64_t>(other != target_cell && other != kOutsideLattice) << d;
    }
    for (std::uint32_t skip = c.which; skip > 0; --skip) unlike &= unlike - 1;
    direction = static_cast<std::size_t>(std::countr_zero(unlike));
  } else {
    for (std::uint32_t which = c.which;; ++direction) {
      const CellId other = lattice.at(c.target + offsets_[direction]);
      if (other == kOutsideLattice || other == target_cell) continue;
      if (which-- == 0) break;
    }
  }
  const SiteIndex source = c.target + offsets_[direction];
  return {source,
          c.target,
          lattice.at(source),
          target_cell,
          directions_[direction].dx,
          directions_[direction].dy};
}

SweepStatistics BoundarySampler::sweep(CpmState& state, const Hamiltonian& hamiltonian,
                                       double temperature, RandomStream& random) {
  if (synced_version_ != state.version()) rebuild(state);
  SweepStatistics stats;
  const Lattice& lattice = state.lattice();
  const double pairs_per_attempt =
      static_cast<double>(offsets_.size()) * static_cast<double>(lattice.site_count());
  std::uint64_t remaining = static_cast<std::uint64_t>(lattice.site_count());
  // ln(1 − p) with p = U/(k·N), the probability that an attempt is effective.
  auto log_not_effective = [&] {
    return std::log1p(-static_cast<double>(unlike_pairs_) / pairs_per_attempt);
  };
  double log_q = log_not_effective();
  while (remaining > 0 && unlike_pairs_ > 0) {
    const Candidate candidate = draw_candidate(random, log_q);
    if (candidate.skipped >= remaining) break;
    remaining -= candidate.skipped + 1;
    stats.attempts += candidate.skipped + 1;
    const CopyAttempt attempt = resolve(lattice, candidate);
    if (try_copy(state, hamiltonian, temperature, attempt, random, stats)) {
      after_copy(state, attempt.target, attempt.target_cell, attempt.source_cell);
      log_q = log_not_effective();
    }
  }
  stats.attempts += remaining;
  return stats;
}

void BoundarySampler::save_state(CheckpointWriter& out) const {
  out.write(synced_version_);
  out.write(unlike_pairs_);
  out.write_array(unlike_count_);
  out.write_array(position_);
  out.write(static_cast<std::uint64_t>(sites_with_.size()));
  for (const std::vector<SiteIndex>& list : sites_with_) out.write_array(list);
}

void BoundarySampler::load_state(CheckpointReader& in) {
  synced_version_ = in.read<std::uint64_t>();
  unlike_pairs_ = in.read<std::int64_t>();
  in.read_array(unlike_count_);
  in.read_array(position_);
  const auto lists = in.read<std::uint64_t>();
  // Never synced (a checkpoint before the first sweep): the lists are empty and rebuilt.
  const bool synced = !unlike_count_.empty();
  if (synced && lists != offsets_.size() + 1) {
    in.fail("boundary sampler lists for " + std::to_string(lists) +
            " unlike counts, this copy neighbourhood has " + std::to_string(offsets_.size() + 1));
  }
  sites_with_.assign(static_cast<std::size_t>(lists), {});
  for (std::vector<SiteIndex>& list : sites_with_) in.read_array(list);
  if (unlike_count_.size() != position_.size()) in.fail("inconsistent boundary sampler tables");
}

std::unique_ptr<MetropolisSampler> make_sampler(SamplerKind kind, const Lattice& lattice,
                                                const Neighbourhood& copy_stencil) {
  if (kind == SamplerKind::kPlain) return std::make_unique<PlainSampler>(lattice, copy_stencil);
  return std::make_unique<BoundarySampler>(lattice, copy_stencil);
}

}  // namespace cellmatrix
