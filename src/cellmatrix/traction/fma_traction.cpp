#include "cellmatrix/traction/fma_traction.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "cellmatrix/traction/cell_nodes.hpp"

namespace cellmatrix {

using traction_detail::site_row;

namespace {

// One cell's bounding box as byte planes of W × H sites (W = width), P = W·H bytes each:
//   plane 0: 1 where the site belongs to the cell;
//   plane 1: site or the site below it (y − 1) — the tie test of x-major segments (dy ≥ 0);
//   plane 2: site or the site left of it (x − 1) — ties of y-major segments with dx ≥ 0;
//   plane 3: site or the site right of it (x + 1) — ties of y-major segments with dx < 0.
// A tie step of segment_in_cell() (both flanking sites, either suffices) is then one lookup
// in plane 1–3, like an ordinary step in plane 0.
struct CellPlanes {
  std::vector<std::uint8_t> bytes;
  int width = 0;
  int plane = 0;  // P
  void build(const Lattice& lattice, CellId cell, int ox, int oy, int w, int h) {
    width = w;
    plane = w * h;
    bytes.assign(static_cast<std::size_t>(4 * plane), 0);
    std::uint8_t* in = bytes.data();
    for (int y = 0; y < h; ++y) {
      const CellId* row = site_row(lattice, oy + y) + ox;
      for (int x = 0; x < w; ++x) in[y * w + x] = row[x] == cell ? 1 : 0;
    }
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int k = y * w + x;
        in[plane + k] = in[k] | (y > 0 ? in[k - w] : 0);
        in[2 * plane + k] = in[k] | (x > 0 ? in[k - 1] : 0);
        in[3 * plane + k] = in[k] | (x + 1 < w ? in[k + 1] : 0);
      }
    }
  }
};

// The sites segment_in_cell() tests for every offset (dx, dy) with dx in [−ex, ex], dy in
// [0, ey], as offsets into CellPlanes relative to the start node's up-right site (the site
// (ax, ay) of node (ax, ay)), padded with repeats of the last entry (a harmless second test of
// the same site) to a multiple of 4. The offsets depend on the bitmap size only (cached per
// size, see LineOfSightScratch), and a pair test is then a run of independent lookups without
// any rasterisation arithmetic.
struct OffsetPatterns {
  static constexpr int kGroup = 4;
  std::vector<std::int32_t> begin;  // per (dx, dy): first entry, at dy·stride + dx + ex
  std::vector<std::int32_t> offsets;
  int stride = 0;
  int ex = 0;

  void build(const CellPlanes& planes, int extent_x, int extent_y) {
    ex = extent_x;
    stride = 2 * extent_x + 1;
    begin.assign(static_cast<std::size_t>(stride) * static_cast<std::size_t>(extent_y + 1), 0);
    offsets.clear();
    const int w = planes.width;
    const int p = planes.plane;
    for (int dy = 0; dy <= extent_y; ++dy) {
      for (int dx = -extent_x; dx <= extent_x; ++dx) {
        const auto first = offsets.size();
        begin[static_cast<std::size_t>(dy * stride + dx + extent_x)] =
            static_cast<std::int32_t>(first);
        const int adx = std::abs(dx);
        if (dy == 0 && dx <= 0) continue;  // never asked: b follows a in node order
        // As segment_in_cell(), with dy ≥ 0: height (or width) of the segment at the centre
        // of step c is minor·(2c+1)/(2·major) = k + rem/(2·major).
        const int major = std::max(adx, dy);
        const int minor = std::min(adx, dy);
        int k = 0;
        int rem = minor;
        for (int c = 0; c < major; ++c) {
          const bool tie = rem == 0;
          if (adx >= dy) {  // x-major: one site per column, row ay + k; tie: rows k − 1, k
            const int x = dx > 0 ? c : -1 - c;
            offsets.push_back(k * w + x + (tie ? p : 0));
          } else {  // y-major: one site per row, column ±k; tie: columns x − 1, x
            const int x = dx >= 0 ? k : -k - 1;
            offsets.push_back(c * w + x + (tie ? (dx >= 0 ? 2 * p : 3 * p) : 0));
          }
          rem += 2 * minor;
          if (rem >= 2 * major) {
            rem -= 2 * major;
            ++k;
          }
        }
        while ((offsets.size() - first) % kGroup != 0) offsets.push_back(offsets.back());
      }
    }
  }
};

