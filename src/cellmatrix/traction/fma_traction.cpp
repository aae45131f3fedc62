#include "cellmatrix/traction/fma_traction.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cellmatrix/traction/cell_nodes.hpp"

namespace cellmatrix {

using traction_detail::site_row;

namespace {

// One cell's bounding box as bit rows, for boxes at most 64 sites wide (after an optional
// transposition, see BitBox): bit x of row y is site (x, y) of the box. Four
// planes of `height` words each, plane-major:
//   plane 0: the cell's sites;
//   plane 1: site or the site below it (y − 1) — the tie test of x-major segments (dy ≥ 0);
//   plane 2: site or the site left of it (x − 1) — ties of y-major segments with dx ≥ 0;
//   plane 3: site or the site right of it (x + 1) — ties of y-major segments with dx < 0.
// A tie step of segment_in_cell() (both flanking sites, either suffices) is then one word of
// plane 1–3, like an ordinary step in plane 0. `nodes` has bit x of row y set where node
// (x, y) of the box (the lower-left corner of site (x, y)) is one of the cell's nodes.
struct BitPlanes {
  static constexpr int kMaxWidth = 64;
  std::vector<std::uint64_t> words;
  std::vector<std::uint64_t> nodes;
  int height = 0;

  const std::uint64_t* plane(int p) const { return words.data() + p * height; }

  // site(x, y): does site (x, y) of the box belong to the cell; w ≤ 64.
  template <class Site>
  void build(int w, int h, Site&& site) {
    height = h;
    words.assign(static_cast<std::size_t>(4 * h), 0);
    nodes.assign(static_cast<std::size_t>(h), 0);
    std::uint64_t* in = words.data();
    for (int y = 0; y < h; ++y) {
      std::uint64_t row = 0;
      for (int x = 0; x < w; ++x) row |= static_cast<std::uint64_t>(site(x, y)) << x;
      in[y] = row;
    }
    for (int y = 0; y < h; ++y) {
      in[h + y] = in[y] | (y > 0 ? in[y - 1] : 0);
      in[2 * h + y] = in[y] | in[y] << 1;
      in[3 * h + y] = in[y] | in[y] >> 1;
    }
  }
};

// One step of segment_in_cell() for a node offset (dx, dy), dy ≥ 0: the tested site is
// (ax + sx, ay + row) in `plane`, |sx| = shift; the sign of sx is that of the offset
// (see StepTable). Relative to the start node (ax, ay), whose up-right site is (ax, ay).
struct LosStep {
  std::uint8_t plane;
  std::uint8_t shift;
  std::uint16_t row;
};

// The steps of every offset (dx, dy) with |dx| ≤ 62, dy ≥ 0 (those of a box ≤ 64 sites
// wide), appended row by row of dy as taller cells ask for them. They depend on the offset
// only, not on the cell, so one table serves every call.
struct StepTable {
  static constexpr int kMaxDx = BitPlanes::kMaxWidth - 2;
  static constexpr int kStride = 2 * kMaxDx + 1;
  std::vector<std::uint32_t> begin;  // per (dx, dy) at dy·kStride + dx + kMaxDx, then the end
  std::vector<LosStep> steps;

  int rows() const { return static_cast<int>(begin.size()) / kStride; }

  const LosStep* first(int dx, int dy) const {
    return steps.data() + begin[static_cast<std::size_t>(dy * kStride + dx + kMaxDx)];
  }

