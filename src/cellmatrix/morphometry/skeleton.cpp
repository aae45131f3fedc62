#include "cellmatrix/morphometry/skeleton.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>

namespace cellmatrix::morphometry {

namespace {

// The 8 neighbours in ring order N, NE, E, SE, S, SW, W, NW (Zhang & Suen's P2 … P9), y up.
constexpr std::array<PixelOffset, 8> kRing{
    {{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}}};

std::array<bool, 8> ring_of(const BinaryImage& image, int x, int y) {
  std::array<bool, 8> ring{};
  for (std::size_t i = 0; i < 8; ++i)
    ring[i] = image.at_or(x + kRing[i].dx, y + kRing[i].dy, false);
  return ring;
}

int neighbour_count(const std::array<bool, 8>& ring) {
  return static_cast<int>(std::count(ring.begin(), ring.end(), true));
}

// Number of 0 → 1 transitions around the ring (Zhang & Suen's A(P1)).
int transitions(const std::array<bool, 8>& ring) {
  int count = 0;
  for (std::size_t i = 0; i < 8; ++i) count += !ring[i] && ring[(i + 1) % 8] ? 1 : 0;
  return count;
}

// Zhang–Suen thinning visits only the border: foreground pixels with a background (or
// outside) 8-neighbour. An interior pixel has B = 8 > 6 and is never removed, so each
// sub-iteration removes exactly what a scan of the whole image would, at the cost of the
// border rather than of the image (≈ 100× fewer pixels for the ch. 6 tissue).
class ThinningBorder {
 public:
  explicit ThinningBorder(const BinaryImage& image) : listed_(image.width(), image.height()) {
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        if (!image.at(x, y)) continue;
        const auto ring = ring_of(image, x, y);
        if (std::find(ring.begin(), ring.end(), false) != ring.end()) list(x, y);
      }
    }
  }

  // One Zhang–Suen sub-iteration; returns whether a pixel was removed. first: the
  // sub-iteration that removes south-east boundary pixels (P2·P4·P6 = 0 and P4·P6·P8 = 0).
  bool thinning_pass(BinaryImage& image, bool first) {
    std::vector<PixelOffset> removable;
    for (const PixelOffset& q : pixels_) {
      const auto p = ring_of(image, q.dx, q.dy);  // p[0] = P2 … p[7] = P9
      const int b = neighbour_count(p);
      if (b < 2 || b > 6 || transitions(p) != 1) continue;
      const bool keep = first ? (p[0] && p[2] && p[4]) || (p[2] && p[4] && p[6])
                              : (p[0] && p[2] && p[6]) || (p[0] && p[4] && p[6]);
      if (!keep) removable.push_back(q);
    }
    for (const PixelOffset& q : removable) image.set(q.dx, q.dy, false);
    // The removed pixels leave the border; their foreground neighbours join it.
    std::erase_if(pixels_, [&](const PixelOffset& q) { return !image.at(q.dx, q.dy); });
    for (const PixelOffset& q : removable) {
      for (const PixelOffset& o : kRing) {
        const int x = q.dx + o.dx, y = q.dy + o.dy;
        if (image.at_or(x, y, false) && !listed_.at(x, y)) list(x, y);
      }
    }
    return !removable.empty();
  }

 private:
  void list(int x, int y) {
    listed_.set(x, y, true);
    pixels_.push_back({x, y});
  }

  BinaryImage listed_;
  std::vector<PixelOffset> pixels_;
};

// Number of 8-connected groups among the set ring positions: consecutive positions touch, and
// so do two axial neighbours around a corner (N and E, …).
int ring_components(const std::array<bool, 8>& ring) {
  std::array<int, 8> parent{};
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const auto join = [&](int a, int b) {
    if (ring[a] && ring[b]) parent[find(a)] = find(b);
  };
  for (int i = 0; i < 8; ++i) join(i, (i + 1) % 8);
  for (int i = 0; i < 8; i += 2) join(i, (i + 2) % 8);
  int groups = 0;
  for (int i = 0; i < 8; ++i) groups += ring[i] && find(i) == i ? 1 : 0;
  return groups;
}

// A pixel that thinning leaves at a diagonal step: ≥ 3 neighbours, two consecutive ones (an
// axial and a diagonal neighbour that touch each other directly), and removable without
// changing the topology (one neighbour group, and a background axial neighbour).
bool is_redundant(const BinaryImage& image, int x, int y) {
  const auto ring = ring_of(image, x, y);
  if (neighbour_count(ring) < 3 || ring_components(ring) != 1) return false;
  if (ring[0] && ring[2] && ring[4] && ring[6]) return false;
  for (std::size_t i = 0; i < 8; ++i) {
    if (ring[i] && ring[(i + 1) % 8]) return true;
  }
  return false;
}

