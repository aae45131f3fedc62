// Traction models: balance, the line-of-sight rasterisation (symmetry, mirror symmetry,
// convex and non-convex cells), closed forms against brute-force pair sums, area division,
// border nodes, shared nodes, the Hamiltonian virtual-work forces against a literal reading
// of appendix A, and the registry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/cpm/hamiltonian.hpp"
#include "cellmatrix/cpm/terms/adhesion_term.hpp"
#include "cellmatrix/cpm/terms/area_terms.hpp"
#include "cellmatrix/cpm/testing.hpp"
#include "cellmatrix/traction/centroid_traction.hpp"
#include "cellmatrix/traction/fma_traction.hpp"
#include "cellmatrix/traction/hamiltonian_traction.hpp"
#include "cellmatrix/traction/register_traction.hpp"

namespace cellmatrix {
namespace {

constexpr double kSpacing = 2.5e-6;

// ---- configurations ----------------------------------------------------------------------

CpmState empty_state(int width, int height, int kinds = 1) {
  std::vector<CellKind> kind_list{{"medium", 0.0}};
  for (int k = 1; k <= kinds; ++k) kind_list.push_back({"kind" + std::to_string(k), 50.0});
  Lattice lattice(width, height, Boundary::kWall, Boundary::kWall, 2);
  CellRegistry cells(kind_list, 0, 0);
  return CpmState(std::move(lattice), std::move(cells), Neighbourhood::of_order(2));
}

// rows[r][c] is site (margin + c, margin + r); '.' is medium, 'A', 'B', ... cells 1, 2, ...
CpmState from_picture(const std::vector<std::string>& rows, int margin = 2) {
  const int width = static_cast<int>(rows[0].size()) + 2 * margin;
  const int height = static_cast<int>(rows.size()) + 2 * margin;
  CpmState state = empty_state(width, height);
  int max_cell = 0;
  for (const std::string& row : rows) {
    for (char ch : row) {
      if (ch != '.') max_cell = std::max(max_cell, ch - 'A' + 1);
    }
  }
  for (int c = 0; c < max_cell; ++c) state.add_cell(1);
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    for (int col = 0; col < static_cast<int>(rows[r].size()); ++col) {
      const char ch = rows[r][col];
      if (ch == '.') continue;
      state.copy_site(state.lattice().index(margin + col, margin + r),
                      static_cast<CellId>(ch - 'A' + 1));
    }
  }
  return state;
}

CpmState rectangle(int w, int h, int margin = 2) {
  return from_picture(std::vector<std::string>(static_cast<std::size_t>(h), std::string(w, 'A')),
                      margin);
}

CpmState disc(double radius, int margin = 2) {
  const int r = static_cast<int>(std::ceil(radius));
  std::vector<std::string> rows;
  for (int y = -r; y <= r; ++y) {
    std::string row;
    for (int x = -r; x <= r; ++x) row += x * x + y * y <= radius * radius ? 'A' : '.';
    rows.push_back(row);
  }
  return from_picture(rows, margin);
}

const std::vector<std::string> kLShape = {
    "AA......", "AAA.....", "AAA.....", "AAAAAAAA", "AAAAAAA.", ".AAAAA..",
};
const std::vector<std::string> kCShape = {
    "..AAAAA.", ".AAAAAAA", "AAA.....", "AA......", "AA......", "AAA.....", ".AAAAAA.", "..AAAAA.",
};
// Irregular, no symmetry at all (mirror tests).
const std::vector<std::string> kBlob = {
    "...AA....", "..AAAA...", ".AAAAAA..", "AAAA.AAA.", "AAA...AAA", ".AA....AA", "..A.....A",
};

// A copy of `state` holding only the sites of `cell` (same ids, same kinds).
CpmState only_cell(const CpmState& state, CellId cell) {
  const Lattice& l = state.lattice();
  CpmState out = empty_state(l.width(), l.height(), state.cells().kind_count() - 1);
  for (CellId c = 1; c < state.cells().cell_count(); ++c) out.add_cell(state.cells().kind(c));
  for (int y = 0; y < l.height(); ++y) {
    for (int x = 0; x < l.width(); ++x) {
      if (l.at(x, y) == cell) out.copy_site(out.lattice().index(x, y), cell);
    }
  }
  return out;
}

enum class Mirror { kX, kY, kDiagonal };

CpmState mirrored(const CpmState& state, Mirror m) {
  const Lattice& l = state.lattice();
  const int w = l.width(), h = l.height();
  CpmState out = m == Mirror::kDiagonal ? empty_state(h, w) : empty_state(w, h);
  for (CellId c = 1; c < state.cells().cell_count(); ++c) out.add_cell(state.cells().kind(c));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const CellId c = l.at(x, y);
      if (c == kMediumCell) continue;
      const int mx = m == Mirror::kX ? w - 1 - x : (m == Mirror::kY ? x : y);
      const int my = m == Mirror::kX ? y : (m == Mirror::kY ? h - 1 - y : x);
      out.copy_site(out.lattice().index(mx, my), c);
    }
  }
  return out;
}

// ---- helpers -------------------------------------------------------------------------------