// segment_in_cell() on plane 0 of a CellPlanes bitmap with a running index (cells too wide
// for OffsetPatterns).
inline bool visible_in_bitmap(const std::uint8_t* bits, int width, int ax, int ay, int bx, int by) {
  const int dx = bx - ax;
  const int dy = by - ay;
  const int adx = std::abs(dx);
  const int ady = std::abs(dy);
  int major, minor, idx, step_major, step_minor;
  if (adx >= ady) {
    if (adx == 0) return true;
    major = adx;
    minor = ady;
    step_major = dx > 0 ? 1 : -1;
    step_minor = dy >= 0 ? width : -width;
    idx = (dy >= 0 ? ay : ay - 1) * width + (dx > 0 ? ax : ax - 1);
  } else {
    major = ady;
    minor = adx;
    step_major = dy > 0 ? width : -width;
    step_minor = dx >= 0 ? 1 : -1;
    idx = (dy > 0 ? ay : ay - 1) * width + (dx >= 0 ? ax : ax - 1);
  }
  // At a tie the second flanking site is one step back along the minor direction.
  int rem = minor;
  for (int c = 0; c < major; ++c) {
    if ((bits[idx] | (rem == 0 ? bits[idx - step_minor] : 0)) == 0) return false;
    idx += step_major;
    rem += 2 * minor;
    if (rem >= 2 * major) {
      rem -= 2 * major;
      idx += step_minor;
    }
  }
  return true;
}

// One cell's nodes in bitmap coordinates, in increasing node index (so that for b after a,
// dy ≥ 0), and their integer force accumulators.
struct LocalCell {
  std::size_t n = 0;
  const std::int32_t* i = nullptr;
  const std::int32_t* j = nullptr;
  std::int64_t* sum_x = nullptr;
  std::int64_t* sum_y = nullptr;
};

// Every unordered pair once; a visible pair adds d = b − a to a and −d to b. Branch-free per
// pair: the walk always runs to the end (hidden pairs are rare), the result masks d.
void pairs_with_patterns(const CellPlanes& planes, const OffsetPatterns& patterns,
                         const LocalCell& cell) {
  const std::uint8_t* bytes = planes.bytes.data();
  const std::int32_t* offsets = patterns.offsets.data();
  for (std::size_t a = 0; a + 1 < cell.n; ++a) {
    const int ax = cell.i[a];
    const int ay = cell.j[a];
    const std::uint8_t* base = bytes + ay * planes.width + ax;
    // begin index of (dx, dy) = dy·stride + bx − ax + ex.
    const std::int32_t* begin = patterns.begin.data() + patterns.ex - ax;
    std::int64_t a_x = 0;
    std::int64_t a_y = 0;
    for (std::size_t b = a + 1; b < cell.n; ++b) {
      const int bx = cell.i[b];
      const int dx = bx - ax;
      const int dy = cell.j[b] - ay;
      const std::int32_t* o = offsets + begin[dy * patterns.stride + bx];
      const int groups =
          (std::max(std::abs(dx), dy) + OffsetPatterns::kGroup - 1) / OffsetPatterns::kGroup;
      int inside = 1;
      for (int g = 0; g < groups; ++g, o += OffsetPatterns::kGroup) {
        inside &= base[o[0]] & base[o[1]] & base[o[2]] & base[o[3]];
      }
      const std::int64_t mask = -static_cast<std::int64_t>(inside);
      const std::int64_t fx = dx & mask;
      const std::int64_t fy = dy & mask;
      a_x += fx;
      a_y += fy;
      cell.sum_x[b] -= fx;
      cell.sum_y[b] -= fy;
    }
    cell.sum_x[a] += a_x;
    cell.sum_y[a] += a_y;
  }
}