bool remove_redundant(BinaryImage& image) {
  bool changed = false;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (image.at(x, y) && is_redundant(image, x, y)) {
        image.set(x, y, false);
        changed = true;
      }
    }
  }
  return changed;
}

double step_length(const PixelOffset& a, const PixelOffset& b) {
  return a.dx != b.dx && a.dy != b.dy ? std::numbers::sqrt2 : 1.0;
}

// Node ids per pixel: end points and junction clusters get ids ≥ 0, chain pixels -1.
class SkeletonNodes {
 public:
  explicit SkeletonNodes(const BinaryImage& skeleton)
      : skeleton_(skeleton), node_(skeleton.pixels().size(), -1), degree_(node_.size(), 0) {
    BinaryImage junction_pixels(skeleton.width(), skeleton.height());
    for (int y = 0; y < skeleton.height(); ++y) {
      for (int x = 0; x < skeleton.width(); ++x) {
        if (!skeleton.at(x, y)) continue;
        degree_[index(x, y)] = neighbour_count(ring_of(skeleton, x, y));
        junction_pixels.set(x, y, degree_[index(x, y)] >= 3);
      }
    }
    const ComponentLabels clusters = label_components(junction_pixels, Adjacency::kEight);
    junctions_ = static_cast<int>(clusters.sizes.size());
    int next = junctions_;
    for (std::size_t i = 0; i < node_.size(); ++i) {
      if (clusters.label[i] >= 0) node_[i] = clusters.label[i];
      if (skeleton.pixels()[i] != 0 && degree_[i] == 1) {
        node_[i] = next++;
        ++end_points_;
      }
    }
  }

  int node(int x, int y) const { return node_[index(x, y)]; }
  int degree(int x, int y) const { return degree_[index(x, y)]; }
  bool is_chain(int x, int y) const { return skeleton_.at(x, y) && degree(x, y) == 2; }
  int junctions() const { return junctions_; }
  int end_points() const { return end_points_; }

 private:
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(y) * skeleton_.width();
  }
  const BinaryImage& skeleton_;
  std::vector<int> node_;
  std::vector<int> degree_;
  int junctions_ = 0;
  int end_points_ = 0;
};

class BranchTracer {
 public:
  BranchTracer(const BinaryImage& skeleton, const SkeletonNodes& nodes)
      : skeleton_(skeleton), nodes_(nodes), visited_(skeleton.width(), skeleton.height()) {}

  // Follows the chain that leaves node pixel `from` through its neighbour `first`.
  void trace_from(PixelOffset from, PixelOffset first, std::vector<SkeletonBranch>& out) {
    SkeletonBranch branch;
    branch.pixels = {from, first};
    PixelOffset previous = from;
    PixelOffset current = first;
    while (nodes_.node(current.dx, current.dy) < 0) {
      visited_.set(current.dx, current.dy, true);
      const PixelOffset next = next_pixel(current, previous);
      previous = current;
      current = next;
      branch.pixels.push_back(current);
    }
    const int start = nodes_.node(from.dx, from.dy);
    const int end = nodes_.node(current.dx, current.dy);
    // A chain pixel touching two pixels of one junction cluster is part of the junction.
    if (start == end && branch.pixels.size() <= 3) return;
    finish(branch, start, end);
    out.push_back(std::move(branch));
  }

  // Chains left unvisited after tracing from every node are closed loops.
  void trace_loops(std::vector<SkeletonBranch>& out) {
    for (int y = 0; y < skeleton_.height(); ++y) {
      for (int x = 0; x < skeleton_.width(); ++x) {
        if (!nodes_.is_chain(x, y) || visited_.at(x, y)) continue;
        out.push_back(trace_loop({x, y}));
      }
    }
  }

  bool visited(PixelOffset p) const { return visited_.at(p.dx, p.dy); }

 private:
  SkeletonBranch trace_loop(PixelOffset start) {
    SkeletonBranch branch;
    branch.loop = true;
    branch.pixels = {start};
    visited_.set(start.dx, start.dy, true);
    PixelOffset previous = start;
    PixelOffset current = next_pixel(start, start);
    while (!(current == start)) {
      visited_.set(current.dx, current.dy, true);
      branch.pixels.push_back(current);
      const PixelOffset next = next_pixel(current, previous);
      previous = current;
      current = next;
    }
    branch.pixels.push_back(start);
    finish(branch, -1, -1);
    return branch;
  }