std::vector<Vec2> forces_of(const TractionModel& model, const CpmState& state) {
  std::vector<Vec2> f(traction_node_count(state.lattice()));
  model.compute(state, f);
  return f;
}

int node_index(const Lattice& l, int i, int j) {
  return i + j * (l.width() + 1);
}

bool is_cell_node(const Lattice& l, int i, int j, CellId c) {
  if (i <= 0 || j <= 0 || i >= l.width() || j >= l.height()) return false;
  return l.at(i - 1, j - 1) == c || l.at(i, j - 1) == c || l.at(i - 1, j) == c || l.at(i, j) == c;
}

struct Node {
  int i, j;
};

std::vector<Node> nodes_of(const Lattice& l, CellId c) {
  std::vector<Node> out;
  for (int j = 0; j <= l.height(); ++j) {
    for (int i = 0; i <= l.width(); ++i) {
      if (is_cell_node(l, i, j, c)) out.push_back({i, j});
    }
  }
  return out;
}

bool visible(const Lattice& l, CellId c, Node a, Node b) {
  return segment_in_cell(a.i, a.j, b.i, b.j, [&](int x, int y) { return l.at(x, y) == c; });
}

// Literal double sum of eq. 2.7 / 3.10 / 4.9 over ordered pairs, in newtons per metre.
std::vector<Vec2> brute_force_fma(const CpmState& state, const FmaParams& p) {
  const Lattice& l = state.lattice();
  std::vector<Vec2> f(traction_node_count(l));
  for (CellId c = 1; c < state.cells().cell_count(); ++c) {
    const std::vector<Node> nodes = nodes_of(l, c);
    double mu = p.traction / p.thickness_m;
    if (p.divide_by_area) mu /= static_cast<double>(state.cells().area(c));
    for (const Node& a : nodes) {
      Vec2 sum;
      for (const Node& b : nodes) {
        if (p.line_of_sight && !visible(l, c, a, b)) continue;
        sum += Vec2{(b.i - a.i) * p.spacing_m, (b.j - a.j) * p.spacing_m};
      }
      f[static_cast<std::size_t>(node_index(l, a.i, a.j))] += mu * sum;
    }
  }
  return f;
}

double max_norm(const std::vector<Vec2>& f) {
  double m = 0.0;
  for (const Vec2& v : f) m = std::max({m, std::abs(v.x), std::abs(v.y)});
  return m;
}

void expect_close(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double relative,
                  const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  const double tolerance = relative * std::max({max_norm(a), max_norm(b), 1e-300});
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_NEAR(a[k].x, b[k].x, tolerance) << what << " node " << k;
    ASSERT_NEAR(a[k].y, b[k].y, tolerance) << what << " node " << k;
  }
}

Vec2 total(const std::vector<Vec2>& f) {
  Vec2 s;
  for (const Vec2& v : f) s += v;
  return s;
}

double total_magnitude(const std::vector<Vec2>& f) {
  double s = 0.0;
  for (const Vec2& v : f) s += std::abs(v.x) + std::abs(v.y);
  return s;
}

FmaParams fma(bool line_of_sight, bool divide_by_area) {
  FmaParams p;
  p.line_of_sight = line_of_sight;
  p.divide_by_area = divide_by_area;
  p.spacing_m = kSpacing;
  return p;
}

std::vector<CpmState> sample_states() {
  std::vector<CpmState> states;
  states.push_back(from_picture(kLShape));
  states.push_back(from_picture(kCShape));
  states.push_back(from_picture(kBlob));
  states.push_back(disc(4.3));
  states.push_back(from_picture({"AAAB.", "AABBB", "CAABB", "CCC.B"}));
  RandomStream random(11, 5, 0);
  for (int pattern = 0; pattern < 3; ++pattern) {  // ragged, holes, disconnected pieces
    std::vector<std::string> rows;
    for (int y = 0; y < 12; ++y) {
      std::string row;
      for (int x = 0; x < 14; ++x) row += random.below(10) < 7 ? 'A' : '.';
      rows.push_back(row);
    }
    states.push_back(from_picture(rows, 1));
  }
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    testing::TestLatticeOptions o;
    o.width = 30;
    o.height = 26;
    o.cells = 7;
    o.disc_radius = 2.5 + static_cast<double>(seed);
    states.push_back(testing::make_random_state(o, seed));  // cells touch walls, overlap
  }
  return states;
}

std::vector<std::unique_ptr<TractionModel>> balanced_models() {
  std::vector<std::unique_ptr<TractionModel>> models;
  for (bool los : {false, true}) {
    for (bool divide : {false, true})
      models.push_back(std::make_unique<FmaTraction>(fma(los, divide)));
  }
  CentroidParams centroid;
  centroid.spacing_m = kSpacing;
  models.push_back(std::make_unique<CentroidTraction>(centroid));
  return models;
}

// ---- FMA and centroid -----------------------------------------------------------------------

TEST(FmaTraction, ClosedFormsEqualTheBruteForceDoubleSum) {
  for (const CpmState& state : sample_states()) {
    for (bool los : {false, true}) {
      for (bool divide : {false, true}) {
        const FmaParams p = fma(los, divide);
        expect_close(forces_of(FmaTraction(p), state), brute_force_fma(state, p), 1e-12,
                     "los=" + std::to_string(los) + " divide=" + std::to_string(divide));
      }
    }
  }
}