  // Makes the table hold every dy up to max_dy (rows are only added). As segment_in_cell(),
  // with dy ≥ 0: the height (or width) of the segment at the centre of step c is
  // minor·(2c+1)/(2·major) = k + rem/(2·major). Offsets with sx < 0 (dx < 0) have every sx
  // negative, those with dx ≥ 0 every sx ≥ 0.
  void extend_to(int max_dy) {
    if (rows() > max_dy) return;
    if (begin.empty()) begin.push_back(0);
    begin.pop_back();  // the end sentinel
    for (int dy = rows(); dy <= max_dy; ++dy) {
      for (int dx = -kMaxDx; dx <= kMaxDx; ++dx) {
        begin.push_back(static_cast<std::uint32_t>(steps.size()));
        if (dy == 0 && dx <= 0) continue;  // never asked: each unordered pair once
        const int adx = std::abs(dx);
        const int major = std::max(adx, dy);
        const int minor = std::min(adx, dy);
        int k = 0;
        int rem = minor;
        for (int c = 0; c < major; ++c) {
          const bool tie = rem == 0;
          LosStep step{};
          if (adx >= dy) {  // x-major: one site per column, row k; tie: rows k − 1, k
            step = {static_cast<std::uint8_t>(tie ? 1 : 0),
                    static_cast<std::uint8_t>(dx > 0 ? c : c + 1), static_cast<std::uint16_t>(k)};
          } else {  // y-major: one site per row, column ±k; tie: columns x − 1, x
            step = {static_cast<std::uint8_t>(tie ? (dx >= 0 ? 2 : 3) : 0),
                    static_cast<std::uint8_t>(dx >= 0 ? k : k + 1), static_cast<std::uint16_t>(c)};
          }
          steps.push_back(step);
          rem += 2 * minor;
          if (rem >= 2 * major) {
            rem -= 2 * major;
            ++k;
          }
        }
      }
    }
    begin.push_back(static_cast<std::uint32_t>(steps.size()));
  }
};

// Boxes up to this many node rows use StepTable (≈ 125·129·70 steps, 4.5 MB at most); taller
// ones (after the transposition) walk every pair.
constexpr int kMaxTableRows = 128;

// How a w × h box is laid out in BitPlanes: transposed when it is wider than 64 sites
// (segment_in_cell() is symmetric under the diagonal mirror, so the transposed cell's visible
// pairs are the transposed pairs); `fits` whether the laid-out box is at most 64 sites wide
// and within the step table's rows.
struct BitBox {
  bool transposed = false;
  int width = 0;
  int height = 0;
  bool fits = false;

  static BitBox of(int w, int h) {
    BitBox box;
    box.transposed = w > BitPlanes::kMaxWidth;
    box.width = box.transposed ? h : w;
    box.height = box.transposed ? w : h;
    box.fits = box.width <= BitPlanes::kMaxWidth && box.height - 2 <= kMaxTableRows;
    return box;
  }
};

// Node sums packed in one word: Σdx in the low 32 bits, Σdy above (two's complement, so a
// negative Σdx borrows from the upper half and unpacking gives it back). |Σ| < 2^31 holds for
// any cell: a node's sum is at most its cell's node count times its extent.
inline std::uint64_t pack_offset(int dx, int dy) {
  return static_cast<std::uint64_t>(static_cast<std::int64_t>(dy) * (std::int64_t{1} << 32) + dx);
}
inline std::int64_t unpacked_x(std::uint64_t sum) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(sum));
}
inline std::int64_t unpacked_y(std::uint64_t sum) {
  return static_cast<std::int64_t>(sum - static_cast<std::uint64_t>(unpacked_x(sum))) >> 32;
}

// For one offset (dx, dy): visible[y] gets bit x set where nodes (x, y) and (x + dx, y + dy)
// are both the cell's and the segment between them passes segment_in_cell(), for node rows
// y in [y0, y1]. One AND of a shifted plane row per step and row: 64 start nodes at once.
template <bool kRight>
void visible_rows(const BitPlanes& planes, const LosStep* steps, int count, int y0, int y1,
                  std::uint64_t* visible) {
  for (int s = 0; s < count; ++s) {
    const std::uint64_t* row = planes.plane(steps[s].plane) + steps[s].row;
    const unsigned shift = steps[s].shift;
    for (int y = y0; y <= y1; ++y) visible[y] &= kRight ? row[y] >> shift : row[y] << shift;
  }
}