  // The neighbour of a chain pixel that is not `previous` (the first one for a loop's start).
  PixelOffset next_pixel(PixelOffset current, PixelOffset previous) const {
    for (const PixelOffset& o : kRing) {
      const PixelOffset n{current.dx + o.dx, current.dy + o.dy};
      if (skeleton_.at_or(n.dx, n.dy, false) && !(n == previous)) return n;
    }
    return previous;
  }

  void finish(SkeletonBranch& branch, int start, int end) const {
    for (std::size_t i = 1; i < branch.pixels.size(); ++i) {
      branch.length += step_length(branch.pixels[i - 1], branch.pixels[i]);
    }
    const auto is_end_point = [&](int node) { return node >= nodes_.junctions(); };
    branch.terminal = !branch.loop && (is_end_point(start) || is_end_point(end));
  }

  const BinaryImage& skeleton_;
  const SkeletonNodes& nodes_;
  BinaryImage visited_;
};

}  // namespace

BinaryImage zhang_suen_thinning(const BinaryImage& image) {
  BinaryImage thin = image;
  ThinningBorder border(thin);
  bool changed = true;
  while (changed) {
    const bool first = border.thinning_pass(thin, true);
    const bool second = border.thinning_pass(thin, false);
    changed = first || second;
  }
  return thin;
}

BinaryImage skeletonise(const BinaryImage& image) {
  BinaryImage skeleton = zhang_suen_thinning(image);
  while (remove_redundant(skeleton)) {
  }
  return skeleton;
}

SkeletonGraph skeleton_graph(const BinaryImage& skeleton) {
  const SkeletonNodes nodes(skeleton);
  BranchTracer tracer(skeleton, nodes);
  SkeletonGraph graph;
  graph.junctions = nodes.junctions();
  graph.end_points = nodes.end_points();
  for (int y = 0; y < skeleton.height(); ++y) {
    for (int x = 0; x < skeleton.width(); ++x) {
      const int node = skeleton.at(x, y) ? nodes.node(x, y) : -1;
      if (node < 0) continue;
      for (const PixelOffset& o : kRing) {
        const PixelOffset n{x + o.dx, y + o.dy};
        if (!skeleton.at_or(n.dx, n.dy, false)) continue;
        const int other = nodes.node(n.dx, n.dy);
        if (other < 0 && !tracer.visited(n)) {
          tracer.trace_from({x, y}, n, graph.branches);
        } else if (other >= 0 && other != node && node < other) {
          tracer.trace_from({x, y}, n, graph.branches);  // two adjacent nodes
        }
      }
    }
  }
  tracer.trace_loops(graph.branches);
  return graph;
}

BinaryImage prune_spurs(const BinaryImage& skeleton, double min_length) {
  BinaryImage pruned = skeleton;
  while (true) {
    const SkeletonGraph graph = skeleton_graph(pruned);
    if (graph.junctions == 0) return pruned;
    const SkeletonNodes nodes(pruned);
    bool removed = false;
    for (const SkeletonBranch& branch : graph.branches) {
      if (!branch.terminal || branch.length >= min_length) continue;
      // The junction's own pixels stay; the spur's chain and end point go.
      for (const PixelOffset& p : branch.pixels) {
        if (nodes.degree(p.dx, p.dy) >= 3 || !pruned.at(p.dx, p.dy)) continue;
        pruned.set(p.dx, p.dy, false);
        removed = true;
      }
    }
    if (!removed) return pruned;
    while (remove_redundant(pruned)) {
    }
  }
}

BranchStatistics branch_statistics(const SkeletonGraph& graph) {
  BranchStatistics stats;
  stats.count = static_cast<int>(graph.branches.size());
  for (const SkeletonBranch& b : graph.branches) stats.total_length += b.length;
  if (stats.count > 0) stats.mean_length = stats.total_length / stats.count;
  stats.end_points = graph.end_points;
  stats.junctions = graph.junctions;
  return stats;
}