void pairs_walking(const CellPlanes& planes, const LocalCell& cell) {
  for (std::size_t a = 0; a + 1 < cell.n; ++a) {
    const int ax = cell.i[a];
    const int ay = cell.j[a];
    std::int64_t a_x = 0;
    std::int64_t a_y = 0;
    for (std::size_t b = a + 1; b < cell.n; ++b) {
      const int bx = cell.i[b];
      const int by = cell.j[b];
      if (!visible_in_bitmap(planes.bytes.data(), planes.width, ax, ay, bx, by)) continue;
      a_x += bx - ax;
      a_y += by - ay;
      cell.sum_x[b] -= bx - ax;
      cell.sum_y[b] -= by - ay;
    }
    cell.sum_x[a] += a_x;
    cell.sum_y[a] += a_y;
  }
}

// Cells up to this node extent use OffsetPatterns (at most (2·64+1)·65 patterns of ≤ 64
// steps, ~2 MB); larger ones walk every pair with visible_in_bitmap().
constexpr int kMaxPatternExtent = 64;

// OffsetPatterns depend only on the bitmap size (w, h); cells of equal size share them, and
// they are kept between calls. The cache is dropped when it holds more than this many
// offsets (16 MB; the 300 × 300 network needs ~50 sizes of ~2000 offsets).
constexpr std::size_t kMaxCachedOffsets = std::size_t{4} << 20;

}  // namespace

namespace traction_detail {

struct LineOfSightScratch {
  CellPlanes planes;
  std::unordered_map<std::uint64_t, OffsetPatterns> patterns;
  std::vector<std::int32_t> local_i;
  std::vector<std::int32_t> local_j;
  std::vector<std::int64_t> sum_x;
  std::vector<std::int64_t> sum_y;
  std::size_t cached_offsets = 0;

  // The patterns of a w × h bitmap (node extents w − 2, h − 2); `planes` must have that size.
  const OffsetPatterns& patterns_for(int w, int h) {
    const std::uint64_t key = static_cast<std::uint64_t>(w) << 32 | static_cast<std::uint32_t>(h);
    auto found = patterns.find(key);
    if (found != patterns.end()) return found->second;
    if (cached_offsets > kMaxCachedOffsets) {
      patterns.clear();
      cached_offsets = 0;
    }
    OffsetPatterns& built = patterns[key];
    built.build(planes, w - 2, h - 2);
    cached_offsets += built.offsets.size() + built.begin.size();
    return built;
  }
};

}  // namespace traction_detail

FmaTraction::~FmaTraction() = default;

FmaTraction::FmaTraction(FmaParams params)
    : params_(params),
      scratch_(std::make_unique<traction_detail::Scratch>()),
      line_of_sight_(std::make_unique<traction_detail::LineOfSightScratch>()) {
  if (!(params_.thickness_m > 0.0) || !(params_.spacing_m > 0.0)) {
    throw std::invalid_argument("fma traction: thickness and spacing must be positive");
  }
}

void FmaTraction::compute(const CpmState& state, std::span<Vec2> nodal_force) const {
  traction_detail::prepare_output(state.lattice(), nodal_force);
  if (params_.line_of_sight) {
    compute_line_of_sight(state, nodal_force);
  } else {
    compute_all_pairs(state, nodal_force);
  }
}

// F_i = μ_t·Σ_j (x_j − x_i) = μ_t·Δx·(S_c − n_c·(i, j)), S_c the sum of the cell's integer
// node coordinates: one pass over the nodes collects the (node, cell) entries, two passes
// over those sum and apply; no pair loop.
void FmaTraction::compute_all_pairs(const CpmState& state, std::span<Vec2> nodal_force) const {
  const Lattice& lattice = state.lattice();
  const CellRegistry& cells = state.cells();
  const CellId cell_count = cells.cell_count();
  const std::span<const traction_detail::NodeCell> entries =
      traction_detail::collect_node_cells(lattice, scratch_->entries);
  traction_detail::NodeSums& sums = scratch_->sums;
  traction_detail::sum_cell_nodes(entries, cell_count, sums);

  const double base = params_.traction / params_.thickness_m * params_.spacing_m;
  std::vector<double>& scale = scratch_->per_cell_x;
  scale.assign(cell_count, base);
  if (params_.divide_by_area) {
    for (CellId c = 1; c < cell_count; ++c) {
      if (cells.area(c) > 0) scale[c] = base / static_cast<double>(cells.area(c));
    }
  }
  const int nodes_x = lattice.width() + 1;
  for (const traction_detail::NodeCell& e : entries) {
    const CellId c = e.cell;
    Vec2& f = nodal_force[static_cast<std::size_t>(e.i + e.j * nodes_x)];
    f.x += scale[c] * static_cast<double>(sums.sum_i[c] - sums.count[c] * e.i);
    f.y += scale[c] * static_cast<double>(sums.sum_j[c] - sums.count[c] * e.j);
  }
}