// Every unordered pair of the cell's nodes once, 64 start nodes per word: for each offset
// (dx, dy) (dy > 0, or dy = 0 and dx > 0) the candidate pairs are the AND of two node rows and
// the segment test the AND of the shifted plane rows of its steps. Each pair the test fails
// adds d to its start node and −d to its end node in `hidden` (node (x, y) at y·64 + x,
// packed): the visible pairs' sums are then the all-pairs sums less these. Most pairs of a
// cell see each other, so this touches far fewer words than adding the visible ones.
void hidden_pairs_with_bit_rows(const BitPlanes& planes, const StepTable& table, int w, int h,
                                std::vector<std::uint64_t>& candidates,
                                std::vector<std::uint64_t>& visible,
                                std::vector<std::uint64_t>& hidden) {
  const std::uint64_t* nodes = planes.nodes.data();
  candidates.resize(static_cast<std::size_t>(h));
  visible.resize(static_cast<std::size_t>(h));
  hidden.assign(static_cast<std::size_t>(h) * BitPlanes::kMaxWidth, 0);
  std::uint64_t* c = candidates.data();
  std::uint64_t* v = visible.data();
  // Node rows and columns are 1 … h − 1 and 1 … w − 1.
  for (int dy = 0; dy <= h - 2; ++dy) {
    for (int dx = dy == 0 ? 1 : -(w - 2); dx <= w - 2; ++dx) {
      const int y0 = 1;
      const int y1 = h - 1 - dy;
      std::uint64_t any = 0;
      for (int y = y0; y <= y1; ++y) {
        const std::uint64_t end = dx >= 0 ? nodes[y + dy] >> dx : nodes[y + dy] << -dx;
        c[y] = v[y] = nodes[y] & end;
        any |= c[y];
      }
      if (any == 0) continue;
      const int count = std::max(std::abs(dx), dy);
      if (dx >= 0) {
        visible_rows<true>(planes, table.first(dx, dy), count, y0, y1, v);
      } else {
        visible_rows<false>(planes, table.first(dx, dy), count, y0, y1, v);
      }
      const std::uint64_t d = pack_offset(dx, dy);
      const std::ptrdiff_t to_end = dy * BitPlanes::kMaxWidth + dx;
      for (int y = y0; y <= y1; ++y) {
        std::uint64_t* start = hidden.data() + y * BitPlanes::kMaxWidth;
        for (std::uint64_t bits = c[y] & ~v[y]; bits != 0; bits &= bits - 1) {
          const int x = std::countr_zero(bits);
          start[x] += d;
          start[x + to_end] -= d;
        }
      }
    }
  }
}

// One cell's bounding box as a byte plane (1 where the site is the cell's), for the cells too
// large for BitPlanes.
struct CellBytes {
  std::vector<std::uint8_t> bytes;
  int width = 0;
  void build(const Lattice& lattice, CellId cell, int ox, int oy, int w, int h) {
    width = w;
    bytes.assign(static_cast<std::size_t>(w * h), 0);
    for (int y = 0; y < h; ++y) {
      const CellId* row = site_row(lattice, oy + y) + ox;
      for (int x = 0; x < w; ++x) bytes[static_cast<std::size_t>(y * w + x)] = row[x] == cell;
    }
  }
};

// segment_in_cell() on a CellBytes bitmap with a running index.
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

void pairs_walking(const CellBytes& cell_bytes, const LocalCell& cell) {
  for (std::size_t a = 0; a + 1 < cell.n; ++a) {
    const int ax = cell.i[a];
    const int ay = cell.j[a];
    std::int64_t a_x = 0;
    std::int64_t a_y = 0;
    for (std::size_t b = a + 1; b < cell.n; ++b) {
      const int bx = cell.i[b];
      const int by = cell.j[b];
      if (!visible_in_bitmap(cell_bytes.bytes.data(), cell_bytes.width, ax, ay, bx, by)) continue;
      a_x += bx - ax;
      a_y += by - ay;
      cell.sum_x[b] -= bx - ax;
      cell.sum_y[b] -= by - ay;
    }
    cell.sum_x[a] += a_x;
    cell.sum_y[a] += a_y;
  }
}

}  // namespace

namespace traction_detail {

struct LineOfSightScratch {
  BitPlanes planes;
  StepTable table;
  CellBytes cell_bytes;
  std::vector<std::uint64_t> candidates;
  std::vector<std::uint64_t> visible;
  std::vector<std::uint64_t> packed_sums;
  std::vector<std::int32_t> local_i;
  std::vector<std::int32_t> local_j;
  std::vector<std::int64_t> sum_x;
  std::vector<std::int64_t> sum_y;
};

}  // namespace traction_detail