TEST(FmaTraction, LongCellsAndReusedModelsAgreeWithTheBruteForce) {
  // Boxes wider than 64 sites are transposed into the bit rows (long_l, zigzag, the 65-wide
  // bar); boxes larger than 64 both ways (the square frame) or with more than 128 rows after
  // the transposition (the 140-site bars) walk every pair. One model object reused over many
  // configurations (its step table) matches fresh ones.
  std::vector<std::string> long_l(3, std::string(70, 'A'));
  for (int r = 0; r < 6; ++r) long_l.push_back("AAA" + std::string(67, '.'));
  std::vector<std::string> zigzag;
  for (int r = 0; r < 5; ++r) {
    std::string row(66, '.');
    for (int x = 0; x < 66; ++x) {
      if ((x / 6 + r) % 3 != 0) row[static_cast<std::size_t>(x)] = 'A';
    }
    zigzag.push_back(row);
  }
  std::vector<std::string> frame(70, "AA" + std::string(66, '.') + "AA");
  frame[0] = frame[1] = frame[68] = frame[69] = std::string(70, 'A');
  frame[30] = std::string(70, 'A');  // a bar across: some long segments see, some do not
  const std::vector<std::string> tall(140, "AAA");
  const std::vector<std::string> wide(3, std::string(140, 'A'));
  for (const auto& rows :
       {long_l, zigzag, std::vector<std::string>(2, std::string(65, 'A')), frame, tall, wide}) {
    const CpmState state = from_picture(rows);
    for (bool divide : {false, true}) {
      const FmaParams p = fma(true, divide);
      expect_close(forces_of(FmaTraction(p), state), brute_force_fma(state, p), 1e-12, "long");
    }
  }
  const FmaTraction reused(fma(true, false));
  for (int round = 0; round < 2; ++round) {
    for (const CpmState& state : sample_states()) {
      ASSERT_EQ(forces_of(reused, state), forces_of(FmaTraction(fma(true, false)), state));
    }
  }
}

TEST(FmaTraction, ForcesOfEachCellSumToZero) {
  for (const CpmState& state : sample_states()) {
    for (const auto& model : balanced_models()) {
      for (CellId c = 1; c < state.cells().cell_count(); ++c) {
        const std::vector<Vec2> f = forces_of(*model, only_cell(state, c));
        const Vec2 sum = total(f);
        const double scale = total_magnitude(f);
        EXPECT_LE(std::abs(sum.x), 1e-12 * scale) << model->name() << " cell " << c;
        EXPECT_LE(std::abs(sum.y), 1e-12 * scale) << model->name() << " cell " << c;
      }
      const std::vector<Vec2> all = forces_of(*model, state);
      EXPECT_LE(std::abs(total(all).x) + std::abs(total(all).y), 1e-12 * total_magnitude(all));
    }
  }
}

TEST(FmaTraction, NoTractionGivesPositiveZeroForcesEverywhere) {
  // μ = 0 skips the pair tests; the forces must be what the sums would give, +0 (not −0,
  // not the previous call's forces: the span is filled with garbage first).
  for (const CpmState& state : sample_states()) {
    for (bool line_of_sight : {true, false}) {
      for (bool divide_by_area : {true, false}) {
        FmaParams p = fma(line_of_sight, divide_by_area);
        p.traction = 0.0;
        std::vector<Vec2> f(traction_node_count(state.lattice()), Vec2{1.0, -1.0});
        FmaTraction(p).compute(state, f);
        for (const Vec2& v : f) {
          ASSERT_TRUE(v.x == 0.0 && v.y == 0.0 && !std::signbit(v.x) && !std::signbit(v.y));
        }
      }
    }
  }
}

TEST(FmaTraction, RectanglesSeeEveryPairAndPullTowardsTheNodeCentroid) {
  for (auto [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {1, 6}, {3, 5}, {7, 4}, {9, 9}}) {
    const CpmState state = rectangle(w, h);
    const Lattice& l = state.lattice();
    const std::vector<Node> nodes = nodes_of(l, 1);
    for (const Node& a : nodes) {
      for (const Node& b : nodes) ASSERT_TRUE(visible(l, 1, a, b)) << w << "x" << h;
    }
    const std::vector<Vec2> los = forces_of(FmaTraction(fma(true, false)), state);
    const std::vector<Vec2> all = forces_of(FmaTraction(fma(false, false)), state);
    ASSERT_EQ(los, all);
    double cx = 0.0, cy = 0.0;
    for (const Node& n : nodes) {
      cx += n.i;
      cy += n.j;
    }
    cx /= static_cast<double>(nodes.size());
    cy /= static_cast<double>(nodes.size());
    const double mu_t = 1e-5 / 10e-6;
    for (const Node& n : nodes) {
      const Vec2 f = los[static_cast<std::size_t>(node_index(l, n.i, n.j))];
      const double k = mu_t * kSpacing * static_cast<double>(nodes.size());
      EXPECT_NEAR(f.x, k * (cx - n.i), 1e-12 * k);
      EXPECT_NEAR(f.y, k * (cy - n.j), 1e-12 * k);
    }
  }
}