// Per cell: copy its bounding box into local byte planes, tabulate the tested sites of every
// offset, then test every unordered pair of its nodes once and add ±d to the two ends.
void FmaTraction::compute_line_of_sight(const CpmState& state, std::span<Vec2> nodal_force) const {
  const Lattice& lattice = state.lattice();
  const CellRegistry& cells = state.cells();
  const CellId cell_count = cells.cell_count();
  const std::span<const traction_detail::NodeCell> entries =
      traction_detail::collect_node_cells(lattice, scratch_->entries);
  traction_detail::CellNodeLists& lists = scratch_->lists;
  traction_detail::gather_cell_nodes(entries, cell_count, lists);

  const double base = params_.traction / params_.thickness_m * params_.spacing_m;
  const int nodes_x = lattice.width() + 1;
  traction_detail::LineOfSightScratch& scratch = *line_of_sight_;
  CellPlanes& planes = scratch.planes;
  std::vector<std::int32_t>& local_i = scratch.local_i;
  std::vector<std::int32_t>& local_j = scratch.local_j;
  std::vector<std::int64_t>& sum_x = scratch.sum_x;
  std::vector<std::int64_t>& sum_y = scratch.sum_y;

  for (CellId c = 1; c < cell_count; ++c) {
    const auto first = static_cast<std::size_t>(lists.begin[c]);
    const auto n = static_cast<std::size_t>(lists.begin[c + 1]) - first;
    if (n < 2) continue;
    const traction_detail::NodeCoord* nodes = lists.nodes.data() + first;

    int i0 = nodes[0].i, i1 = nodes[0].i, j0 = nodes[0].j, j1 = nodes[0].j;
    for (std::size_t k = 1; k < n; ++k) {
      i0 = std::min(i0, nodes[k].i);
      i1 = std::max(i1, nodes[k].i);
      j0 = std::min(j0, nodes[k].j);
      j1 = std::max(j1, nodes[k].j);
    }
    // Sites x in [i0 − 1, i1], y in [j0 − 1, j1]: every site a segment between two of the
    // nodes can test. Interior nodes keep them inside the lattice.
    const int ox = i0 - 1;
    const int oy = j0 - 1;
    planes.build(lattice, c, ox, oy, i1 - i0 + 2, j1 - j0 + 2);

    local_i.resize(n);
    local_j.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      local_i[k] = nodes[k].i - ox;
      local_j[k] = nodes[k].j - oy;
    }
    sum_x.assign(n, 0);
    sum_y.assign(n, 0);
    const LocalCell local{n, local_i.data(), local_j.data(), sum_x.data(), sum_y.data()};
    if (std::max(i1 - i0, j1 - j0) <= kMaxPatternExtent) {
      pairs_with_patterns(planes, scratch.patterns_for(planes.width, j1 - j0 + 2), local);
    } else {
      pairs_walking(planes, local);
    }

    const double scale = params_.divide_by_area ? base / static_cast<double>(cells.area(c)) : base;
    for (std::size_t k = 0; k < n; ++k) {
      Vec2& f = nodal_force[static_cast<std::size_t>(nodes[k].i + nodes[k].j * nodes_x)];
      f.x += scale * static_cast<double>(sum_x[k]);
      f.y += scale * static_cast<double>(sum_y[k]);
    }
  }
}

}  // namespace cellmatrix
