// Connectivity constraint (thesis §2.4.1, §4.4.1): vetoes a copy that would split the
// retracting cell into disconnected patches, and a copy that would remove a cell's last site
// (no cell ever vanishes, as in the original code). With 4-connectivity it also vetoes an
// extension into a site that touches the gaining cell only diagonally (possible with a Moore
// copy neighbourhood).
//
// Fast local test first: the members of the retracting cell among the 8 sites around the
// target form one connected group (8- or 4-connectivity; for 4-connectivity only groups that
// touch the target's edges matter) ⇒ removing the target cannot disconnect the cell. The
// answer per 8-bit ring pattern is precomputed. Otherwise a flood fill over the cell, without
// the target, decides: it must reach every group. Both agree on all 256 patterns and on random
// configurations (cpm/terms/connectivity_constraint_test.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "cellmatrix/cpm/energy_term.hpp"

namespace cellmatrix {

enum class Connectivity { kMoore, kVonNeumann };

class ConnectivityConstraint final : public CopyConstraint {
 public:
  ConnectivityConstraint(Connectivity connectivity, const Lattice& lattice);
  std::string_view name() const override { return "connectivity"; }
  bool allows(const CopyAttempt& attempt, const CpmState& state) const override;

  // Exposed for tests: does removing `site` from `cell` keep it connected (flood fill only)?
  bool stays_connected_by_flood_fill(const Lattice& lattice, SiteIndex site, CellId cell) const;
  // Exposed for tests: the local verdict for a ring pattern (bit i = ring site i in the cell,
  // ring order N, NE, E, SE, S, SW, W, NW): 0 = disconnecting groups, 1 = safe.
  bool ring_pattern_is_safe(std::uint8_t pattern) const { return ring_groups_[pattern].count <= 1; }

  // The most groups a ring of 8 can split into (N, E, S, W alone).
  static constexpr int kMaxRingGroups = 4;

 private:
  std::uint8_t ring_pattern(const Lattice& lattice, SiteIndex site, CellId cell) const;
  std::uint32_t reserve_stamps() const;

  Connectivity connectivity_;
  bool periodic_;  // a periodic axis: halo images need the real-site map
  std::array<SiteIndex, 8> ring_offsets_{};
  std::vector<SiteIndex> adjacency_offsets_;
  // Per ring pattern: one ring position in each group that removing the centre may cut off.
  struct RingGroups {
    int count = 0;
    std::array<int, kMaxRingGroups> position{};
  };
  std::array<RingGroups, 256> ring_groups_{};
  // Flood-fill scratch, reused between calls (stamped, so it is never cleared).
  mutable std::vector<std::uint32_t> visit_stamp_;
  mutable std::uint32_t stamp_ = 0;
  mutable std::array<std::vector<SiteIndex>, kMaxRingGroups> fronts_;
};

// Vetoes copies into the outer `width` rings of sites next to a wall. The original CPM-FEM
// code never updates its outer ring of sites (model-spec §1); width 1 reproduces that.
class FrozenBorderConstraint final : public CopyConstraint {
 public:
  FrozenBorderConstraint(int width, const Lattice& lattice);
  std::string_view name() const override { return "frozen_border"; }
  bool allows(const CopyAttempt& attempt, const CpmState& state) const override;

 private:
  int width_;
};

}  // namespace cellmatrix