TEST(FmaTraction, DigitalDiscPullsInwardsButIsNotConvex) {
  // A digital disc is not convex: chords between the outer corners of its boundary steps
  // cut through medium sites, so line of sight drops a few pairs; forces still point inwards.
  const CpmState state = disc(5.0);
  const Lattice& l = state.lattice();
  const std::vector<Node> nodes = nodes_of(l, 1);
  int hidden = 0;
  for (const Node& a : nodes) {
    for (const Node& b : nodes) hidden += visible(l, 1, a, b) ? 0 : 1;
  }
  EXPECT_GT(hidden, 0);
  EXPECT_LT(hidden, static_cast<int>(nodes.size() * nodes.size()) / 10);  // r = 5: 7.9 %
  const std::vector<Vec2> f = forces_of(FmaTraction(fma(true, false)), state);
  const double c = 0.5 * (l.width());  // the disc is centred on the lattice
  for (const Node& n : nodes) {
    const Vec2 v = f[static_cast<std::size_t>(node_index(l, n.i, n.j))];
    const double rx = c - n.i, ry = c - n.j;
    const double r = std::hypot(rx, ry);
    if (r < 1.0) continue;
    const double cosine = (v.x * rx + v.y * ry) / (std::hypot(v.x, v.y) * r);
    EXPECT_GT(cosine, 0.95) << "node " << n.i << "," << n.j;
  }
}

TEST(FmaTraction, RasterisationIsSymmetric) {
  // Every ordered pair of nodes of irregular cells, and of random site patterns.
  std::vector<CpmState> states = {from_picture(kLShape), from_picture(kCShape),
                                  from_picture(kBlob)};
  RandomStream random(7, 3, 0);
  for (int pattern = 0; pattern < 6; ++pattern) {
    std::vector<std::string> rows;
    for (int y = 0; y < 11; ++y) {
      std::string row;
      for (int x = 0; x < 13; ++x) row += random.below(10) < 7 ? 'A' : '.';
      rows.push_back(row);
    }
    states.push_back(from_picture(rows, 1));
  }
  for (const CpmState& state : states) {
    const Lattice& l = state.lattice();
    const std::vector<Node> nodes = nodes_of(l, 1);
    int seen = 0, hidden = 0;
    for (const Node& a : nodes) {
      for (const Node& b : nodes) {
        const bool ab = visible(l, 1, a, b);
        ASSERT_EQ(ab, visible(l, 1, b, a)) << a.i << "," << a.j << " – " << b.i << "," << b.j;
        (ab ? seen : hidden) += 1;
      }
    }
    EXPECT_GT(seen, 0);
    EXPECT_GT(hidden, 0);
  }
}

TEST(FmaTraction, TestedSitesFollowTheSegment) {
  // Diagonal: exactly the sites on the diagonal; horizontal: either flanking site suffices;
  // (0,0) → (3,1): columns 0, 1, 2 at heights 1/6, 1/2, 5/6 → row 0 each.
  std::vector<std::pair<int, int>> asked;
  const auto record = [&](int x, int y) {
    asked.emplace_back(x, y);
    return true;
  };
  segment_in_cell(0, 0, 3, 3, record);
  EXPECT_EQ(asked, (std::vector<std::pair<int, int>>{{0, 0}, {1, 1}, {2, 2}}));
  asked.clear();
  segment_in_cell(0, 0, 3, 1, record);
  EXPECT_EQ(asked, (std::vector<std::pair<int, int>>{{0, 0}, {1, 0}, {2, 0}}));
  asked.clear();
  segment_in_cell(3, 1, 0, 0, record);
  EXPECT_EQ(asked, (std::vector<std::pair<int, int>>{{2, 0}, {1, 0}, {0, 0}}));
  asked.clear();
  segment_in_cell(0, 0, 2, -5, record);  // y-major, downwards: rows −1 … −5
  EXPECT_EQ(asked, (std::vector<std::pair<int, int>>{{0, -1}, {0, -2}, {0, -3}, {1, -4}, {1, -5}}));
  // Horizontal segment along y = 4: sites (x, 3) or (x, 4) per unit edge.
  const auto only_row_three = [](int, int y) { return y == 3; };
  const auto only_row_five = [](int, int y) { return y == 5; };
  EXPECT_TRUE(segment_in_cell(1, 4, 6, 4, only_row_three));
  EXPECT_FALSE(segment_in_cell(1, 4, 6, 4, only_row_five));
  // (0,0) → (3,2) passes the midpoint of the edge between sites (1,0) and (1,1): a tie.
  const auto not_1_0 = [](int x, int y) { return !(x == 1 && y == 0); };
  const auto not_1_either = [](int x, int y) { return !(x == 1 && (y == 0 || y == 1)); };
  EXPECT_TRUE(segment_in_cell(0, 0, 3, 2, not_1_0));
  EXPECT_FALSE(segment_in_cell(0, 0, 3, 2, not_1_either));
}