namespace {

std::size_t pixel_index(const BinaryImage& image, PixelOffset p) {
  return static_cast<std::size_t>(p.dx) + static_cast<std::size_t>(p.dy) * image.width();
}

bool within_disc(PixelOffset p, PixelOffset centre, int radius) {
  const int dx = p.dx - centre.dx, dy = p.dy - centre.dy;
  return dx * dx + dy * dy <= radius * radius;
}

// Flood fill (8-connected) through the skeleton less the two discs, from `start`: the size of
// its component if that holds only pixels of the branch, -1 as soon as it reaches another.
// `branch_pixels` marks the branch with 1; the fill marks what it reaches with 2 and resets
// those marks to 1 before returning.
std::int64_t detached_size(const BinaryImage& skeleton, std::vector<std::uint8_t>& branch_pixels,
                           PixelOffset start, PixelOffset a, PixelOffset b, int radius) {
  const auto removed = [&](PixelOffset p) {
    return within_disc(p, a, radius) || within_disc(p, b, radius);
  };
  std::vector<PixelOffset> stack{start};
  std::vector<PixelOffset> reached{start};
  branch_pixels[pixel_index(skeleton, start)] = 2;
  bool detached = true;
  while (!stack.empty() && detached) {
    const PixelOffset p = stack.back();
    stack.pop_back();
    for (const PixelOffset& o : kRing) {
      const PixelOffset n{p.dx + o.dx, p.dy + o.dy};
      if (!skeleton.at_or(n.dx, n.dy, false) || removed(n)) continue;
      std::uint8_t& mark = branch_pixels[pixel_index(skeleton, n)];
      if (mark == 0) {
        detached = false;
        break;
      }
      if (mark == 2) continue;
      mark = 2;
      reached.push_back(n);
      stack.push_back(n);
    }
  }
  for (const PixelOffset& p : reached) branch_pixels[pixel_index(skeleton, p)] = 1;
  return detached ? static_cast<std::int64_t>(reached.size()) : -1;
}

// disc_removal_length with a scratch image of the branch's pixels (cleared again on return).
double disc_removal_length(const BinaryImage& skeleton, const SkeletonBranch& branch,
                           std::vector<std::uint8_t>& branch_pixels) {
  const auto pixel_count = static_cast<double>(branch.pixels.size() - (branch.loop ? 1 : 0));
  if (branch.loop || branch.pixels.size() < 2) return pixel_count;
  for (const PixelOffset& p : branch.pixels) branch_pixels[pixel_index(skeleton, p)] = 1;
  const PixelOffset a = branch.pixels.front(), b = branch.pixels.back();
  double length = pixel_count;
  for (int w = 1;; ++w) {
    const auto left = std::find_if(branch.pixels.begin(), branch.pixels.end(), [&](auto p) {
      return !within_disc(p, a, w) && !within_disc(p, b, w);
    });
    if (left == branch.pixels.end()) break;  // swallowed before it came loose
    const std::int64_t size = detached_size(skeleton, branch_pixels, *left, a, b, w);
    if (size > 0) {
      length = static_cast<double>(size) + 2.0 * w;
      break;
    }
  }
  for (const PixelOffset& p : branch.pixels) branch_pixels[pixel_index(skeleton, p)] = 0;
  return length;
}

}  // namespace

double disc_removal_length(const BinaryImage& skeleton, const SkeletonBranch& branch) {
  std::vector<std::uint8_t> branch_pixels(skeleton.pixels().size(), 0);
  return disc_removal_length(skeleton, branch, branch_pixels);
}

BranchStatistics branch_statistics(const BinaryImage& skeleton, const SkeletonGraph& graph) {
  BranchStatistics stats = branch_statistics(graph);
  if (stats.count == 0) return stats;
  std::vector<std::uint8_t> branch_pixels(skeleton.pixels().size(), 0);
  double sum = 0.0;
  for (const SkeletonBranch& b : graph.branches) {
    sum += disc_removal_length(skeleton, b, branch_pixels);
  }
  stats.mean_removal_length = sum / stats.count;
  return stats;
}

BranchStatistics branch_lengths(const BinaryImage& tissue, const SkeletonOptions& options) {
  const BinaryImage shape =
      options.largest_component_only ? largest_component(tissue, Adjacency::kEight) : tissue;
  BinaryImage skeleton = skeletonise(shape);
  if (options.min_spur_length > 0.0) skeleton = prune_spurs(skeleton, options.min_spur_length);
  const SkeletonGraph graph = skeleton_graph(skeleton);
  return options.removal_length ? branch_statistics(skeleton, graph) : branch_statistics(graph);
}

}  // namespace cellmatrix::morphometry
