#include "cellmatrix/cpm/terms/connectivity_constraint.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace cellmatrix {
namespace {

// Ring order N, NE, E, SE, S, SW, W, NW (y up); even positions touch the centre's edges.
constexpr std::array<Offset, 8> kRing = {
    {{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}}};

bool ring_adjacent(int a, int b, Connectivity connectivity) {
  const int gap = std::abs(a - b);
  const int cyclic = std::min(gap, 8 - gap);
  if (cyclic == 1) return true;  // an edge site and a neighbouring corner: 4-adjacent
  // Two edge sites around a corner (N and E) touch diagonally.
  return connectivity == Connectivity::kMoore && cyclic == 2 && a % 2 == 0 && b % 2 == 0;
}

// Component label (smallest member position) of each ring position present in `pattern`.
std::array<int, 8> ring_components(std::uint8_t pattern, Connectivity connectivity) {
  std::array<int, 8> label{};
  std::iota(label.begin(), label.end(), 0);
  auto find = [&](int i) {
    while (label[i] != i) i = label[i];
    return i;
  };
  for (int a = 0; a < 8; ++a) {
    for (int b = a + 1; b < 8; ++b) {
      if ((pattern >> a & 1) && (pattern >> b & 1) && ring_adjacent(a, b, connectivity)) {
        const int ra = find(a), rb = find(b);
        label[std::max(ra, rb)] = std::min(ra, rb);
      }
    }
  }
  for (int i = 0; i < 8; ++i) label[i] = find(i);
  return label;
}

// One ring position per group that matters: every group for 8-connectivity; for
// 4-connectivity only groups that contain an edge site (a lone corner is not adjacent to the
// centre, so removing the centre cannot cut it off).
std::vector<int> relevant_groups(std::uint8_t pattern, Connectivity connectivity) {
  const std::array<int, 8> label = ring_components(pattern, connectivity);
  std::vector<int> representatives;
  for (int root = 0; root < 8; ++root) {
    bool relevant = false;
    int representative = -1;
    for (int i = 0; i < 8; ++i) {
      if (!(pattern >> i & 1) || label[i] != root) continue;
      if (connectivity == Connectivity::kMoore || i % 2 == 0) {
        relevant = true;
        if (representative < 0) representative = i;
      }
    }
    if (relevant) representatives.push_back(representative);
  }
  return representatives;
}

}  // namespace

ConnectivityConstraint::ConnectivityConstraint(Connectivity connectivity, const Lattice& lattice)
    : connectivity_(connectivity),
      periodic_(lattice.boundary_x() == Boundary::kPeriodic ||
                lattice.boundary_y() == Boundary::kPeriodic),
      visit_stamp_(lattice.padded_size(), 0) {
  for (int i = 0; i < 8; ++i) ring_offsets_[i] = lattice.padded_offset(kRing[i]);
  for (int i = 0; i < 8; ++i) {
    if (connectivity == Connectivity::kMoore || i % 2 == 0) {
      adjacency_offsets_.push_back(ring_offsets_[i]);
    }
  }
  for (int pattern = 0; pattern < 256; ++pattern) {
    const std::vector<int> groups =
        relevant_groups(static_cast<std::uint8_t>(pattern), connectivity);
    RingGroups& entry = ring_groups_[pattern];
    entry.count = static_cast<int>(groups.size());  // ≤ 4: groups are separated by gaps
    std::copy(groups.begin(), groups.end(), entry.position.begin());
  }
}

std::uint8_t ConnectivityConstraint::ring_pattern(const Lattice& lattice, SiteIndex site,
                                                  CellId cell) const {
  std::uint8_t pattern = 0;
  for (int i = 0; i < 8; ++i) {
    pattern |= static_cast<std::uint8_t>((lattice.at(site + ring_offsets_[i]) == cell) << i);
  }
  return pattern;
}

bool ConnectivityConstraint::allows(const CopyAttempt& attempt, const CpmState& state) const {
  const Lattice& lattice = state.lattice();
  // With 4-connectivity a diagonal copy (Moore copy neighbourhood) would give the gaining cell
  // a site that touches it only at a corner: the gained site needs an edge neighbour in it.
  constexpr std::uint8_t kEdgeSites = 0b01010101;
  if (connectivity_ == Connectivity::kVonNeumann && attempt.is_extension() &&
      (ring_pattern(lattice, attempt.target, attempt.source_cell) & kEdgeSites) == 0) {
    return false;
  }
  if (!attempt.is_retraction()) return true;
  const CellId cell = attempt.target_cell;
  if (state.cells().area(cell) <= 1) return false;
  if (ring_pattern_is_safe(ring_pattern(lattice, attempt.target, cell))) return true;
  return stays_connected_by_flood_fill(lattice, attempt.target, cell);
}