TEST(FmaTraction, MirroredShapesGiveMirroredForces) {
  std::vector<std::unique_ptr<TractionModel>> models = balanced_models();
  CentroidParams sites;
  sites.spacing_m = kSpacing;
  sites.center = CentroidKind::kSiteCentroid;
  models.push_back(std::make_unique<CentroidTraction>(sites));
  for (const auto& rows : {kBlob, kCShape, kLShape}) {
    const CpmState state = from_picture(rows);
    const Lattice& l = state.lattice();
    for (Mirror m : {Mirror::kX, Mirror::kY, Mirror::kDiagonal}) {
      const CpmState image = mirrored(state, m);
      const Lattice& li = image.lattice();
      for (const auto& model : models) {
        const std::vector<Vec2> f = forces_of(*model, state);
        const std::vector<Vec2> g = forces_of(*model, image);
        const double tolerance = 1e-12 * max_norm(f);
        for (int j = 0; j <= l.height(); ++j) {
          for (int i = 0; i <= l.width(); ++i) {
            const Vec2 a = f[static_cast<std::size_t>(node_index(l, i, j))];
            Vec2 expected;
            int mi = i, mj = j;
            if (m == Mirror::kX) {
              mi = l.width() - i;
              expected = {-a.x, a.y};
            } else if (m == Mirror::kY) {
              mj = l.height() - j;
              expected = {a.x, -a.y};
            } else {
              mi = j;
              mj = i;
              expected = {a.y, a.x};
            }
            const Vec2 b = g[static_cast<std::size_t>(node_index(li, mi, mj))];
            ASSERT_NEAR(b.x, expected.x, tolerance) << model->name() << " mirror " << int(m);
            ASSERT_NEAR(b.y, expected.y, tolerance) << model->name() << " mirror " << int(m);
          }
        }
      }
    }
  }
}

TEST(FmaTraction, LineOfSightDropsPairsAcrossTheGapOfAC) {
  const CpmState state = from_picture(kCShape);
  const Lattice& l = state.lattice();
  // Upper arm tip node (margin + 8, margin + 1) and lower arm tip (margin + 7, margin + 7):
  // the segment between them crosses the gap.
  const Node upper{2 + 8, 2 + 1}, lower{2 + 7, 2 + 7};
  ASSERT_TRUE(is_cell_node(l, upper.i, upper.j, 1));
  ASSERT_TRUE(is_cell_node(l, lower.i, lower.j, 1));
  EXPECT_FALSE(visible(l, 1, upper, lower));
  // Across the gap every pair between the two arms' right halves is hidden.
  for (int a = 6; a <= 8; ++a) {
    for (int b = 6; b <= 7; ++b) EXPECT_FALSE(visible(l, 1, {2 + a, 2 + 1}, {2 + b, 2 + 7}));
  }
  const std::vector<Vec2> los = forces_of(FmaTraction(fma(true, false)), state);
  const std::vector<Vec2> all = forces_of(FmaTraction(fma(false, false)), state);
  // All pairs pulls the upper tip down across the gap; line of sight pulls it along its arm.
  const Vec2 tip_all = all[static_cast<std::size_t>(node_index(l, upper.i, upper.j))];
  const Vec2 tip_los = los[static_cast<std::size_t>(node_index(l, upper.i, upper.j))];
  EXPECT_GT(tip_all.y, 0.0);  // towards the centroid (rows grow downwards in the picture)
  EXPECT_LT(std::abs(tip_los.y) / std::abs(tip_los.x), std::abs(tip_all.y) / std::abs(tip_all.x));
  EXPECT_LT(std::hypot(tip_los.x, tip_los.y), std::hypot(tip_all.x, tip_all.y));
}

TEST(FmaTraction, AreaDivisionScalesByTheInverseArea) {
  for (const CpmState& state : sample_states()) {
    for (bool los : {false, true}) {
      for (CellId c = 1; c < state.cells().cell_count(); ++c) {
        const CpmState one = only_cell(state, c);
        const std::vector<Vec2> plain = forces_of(FmaTraction(fma(los, false)), one);
        const std::vector<Vec2> divided = forces_of(FmaTraction(fma(los, true)), one);
        const double a = static_cast<double>(state.cells().area(c));
        std::vector<Vec2> expected;
        for (const Vec2& v : plain) expected.push_back((1.0 / a) * v);
        expect_close(divided, expected, 1e-14, "area division");
      }
    }
  }
}

TEST(FmaTraction, BorderNodesGetNoForce) {
  // A cell filling the lattice's bottom rows and left columns reaches the border nodes.
  const CpmState state = from_picture({"AAAA...", "AAAAA..", "AAAAAA.", "AAAAAAA"}, 0);
  const Lattice& l = state.lattice();
  for (const auto& model : balanced_models()) {
    const std::vector<Vec2> f = forces_of(*model, state);
    for (int j = 0; j <= l.height(); ++j) {
      for (int i = 0; i <= l.width(); ++i) {
        const Vec2 v = f[static_cast<std::size_t>(node_index(l, i, j))];
        const bool border = i == 0 || j == 0 || i == l.width() || j == l.height();
        if (border) {
          EXPECT_EQ(v, Vec2{}) << model->name() << " node " << i << "," << j;
        } else if (is_cell_node(l, i, j, 1)) {
          EXPECT_NE(v, Vec2{}) << model->name() << " node " << i << "," << j;
        }
      }
    }
    const Vec2 sum = total(f);
    EXPECT_LE(std::abs(sum.x) + std::abs(sum.y), 1e-12 * total_magnitude(f));
  }
}