namespace {

using traction_detail::LineOfSightScratch;
using traction_detail::NodeCoord;

// The cell's box, origin (ox, oy), laid out as `box` in BitPlanes; the sums of its nodes (in
// their order) into scratch.sum_x, sum_y.
void line_of_sight_bit_rows(const Lattice& lattice, CellId cell, std::span<const NodeCoord> nodes,
                            int ox, int oy, const BitBox& box, LineOfSightScratch& scratch) {
  const bool transposed = box.transposed;
  const int bw = box.width;
  const int bh = box.height;
  // A node's column and row in the laid-out box (its bit in BitPlanes::nodes, its packed sum).
  auto local = [&](const NodeCoord& node) {
    const int x = transposed ? node.j - oy : node.i - ox;
    const int y = transposed ? node.i - ox : node.j - oy;
    return std::pair{x, y};
  };
  if (transposed) {
    scratch.planes.build(bw, bh,
                         [&](int x, int y) { return site_row(lattice, oy + x)[ox + y] == cell; });
  } else {
    scratch.planes.build(bw, bh,
                         [&](int x, int y) { return site_row(lattice, oy + y)[ox + x] == cell; });
  }
  std::uint64_t* node_rows = scratch.planes.nodes.data();
  for (const NodeCoord& node : nodes) {
    const auto [x, y] = local(node);
    node_rows[y] |= std::uint64_t{1} << x;
  }
  scratch.table.extend_to(bh - 2);
  hidden_pairs_with_bit_rows(scratch.planes, scratch.table, bw, bh, scratch.candidates,
                             scratch.visible, scratch.packed_sums);
  // Over all pairs, node k's sum is Σ_j (x_j − x_k) = S − n·x_k (in the laid-out box).
  std::int64_t all_x = 0, all_y = 0;
  for (const NodeCoord& node : nodes) {
    const auto [x, y] = local(node);
    all_x += x;
    all_y += y;
  }
  const auto n = static_cast<std::int64_t>(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const auto [x, y] = local(nodes[k]);
    const std::uint64_t hidden =
        scratch.packed_sums[static_cast<std::size_t>(y * BitPlanes::kMaxWidth + x)];
    const std::int64_t seen_x = all_x - n * x - unpacked_x(hidden);
    const std::int64_t seen_y = all_y - n * y - unpacked_y(hidden);
    scratch.sum_x[k] = transposed ? seen_y : seen_x;
    scratch.sum_y[k] = transposed ? seen_x : seen_y;
  }
}

void line_of_sight_walking(const Lattice& lattice, CellId cell, std::span<const NodeCoord> nodes,
                           int ox, int oy, int w, int h, LineOfSightScratch& scratch) {
  scratch.cell_bytes.build(lattice, cell, ox, oy, w, h);
  scratch.local_i.resize(nodes.size());
  scratch.local_j.resize(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    scratch.local_i[k] = nodes[k].i - ox;
    scratch.local_j[k] = nodes[k].j - oy;
  }
  const LocalCell local{nodes.size(), scratch.local_i.data(), scratch.local_j.data(),
                        scratch.sum_x.data(), scratch.sum_y.data()};
  pairs_walking(scratch.cell_bytes, local);
}

}  // namespace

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
  // μ = 0 (fig. 3.3's non-contractile cells): every force is 0 · an integer sum, +0 once added
  // to the zeroed output, so the pairs need no testing.
  if (params_.traction == 0.0) return;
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

// Per cell: copy its bounding box into bit rows (BitBox: transposed if it is wider than 64
// sites), test every unordered pair of its nodes once and take each node's sum over the pairs
// it sees. Cells the bit rows cannot hold walk every pair.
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
    const int w = i1 - i0 + 2;
    const int h = j1 - j0 + 2;
    sum_x.assign(n, 0);
    sum_y.assign(n, 0);
    if (const BitBox box = BitBox::of(w, h); box.fits) {
      line_of_sight_bit_rows(lattice, c, {nodes, n}, ox, oy, box, scratch);
    } else {
      line_of_sight_walking(lattice, c, {nodes, n}, ox, oy, w, h, scratch);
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