namespace {

// The fronts of one flood fill as disjoint sets (union-find over at most kMaxRingGroups):
// fronts that met are one set; the fill ends when one set is left.
class FrontSets {
 public:
  static constexpr int kMax = ConnectivityConstraint::kMaxRingGroups;
  explicit FrontSets(int count) : sets_(count) { std::iota(parent_.begin(), parent_.end(), 0); }
  int root(int g) const {
    while (parent_[g] != g) g = parent_[g];
    return g;
  }
  // Front a met front b: their sets become one. True once every front is in one set.
  bool meet(int a, int b) {
    const int ra = root(a), rb = root(b);
    if (ra == rb) return false;
    parent_[std::max(ra, rb)] = std::min(ra, rb);
    return --sets_ == 1;
  }

 private:
  std::array<int, kMax> parent_{};
  int sets_;
};

}  // namespace

// This fill's stamps: base + g for front g, base + kMaxRingGroups for the removed site. The
// stamps of earlier fills are all below base, so nothing needs clearing between fills.
std::uint32_t ConnectivityConstraint::reserve_stamps() const {
  if (stamp_ > std::numeric_limits<std::uint32_t>::max() - 2 * (kMaxRingGroups + 1)) {
    std::fill(visit_stamp_.begin(), visit_stamp_.end(), 0);  // once every ≈ 8e8 fills
    stamp_ = 0;
  }
  const std::uint32_t base = stamp_ + 1;
  stamp_ += kMaxRingGroups + 1;
  return base;
}

// One breadth-first front per group of the ring, grown in turn one site at a time, each
// marking what it reaches with its own stamp. A front that reaches another's site joins it;
// the cell stays connected once all fronts have joined, and is cut as soon as a joined set of
// fronts has nothing left to grow (it has filled its part of the cell without meeting the
// others). The cost is that of the smaller part, not of the whole cell: the part cut off is
// usually a few sites. The same answer as one fill from a group that counts the groups it
// reaches (tests: connectivity_constraint_test.cpp).
bool ConnectivityConstraint::stays_connected_by_flood_fill(const Lattice& lattice, SiteIndex site,
                                                           CellId cell) const {
  const RingGroups& groups = ring_groups_[ring_pattern(lattice, site, cell)];
  const int count = groups.count;
  if (count <= 1) return true;
  const std::uint32_t base = reserve_stamps();
  const std::uint32_t blocked = base + kMaxRingGroups;
  const auto front_of = [&](std::uint32_t mark) {  // the front that marked a site, or −1
    return mark >= base && mark < blocked ? static_cast<int>(mark - base) : -1;
  };
  visit_stamp_[site] = blocked;
  FrontSets sets(count);
  std::array<std::size_t, kMaxRingGroups> head{};
  for (int g = 0; g < count; ++g) {
    const SiteIndex start = lattice.real_site(site + ring_offsets_[groups.position[g]]);
    fronts_[g].assign(1, start);
    const int other = front_of(visit_stamp_[start]);
    if (other >= 0 && sets.meet(g, other)) return true;
    visit_stamp_[start] = base + g;
  }
  while (true) {
    for (int g = 0; g < count; ++g) {
      if (head[g] == fronts_[g].size()) continue;
      const SiteIndex current = fronts_[g][head[g]++];
      for (SiteIndex offset : adjacency_offsets_) {
        // The halo holds kOutsideLattice beyond a wall and live images on a periodic axis,
        // so the id test comes first and only a member of the cell needs its real site.
        const SiteIndex image = current + offset;
        if (lattice.at(image) != cell) continue;
        const SiteIndex next = periodic_ ? lattice.real_site(image) : image;
        const std::uint32_t mark = visit_stamp_[next];
        if (mark == blocked || mark == base + g) continue;
        const int other = front_of(mark);
        if (other >= 0) {
          if (sets.meet(g, other)) return true;
          continue;
        }
        visit_stamp_[next] = base + g;
        fronts_[g].push_back(next);
      }
    }
    // A set of fronts with nothing left to grow has filled its part and met no other.
    std::array<bool, kMaxRingGroups> growing{};
    for (int g = 0; g < count; ++g) growing[sets.root(g)] |= head[g] < fronts_[g].size();
    for (int g = 0; g < count; ++g) {
      if (sets.root(g) == g && !growing[g]) return false;
    }
  }
}

FrozenBorderConstraint::FrozenBorderConstraint(int width, const Lattice& /*lattice*/)
    : width_(width) {}

bool FrozenBorderConstraint::allows(const CopyAttempt& attempt, const CpmState& state) const {
  const Lattice& lattice = state.lattice();
  const int x = lattice.x_of(attempt.target);
  const int y = lattice.y_of(attempt.target);
  if (lattice.boundary_x() == Boundary::kWall && (x < width_ || x >= lattice.width() - width_)) {
    return false;
  }
  return !(lattice.boundary_y() == Boundary::kWall &&
           (y < width_ || y >= lattice.height() - width_));
}

}  // namespace cellmatrix