TEST(FmaTraction, ASharedNodeGetsTheSumOfBothCells) {
  const CpmState state = from_picture({"AAAB.", "AABBB", "CAABB", "CCC.B"});
  const Lattice& l = state.lattice();
  for (const auto& model : balanced_models()) {
    const std::vector<Vec2> f = forces_of(*model, state);
    std::vector<Vec2> sum(f.size());
    for (CellId c = 1; c <= 3; ++c) {
      const std::vector<Vec2> one = forces_of(*model, only_cell(state, c));
      for (std::size_t k = 0; k < f.size(); ++k) sum[k] += one[k];
    }
    expect_close(f, sum, 1e-14, std::string(model->name()));
    // Node (margin + 3, margin + 1) touches cells A and B, node (margin + 1, margin + 3) A and C.
    EXPECT_TRUE(is_cell_node(l, 5, 3, 1) && is_cell_node(l, 5, 3, 2));
    EXPECT_TRUE(is_cell_node(l, 3, 5, 1) && is_cell_node(l, 3, 5, 3));
  }
}

TEST(CentroidTraction, NodeMeanEqualsAllPairsFma) {
  CentroidParams p;
  p.spacing_m = kSpacing;
  for (const CpmState& state : sample_states()) {
    ASSERT_EQ(forces_of(CentroidTraction(p), state),
              forces_of(FmaTraction(fma(false, false)), state));
  }
}

TEST(CentroidTraction, SiteCentroidPullsTowardsTheCentreOfMass) {
  CentroidParams p;
  p.spacing_m = kSpacing;
  p.center = CentroidKind::kSiteCentroid;
  for (const auto& rows : {kBlob, kLShape}) {
    const CpmState state = from_picture(rows);
    const Lattice& l = state.lattice();
    const std::vector<Vec2> f = forces_of(CentroidTraction(p), state);
    const CellShape shape = state.cells().shape(1);
    const double cx = shape.centroid_x + 0.5, cy = shape.centroid_y + 0.5;  // node units
    const std::vector<Node> nodes = nodes_of(l, 1);
    const double k = p.traction / p.thickness_m * kSpacing * static_cast<double>(nodes.size());
    Vec2 node_mean;
    for (const Node& n : nodes) {
      const Vec2 v = f[static_cast<std::size_t>(node_index(l, n.i, n.j))];
      EXPECT_NEAR(v.x, k * (cx - n.i), 1e-12 * k * 10);
      EXPECT_NEAR(v.y, k * (cy - n.j), 1e-12 * k * 10);
      node_mean += Vec2{static_cast<double>(n.i), static_cast<double>(n.j)};
    }
    node_mean = (1.0 / static_cast<double>(nodes.size())) * node_mean;
    // Not balanced: the net force is μ_t·n²·Δx·(X − x̄).
    const Vec2 net = total(f);
    const double n = static_cast<double>(nodes.size());
    EXPECT_NEAR(net.x, k * n * (cx - node_mean.x), 1e-10 * k * n);
    EXPECT_NEAR(net.y, k * n * (cy - node_mean.y), 1e-10 * k * n);
  }
  // Balanced for a centrally symmetric cell.
  const std::vector<Vec2> f = forces_of(CentroidTraction(p), rectangle(5, 3));
  EXPECT_LE(std::abs(total(f).x) + std::abs(total(f).y), 1e-12 * total_magnitude(f));
}

TEST(Traction, RejectsASpanOfTheWrongSize) {
  const CpmState state = rectangle(3, 3);
  std::vector<Vec2> f(traction_node_count(state.lattice()) - 1);
  EXPECT_THROW(FmaTraction(fma(true, false)).compute(state, f), std::invalid_argument);
}

// ---- Hamiltonian (appendix A) ---------------------------------------------------------------

struct TestHamiltonian {
  Hamiltonian h;
};

std::unique_ptr<TestHamiltonian> make_hamiltonian(const CpmState& state, bool adhesion) {
  auto out = std::make_unique<TestHamiltonian>();
  AbsoluteAreaLaw area;
  area.lambda.assign(state.cells().kind_count(), 2.0);
  out->h.add_term(std::make_unique<CellAreaTerm<AbsoluteAreaLaw>>(area));
  CompressionLaw compression;
  compression.lambda.assign(state.cells().kind_count(), 0.3);
  out->h.add_term(std::make_unique<CellAreaTerm<CompressionLaw>>(compression));
  if (adhesion) {
    const KindId k = state.cells().kind_count();
    AdhesionParams p;
    p.contact_energy.assign(static_cast<std::size_t>(k) * k, 0.0);
    for (KindId a = 0; a < k; ++a) {
      for (KindId b = 0; b < k; ++b) {
        p.contact_energy[a * k + b] = a == b && a == 0 ? 0.0 : (a == 0 || b == 0 ? 1.25 : 2.5);
      }
    }
    out->h.add_term(std::make_unique<AdhesionTerm>(p, state.lattice(), k));
  }
  return out;
}

