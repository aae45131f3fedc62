#include "cellmatrix/cpm/terms/connectivity_constraint.hpp"

#include <algorithm>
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
    : connectivity_(connectivity), visit_stamp_(lattice.padded_size(), 0) {
  for (int i = 0; i < 8; ++i) ring_offsets_[i] = lattice.padded_offset(kRing[i]);
  for (int i = 0; i < 8; ++i) {
    if (connectivity == Connectivity::kMoore || i % 2 == 0) {
      adjacency_offsets_.push_back(ring_offsets_[i]);
    }
  }
  for (int pattern = 0; pattern < 256; ++pattern) {
    safe_pattern_[pattern] =
        relevant_groups(static_cast<std::uint8_t>(pattern), connectivity).size() <= 1;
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
  if (safe_pattern_[ring_pattern(lattice, attempt.target, cell)]) return true;
  return stays_connected_by_flood_fill(lattice, attempt.target, cell);
}

bool ConnectivityConstraint::stays_connected_by_flood_fill(const Lattice& lattice, SiteIndex site,
                                                           CellId cell) const {
  const std::vector<int> groups = relevant_groups(ring_pattern(lattice, site, cell), connectivity_);
  if (groups.size() <= 1) return true;
  if (++stamp_ == 0) {  // wrapped: clear once every 2³² calls
    std::fill(visit_stamp_.begin(), visit_stamp_.end(), 0);
    stamp_ = 1;
  }
  std::vector<SiteIndex> goals;
  for (int g : groups) goals.push_back(lattice.real_site(site + ring_offsets_[g]));
  visit_stamp_[site] = stamp_;  // the removed site blocks the fill
  queue_.assign(1, goals.front());
  visit_stamp_[goals.front()] = stamp_;
  std::size_t reached = 1;
  for (std::size_t head = 0; head < queue_.size() && reached < goals.size(); ++head) {
    const SiteIndex current = queue_[head];
    for (SiteIndex offset : adjacency_offsets_) {
      const SiteIndex next = lattice.real_site(current + offset);
      if (next < 0 || visit_stamp_[next] == stamp_ || lattice.at(next) != cell) continue;
      visit_stamp_[next] = stamp_;
      queue_.push_back(next);
      if (std::find(goals.begin(), goals.end(), next) != goals.end()) ++reached;
    }
  }
  return reached == goals.size();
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
