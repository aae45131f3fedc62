// Metropolis dynamics of the CPM (thesis §1.2.1, eq. 2.2, 4.1).
//
// One Monte Carlo step (MCS) is N copy attempts, N = number of lattice sites. An attempt
// picks a uniformly random target site x′ and a uniformly random source x among its
// copy-neighbourhood sites; attempts with σ(x) = σ(x′) (or x beyond a wall) are rejected
// before anything is evaluated. Otherwise the constraints may veto it, and it is accepted
// with probability 1 if ΔH + Y ≤ 0 and exp(−(ΔH + Y)/T) otherwise (the original accepts
// when exp(−(ΔH+Y)/T) > U, U ∈ [0, 1), so ΔH + Y = 0 is always accepted).
//
// Two samplers give the same dynamics in distribution:
//  * PlainSampler draws all N attempts literally (the reference).
//  * BoundarySampler keeps, per site, the number u(x) of copy neighbours of another cell, and
//    the sites with u > 0 in one list per value of u; U = Σ u(x) is the number of unlike
//    ordered (target, source) pairs. An attempt is "effective" (different cells) with
//    probability p = U/(k·N), independently of all other attempts while the configuration is
//    unchanged, so the number of rejected attempts before the next effective one is
//    Geometric(p). The effective pair is uniform over the U unlike pairs: one number
//    r ∈ [0, U) picks the list (weight u·|list|), the site in it (r / u) and which of its u
//    unlike neighbours is the source (r mod u). Time still counts N attempts per MCS. The
//    equivalence is checked statistically in tests/sampler_equivalence_test.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "cellmatrix/core/random.hpp"
#include "cellmatrix/cpm/hamiltonian.hpp"
#include "cellmatrix/lattice/neighbourhood.hpp"

namespace cellmatrix {

class CheckpointWriter;
class CheckpointReader;

struct SweepStatistics {
  std::uint64_t attempts = 0;   // all attempts, including those rejected early
  std::uint64_t evaluated = 0;  // attempts between different cells
  std::uint64_t vetoed = 0;     // evaluated attempts vetoed by a constraint
  std::uint64_t accepted = 0;
  double accepted_delta_energy = 0.0;  // Σ ΔH of accepted copies (the energy ledger)
  double accepted_bias_work = 0.0;     // Σ copy bias of accepted copies (CopyBias)

  SweepStatistics& operator+=(const SweepStatistics& o);
};

class MetropolisSampler {
 public:
  virtual ~MetropolisSampler() = default;
  virtual std::string_view name() const = 0;
  // One MCS at temperature T.
  virtual SweepStatistics sweep(CpmState& state, const Hamiltonian& hamiltonian, double temperature,
                                RandomStream& random) = 0;
  // Checkpoints: whatever the sampler keeps from one MCS to the next (none by default).
  virtual void save_state(CheckpointWriter&) const {}
  virtual void load_state(CheckpointReader&) {}
};

class PlainSampler final : public MetropolisSampler {
 public:
  PlainSampler(const Lattice& lattice, const Neighbourhood& copy_stencil);
  std::string_view name() const override { return "plain"; }
  SweepStatistics sweep(CpmState& state, const Hamiltonian& hamiltonian, double temperature,
                        RandomStream& random) override;

 private:
  std::vector<SiteIndex> offsets_;
  std::vector<Offset> directions_;
};

class BoundarySampler final : public MetropolisSampler {
 public:
  BoundarySampler(const Lattice& lattice, const Neighbourhood& copy_stencil);
  std::string_view name() const override { return "boundary"; }
  SweepStatistics sweep(CpmState& state, const Hamiltonian& hamiltonian, double temperature,
                        RandomStream& random) override;

  // Number of unlike ordered (target, source) pairs; exposed for tests.
  std::int64_t unlike_pairs() const { return unlike_pairs_; }
  std::size_t boundary_size() const;

  // The site lists are kept by swap-removal, so their order depends on the history and
  // decides which site a random number picks: a continuation is bit-identical only if they
  // are restored as they were, not rebuilt.
  void save_state(CheckpointWriter& out) const override;
  void load_state(CheckpointReader& in) override;

 private:
  void rebuild(const CpmState& state);
  struct Candidate {
    std::uint64_t skipped = 0;  // ineffective attempts before this one
    SiteIndex target = 0;
    std::uint32_t which = 0;  // which of the target's unlike neighbours is the source
  };
  Candidate draw_candidate(RandomStream& random, double log_not_effective) const;
  CopyAttempt resolve(const Lattice& lattice, const Candidate& candidate) const;
  void after_copy(const CpmState& state, SiteIndex target, CellId old_cell, CellId new_cell);
  void set_unlike_count(SiteIndex site, int count);
  int count_unlike(const Lattice& lattice, SiteIndex site) const;

  std::vector<SiteIndex> offsets_;
  std::vector<Offset> directions_;
  std::vector<std::uint8_t> unlike_count_;          // u per padded index (real sites only)
  std::vector<SiteIndex> position_;                 // index of the site in sites_with_[u], or -1
  std::vector<std::vector<SiteIndex>> sites_with_;  // [u]: the sites with u unlike neighbours
  std::int64_t unlike_pairs_ = 0;
  std::uint64_t synced_version_ = ~std::uint64_t{0};
};

// The Metropolis test u < exp(−x) for x = d/T > 0 and u uniform in [0, 1), with the decisions
// of std::exp but mostly without calling it: exp(−x) lies between 1 − x and 1/(1 + x + x²/2 +
// x³/6) (the series of eˣ, all terms positive for x > 0), so u below the first accepts and u
// above the second rejects; only u in between needs the exponential. The bounds are kept
// 1e-12 (relative) clear of u, far beyond their rounding (a few ulp) and exp's (1 ulp), so a
// decision by a bound is the one exp would give.
inline bool metropolis_test(double x, double u) {
  constexpr double kMargin = 1e-12;
  if (u < (1.0 - x) * (1.0 - kMargin)) return true;
  const double series = 1.0 + x * (1.0 + x * (0.5 + x * (1.0 / 6.0)));
  if (u * series >= 1.0 + kMargin) return false;
  return u < std::exp(-x);
}

// Metropolis acceptance of a total energy change d = ΔH + Y at temperature T ≥ 0.
inline bool metropolis_accepts(double d, double temperature, RandomStream& random) {
  if (d <= 0.0) return true;
  if (temperature <= 0.0) return false;
  return metropolis_test(d / temperature, random.uniform());
}

enum class SamplerKind { kPlain, kBoundary };
std::unique_ptr<MetropolisSampler> make_sampler(SamplerKind kind, const Lattice& lattice,
                                                const Neighbourhood& copy_stencil);

}  // namespace cellmatrix