// Appendix A read literally: ΔĤ per membrane (eq. 7.3), f_d per node (eq. 7.4–7.7), and the
// least-squares problem (eq. 7.12) solved through its 2 × 2 normal equations.
std::vector<Vec2> literal_appendix_a(const CpmState& state, const Hamiltonian& h, double w) {
  const Lattice& l = state.lattice();
  const auto work = [&](int x, int y, int dx, int dy) {
    const int px = x + dx, py = y + dy;
    const CellId a = l.at(x, y), b = l.at(px, py);
    if (a == b) return 0.0;
    const SiteIndex s = l.index(x, y), t = l.index(px, py);
    const double forward = h.delta_energy({s, t, a, b, -dx, -dy}, state);
    const double backward = h.delta_energy({t, s, b, a, dx, dy}, state);
    return (forward - backward) / 2.0;
  };
  const double r = 1.0 / std::sqrt(2.0);
  const double u[4][2] = {{0, 1}, {r, r}, {1, 0}, {r, -r}};
  std::vector<Vec2> f(traction_node_count(l));
  for (int j = 1; j < l.height(); ++j) {
    for (int i = 1; i < l.width(); ++i) {
      const double fd[4] = {
          w * (-work(i - 1, j - 1, 0, 1) - work(i, j - 1, 0, 1)), -work(i - 1, j - 1, 1, 1) * r,
          w * (-work(i - 1, j - 1, 1, 0) - work(i - 1, j, 1, 0)), -work(i - 1, j, 1, -1) * r};
      double m00 = 0, m01 = 0, m11 = 0, b0 = 0, b1 = 0;
      for (int d = 0; d < 4; ++d) {
        m00 += u[d][0] * u[d][0];
        m01 += u[d][0] * u[d][1];
        m11 += u[d][1] * u[d][1];
        b0 += u[d][0] * fd[d];
        b1 += u[d][1] * fd[d];
      }
      const double det = m00 * m11 - m01 * m01;
      f[static_cast<std::size_t>(node_index(l, i, j))] = {(m11 * b0 - m01 * b1) / det,
                                                          (m00 * b1 - m01 * b0) / det};
    }
  }
  return f;
}

TEST(HamiltonianTraction, EqualsALiteralReadingOfAppendixA) {
  for (const CpmState& state : sample_states()) {
    const auto h = make_hamiltonian(state, true);
    for (AxisWeight weight : {AxisWeight::kThesis, AxisWeight::kMean}) {
      HamiltonianTractionParams p;
      p.axis_weight = weight;
      const std::vector<Vec2> f = forces_of(HamiltonianTraction(p, h->h), state);
      expect_close(f, literal_appendix_a(state, h->h, weight == AxisWeight::kThesis ? 0.25 : 0.5),
                   1e-12, "appendix A");
      p.force_scale = 3e-4;
      std::vector<Vec2> scaled;
      for (const Vec2& v : f) scaled.push_back(3e-4 * v);
      expect_close(forces_of(HamiltonianTraction(p, h->h), state), scaled, 1e-14, "scale");
    }
  }
}

TEST(HamiltonianTraction, AreaTermsGiveBalancedInwardForcesOnTheMembrane) {
  // Cells away from the walls (at a wall the membrane has no partner site and the border
  // nodes drop their share, so the random states that touch walls are not balanced).
  const std::vector<CpmState> states = sample_states();
  for (std::size_t k = 0; k < 8; ++k) {  // the pictures and random patterns
    const CpmState& state = states[k];
    const auto area_only = make_hamiltonian(state, false);
    const std::vector<Vec2> f = forces_of(HamiltonianTraction({}, area_only->h), state);
    EXPECT_LE(std::abs(total(f).x) + std::abs(total(f).y), 1e-12 * total_magnitude(f)) << k;
    // Adhesion balances on the smooth pictures, but ragged patterns (k ≥ 5) keep a small net
    // force: the thesis's construction is not exactly balanced for neighbourhood terms.
    const auto with_adhesion = make_hamiltonian(state, true);
    const std::vector<Vec2> g = forces_of(HamiltonianTraction({}, with_adhesion->h), state);
    const double net = std::abs(total(g).x) + std::abs(total(g).y);
    EXPECT_LE(net, (k < 5 ? 1e-12 : 1e-3) * total_magnitude(g)) << k;
  }
  // One disc, contractile (λ·a² + λ(a − A)² with a > A): membrane nodes pulled to the centre,
  // interior nodes free.
  CpmState state = disc(5.0);
  state.cells().set_target_area(1, 20.0);
  const auto h = make_hamiltonian(state, false);
  const std::vector<Vec2> f = forces_of(HamiltonianTraction({}, h->h), state);
  const Lattice& l = state.lattice();
  const double c = 0.5 * l.width();
  for (const Node& n : nodes_of(l, 1)) {
    const Vec2 v = f[static_cast<std::size_t>(node_index(l, n.i, n.j))];
    const bool membrane = !(l.at(n.i - 1, n.j - 1) == 1 && l.at(n.i, n.j - 1) == 1 &&
                            l.at(n.i - 1, n.j) == 1 && l.at(n.i, n.j) == 1);
    if (!membrane) {
      EXPECT_EQ(v, Vec2{});
    } else {
      EXPECT_GT(v.x * (c - n.i) + v.y * (c - n.j), 0.0) << n.i << "," << n.j;
    }
  }
}

TEST(HamiltonianTraction, MirroredShapesGiveMirroredForces) {
  const CpmState state = from_picture(kBlob);
  const Lattice& l = state.lattice();
  for (Mirror m : {Mirror::kX, Mirror::kY, Mirror::kDiagonal}) {
    const CpmState image = mirrored(state, m);
    const auto h = make_hamiltonian(state, true);
    const auto hi = make_hamiltonian(image, true);
    const std::vector<Vec2> f = forces_of(HamiltonianTraction({}, h->h), state);
    const std::vector<Vec2> g = forces_of(HamiltonianTraction({}, hi->h), image);
    for (int j = 0; j <= l.height(); ++j) {
      for (int i = 0; i <= l.width(); ++i) {
        const Vec2 a = f[static_cast<std::size_t>(node_index(l, i, j))];
        Vec2 e = m == Mirror::kX ? Vec2{-a.x, a.y}
                                 : (m == Mirror::kY ? Vec2{a.x, -a.y} : Vec2{a.y, a.x});
        const int mi = m == Mirror::kX ? l.width() - i : (m == Mirror::kY ? i : j);
        const int mj = m == Mirror::kX ? j : (m == Mirror::kY ? l.height() - j : i);
        const Vec2 b = g[static_cast<std::size_t>(node_index(image.lattice(), mi, mj))];
        ASSERT_NEAR(b.x, e.x, 1e-12 * max_norm(f));
        ASSERT_NEAR(b.y, e.y, 1e-12 * max_norm(f));
      }
    }
  }
}

// ---- registry --------------------------------------------------------------------------------

ParamValues values(const std::string& type, const std::string& body) {
  const TractionFactory* factory = find_traction(type);
  if (factory == nullptr) throw std::logic_error("no traction " + type);
  return validate_object(toml::parse(body), factory->spec, "sample", "traction");
}

TEST(TractionRegistry, BuildsEveryTypeWithUnitsConverted) {
  const CpmState state = from_picture(kLShape);
  const auto h = make_hamiltonian(state, true);
  const TractionContext context{state.lattice(), kSpacing, &h->h};
  for (const char* type : {"fma", "centroid", "hamiltonian"}) {
    const std::string body = std::string(type) == "hamiltonian" ? "force_scale = 1e-4" : "";
    const auto model = find_traction(type)->make(values(type, body), context);
    EXPECT_EQ(model->name(), type);
    EXPECT_GT(max_norm(forces_of(*model, state)), 0.0);
  }
  // Defaults: 0.01 nN/µm over 10 µm = 1 N/m², line of sight, no area division.
  const auto defaults = find_traction("fma")->make(values("fma", ""), context);
  expect_close(forces_of(*defaults, state), forces_of(FmaTraction(fma(true, false)), state), 1e-15,
               "defaults");
  const auto ch4 = find_traction("fma")->make(
      values("fma", "traction = 1\nthickness = 1\ndivide_by_area = true\nline_of_sight = false"),
      context);
  FmaParams p = fma(false, true);
  p.traction = 1e-3;
  p.thickness_m = 1e-6;
  expect_close(forces_of(*ch4, state), forces_of(FmaTraction(p), state), 1e-15, "ch. 4");
  const auto* fma_model = dynamic_cast<const FmaTraction*>(ch4.get());
  ASSERT_NE(fma_model, nullptr);
  EXPECT_DOUBLE_EQ(fma_model->params().traction / fma_model->params().thickness_m, 1e3);

  const auto sites =
      find_traction("centroid")->make(values("centroid", "center = \"sites\""), context);
  EXPECT_EQ(dynamic_cast<const CentroidTraction&>(*sites).params().center,
            CentroidKind::kSiteCentroid);
}

TEST(TractionRegistry, RejectsWhatItCannotModel) {
  const CpmState state = from_picture(kLShape);
  EXPECT_THROW(find_traction("hamiltonian")
                   ->make(values("hamiltonian", "force_scale = 1"),
                          TractionContext{state.lattice(), kSpacing, nullptr}),
               InputError);
  EXPECT_THROW(values("hamiltonian", ""), InputError);  // force_scale is required
  EXPECT_THROW(values("fma", "traction = -1"), InputError);
  testing::TestLatticeOptions o;
  o.boundary_x = Boundary::kPeriodic;
  const CpmState periodic = testing::make_random_state(o, 1);
  EXPECT_THROW(find_traction("fma")->make(values("fma", ""),
                                          TractionContext{periodic.lattice(), kSpacing, nullptr}),
               InputError);
}

}  // namespace
}  // namespace cellmatrix
