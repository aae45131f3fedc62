#include "cellmatrix/init/initialiser.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "cellmatrix/io/csv_grid.hpp"
#include "cellmatrix/io/png_writer.hpp"

namespace cellmatrix {
namespace {

KindId kind_of(const ParamValues& v, const CpmState& state) {
  const std::string name = v.text("kind");
  const KindId kind = state.cells().find_kind(name);
  if (kind == state.cells().kind_count() || kind == kMediumKind) {
    throw v.error("kind", "unknown cell kind '" + name + "' in '" + v.path() + ".kind'");
  }
  return kind;
}

// Centre given as [x, y] in sites; [-1, -1] (the default) means the lattice centre.
std::pair<double, double> centre_of(const ParamValues& v, const CpmState& state) {
  const std::vector<double> c = v.reals("center");
  if (c.size() != 2) throw v.error("center", "'" + v.path() + ".center' must be [x, y]");
  const double cx = c[0] < 0 ? 0.5 * (state.lattice().width() - 1) : c[0];
  const double cy = c[1] < 0 ? 0.5 * (state.lattice().height() - 1) : c[1];
  return {cx, cy};
}

void place_cell(CpmState& state, const std::vector<SiteIndex>& sites, KindId kind) {
  const CellId cell = state.add_cell(kind);
  for (SiteIndex s : sites) state.copy_site(s, cell);
}

int checked_area(const ParamValues& v, const CpmState& state, const std::vector<SiteIndex>& sites,
                 int area) {
  if (static_cast<int>(sites.size()) < area) {
    throw v.error("area", "not enough free sites for a cell of " + std::to_string(area) +
                              " sites in '" + v.path() + "'");
  }
  (void)state;
  return area;
}

ParamSpec kind_spec() {
  return {"kind", ParamType::kString, "", std::nullopt, std::nullopt, "", "cell kind name", {}};
}
ParamSpec center_spec() {
  return {"center",
          ParamType::kRealArray,
          "sites",
          -1.0,
          std::nullopt,
          "[-1, -1]",
          "centre [x, y]; [-1, -1] = lattice centre",
          {}};
}

void apply_disc(const ParamValues& v, CpmState& state, RandomStream&, const std::string&) {
  const auto [cx, cy] = centre_of(v, state);
  const int area = static_cast<int>(v.integer("area"));
  const auto sites = nearest_medium_sites(state, cx, cy, area);
  checked_area(v, state, sites, area);
  place_cell(state, sites, kind_of(v, state));
}

void apply_pair(const ParamValues& v, CpmState& state, RandomStream&, const std::string&) {
  const auto [cx, cy] = centre_of(v, state);
  const double half = 0.5 * v.real("distance");
  const double angle = v.real("angle_deg") * std::numbers::pi / 180.0;
  const int area = static_cast<int>(v.integer("area"));
  const KindId kind = kind_of(v, state);
  for (double sign : {-1.0, 1.0}) {
    const auto sites = nearest_medium_sites(state, cx + sign * half * std::cos(angle),
                                            cy + sign * half * std::sin(angle), area);
    checked_area(v, state, sites, area);
    place_cell(state, sites, kind);
  }
}

struct Region {
  int x0, y0, x1, y1;  // half-open [x0, x1) × [y0, y1)
};

Region region_of(const ParamValues& v, const CpmState& state) {
  const std::vector<double> r = v.reals("region");
  const int w = state.lattice().width(), h = state.lattice().height();
  if (r.empty()) {
    const int m = static_cast<int>(v.integer("margin"));
    return {m, m, w - m, h - m};
  }
  if (r.size() != 4 || r[0] >= r[2] || r[1] >= r[3] || r[2] > w || r[3] > h) {
    throw v.error("region",
                  "'" + v.path() + ".region' must be [x0, y0, x1, y1] inside the lattice");
  }
  return {static_cast<int>(r[0]), static_cast<int>(r[1]), static_cast<int>(r[2]),
          static_cast<int>(r[3])};
}

void apply_scatter(const ParamValues& v, CpmState& state, RandomStream& random,
                   const std::string&) {
  const KindId kind = kind_of(v, state);
  const Region region = region_of(v, state);
  if (region.x0 >= region.x1 || region.y0 >= region.y1) {
    throw v.error("margin", "'" + v.path() + "' leaves an empty region");
  }
  const int seed_area = static_cast<int>(v.integer("seed_area"));
  const std::int64_t count = v.integer("count");
  const double density = v.real("density");
  const Lattice& lattice = state.lattice();
  if ((count > 0) == (density > 0)) {
    throw v.error("count", "'" + v.path() + "' needs exactly one of count > 0 or density > 0");
  }
  if (count == 0) {
    // The original code's rule: each site of the region becomes a one-site cell with
    // probability density/A (A the kind's target area), giving ≈ density·|region|/A cells.
    const double target_area = state.cells().kinds()[kind].target_area;
    const double p = density / std::max(1.0, target_area);
    for (int y = region.y0; y < region.y1; ++y) {
      for (int x = region.x0; x < region.x1; ++x) {
        const SiteIndex site = lattice.index(x, y);
        if (random.uniform() < p && state.cell_at(site) == kMediumCell) {
          place_cell(state, nearest_medium_sites(state, x, y, seed_area), kind);
        }
      }
    }
    return;
  }
  const auto width = static_cast<std::uint32_t>(region.x1 - region.x0);
  const auto height = static_cast<std::uint32_t>(region.y1 - region.y0);
  const Neighbourhood moore = Neighbourhood::of_order(2);
  // Seeds of seed_area sites that never touch: more than region / seed_area cannot fit.
  const std::int64_t region_sites = static_cast<std::int64_t>(width) * height;
  if (count * seed_area > region_sites) {
    throw v.error("count", "'" + v.path() + ".count' = " + std::to_string(count) + " seeds of " +
                               std::to_string(seed_area) + " sites cannot fit in its region of " +
                               std::to_string(region_sites) + " sites");
  }
  // Random tries until `count` seeds are placed; a long run of misses means the region is
  // (nearly) full, so give up then rather than after 1000 × count tries (minutes for a few
  // thousand cells that cannot fit).
  constexpr std::int64_t kMissesBeforeGivingUp = 20000;
  std::int64_t placed = 0;
  for (std::int64_t misses = 0; placed < count;) {
    if (misses >= kMissesBeforeGivingUp) {
      throw v.error("count", "could place only " + std::to_string(placed) + " of " +
                                 std::to_string(count) + " seeds without overlap in '" + v.path() +
                                 "' (" + std::to_string(kMissesBeforeGivingUp) +
                                 " tries in a row found no room)");
    }
    const int x = region.x0 + static_cast<int>(random.below(width));
    const int y = region.y0 + static_cast<int>(random.below(height));
    const auto sites = nearest_medium_sites(state, x, y, seed_area);
    // Seeds never touch: all sites must be free and not adjacent to another cell.
    bool free = static_cast<int>(sites.size()) == seed_area;
    for (SiteIndex s : sites) {
      if (!free) break;
      for (const Offset& o : moore.offsets()) {
        const CellId n = lattice.at(s + lattice.padded_offset(o));
        if (n != kMediumCell && n != kOutsideLattice) free = false;
      }
    }
    if (!free) {
      ++misses;
      continue;
    }
    place_cell(state, sites, kind);
    ++placed;
    misses = 0;
  }
}

void apply_eden_disc(const ParamValues& v, CpmState& state, RandomStream& random,
                     const std::string&) {
  const KindId kind = kind_of(v, state);
  // Optional mixture (e.g. cell sorting): each cell is of `other_kind` with probability
  // other_fraction.
  KindId other = kind;
  const double other_fraction = v.real("other_fraction");
  if (const std::string name = v.text("other_kind"); !name.empty()) {
    other = state.cells().find_kind(name);
    if (other == state.cells().kind_count() || other == kMediumKind) {
      throw v.error("other_kind",
                    "unknown cell kind '" + name + "' in '" + v.path() + ".other_kind'");
    }
  }
  const auto [cx, cy] = centre_of(v, state);
  const std::int64_t count = v.integer("count");
  double radius = v.real("radius");
  if (radius <= 0) {
    // The disc that `count` cells of the kind's target area fill (model-spec §6).
    radius = std::sqrt(static_cast<double>(count) * state.cells().kinds()[kind].target_area /
                       std::numbers::pi);
  }
  std::vector<SiteIndex> disc;
  const Lattice& lattice = state.lattice();
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const double dx = x - cx, dy = y - cy;
      if (dx * dx + dy * dy <= radius * radius && lattice.at(x, y) == kMediumCell) {
        disc.push_back(lattice.index(x, y));
      }
    }
  }
  if (static_cast<std::int64_t>(disc.size()) < count) {
    throw v.error("count", "the disc has only " + std::to_string(disc.size()) + " free sites");
  }
  // Partial Fisher–Yates: `count` distinct random sites of the disc.
  for (std::int64_t i = 0; i < count; ++i) {
    const auto j = i + random.below(static_cast<std::uint32_t>(disc.size() - i));
    std::swap(disc[i], disc[j]);
    const bool is_other = other_fraction > 0 && random.uniform() < other_fraction;
    place_cell(state, {disc[i]}, is_other ? other : kind);
  }
  const std::int64_t rounds = v.integer("rounds");
  for (std::int64_t r = 0; r < rounds; ++r) eden_growth_round(state, cx, cy, radius, random);
}

void apply_image(const ParamValues& v, CpmState& state, RandomStream&,
                 const std::string& scenario_dir) {
  std::filesystem::path path = v.text("file");
  if (path.is_relative()) path = std::filesystem::path(scenario_dir) / path;
  int width = 0, height = 0;
  std::vector<CellId> ids;
  if (path.extension() == ".csv") {
    const CsvGrid grid = read_csv_grid(path, [](double id) {
      const bool valid =
          id >= 0 && id < 4294967295.0 && id == static_cast<double>(static_cast<CellId>(id));
      return valid ? std::string() : std::string("not a cell id");
    });
    width = grid.width;
    height = grid.height;
    for (double id : grid.values) ids.push_back(static_cast<CellId>(id));
  } else {
    try {
      // The header's size is checked against the lattice before any pixel is decoded.
      const std::vector<std::uint32_t> raw = read_png_ids(
          path, width, height, state.lattice().width(), state.lattice().height());  // lattice order
      ids.assign(raw.begin(), raw.end());
    } catch (const std::runtime_error& e) {
      throw v.error("file", e.what());
    }
  }
  const Lattice& lattice = state.lattice();
  if (width != lattice.width() || height != lattice.height()) {
    throw v.error("file", "'" + path.string() + "' is " + std::to_string(width) + "×" +
                              std::to_string(height) + ", the lattice is " +
                              std::to_string(lattice.width()) + "×" +
                              std::to_string(lattice.height()));
  }
  const KindId kind = kind_of(v, state);
  std::map<CellId, CellId> new_id;  // file id → cell (file ids need not be dense)
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const CellId file_id = ids[static_cast<std::size_t>(y) * width + x];
      if (file_id == 0) continue;
      auto [it, inserted] = new_id.try_emplace(file_id, 0);
      if (inserted) it->second = state.add_cell(kind);
      state.copy_site(lattice.index(x, y), it->second);
    }
  }
}

std::vector<InitialiserFactory> build_registry() {
  const ParamSpec area_spec{"area",
                            ParamType::kInteger,
                            "sites",
                            1.0,
                            std::nullopt,
                            "1",
                            "cell area at placement (1 = one-pixel seed)",
                            {}};
  std::vector<InitialiserFactory> r;
  r.push_back({{"disc",
                "one cell of `area` sites around `center` (ch. 4: 317 sites)",
                {kind_spec(), center_spec(), area_spec}},
               apply_disc});
  r.push_back({{"pair",
                "two cells `distance` sites apart along `angle_deg` (ch. 2: 14, ch. 3: 8)",
                {kind_spec(),
                 center_spec(),
                 area_spec,
                 {"distance",
                  ParamType::kReal,
                  "sites",
                  0.0,
                  std::nullopt,
                  "14",
                  "centre-to-centre distance",
                  {}},
                 {"angle_deg",
                  ParamType::kReal,
                  "degrees",
                  -360.0,
                  360.0,
                  "0",
                  "direction of the line through both cells, from +x",
                  {}}}},
               apply_pair});
  r.push_back({{"scatter",
                "cells scattered uniformly, by count or by density (ch. 2 network, ch. 3)",
                {kind_spec(),
                 {"count",
                  ParamType::kInteger,
                  "cells",
                  0.0,
                  std::nullopt,
                  "0",
                  "exact number of cells (non-touching seeds); 0 = use density",
                  {}},
                 {"density",
                  ParamType::kReal,
                  "1",
                  0.0,
                  1.0,
                  "0",
                  "area fraction at target area: each site is seeded with probability density/A",
                  {}},
                 {"seed_area",
                  ParamType::kInteger,
                  "sites",
                  1.0,
                  std::nullopt,
                  "1",
                  "sites per seed (1 = one-pixel cells)",
                  {}},
                 {"margin",
                  ParamType::kInteger,
                  "sites",
                  0.0,
                  std::nullopt,
                  "1",
                  "keep seeds this far from the lattice edge (when no region is given)",
                  {}},
                 {"region",
                  ParamType::kRealArray,
                  "sites",
                  0.0,
                  std::nullopt,
                  "[]",
                  "[x0, y0, x1, y1], half-open; empty = whole lattice minus margin",
                  {}}}},
               apply_scatter});
  r.push_back(
      {{"eden_disc",
        "`count` one-site cells in a disc, then `rounds` of Eden growth (ch. 6)",
        {kind_spec(),
         center_spec(),
         {"count", ParamType::kInteger, "cells", 1.0, std::nullopt, "", "number of cells", {}},
         {"radius",
          ParamType::kReal,
          "sites",
          0.0,
          std::nullopt,
          "0",
          "disc radius; 0 = the disc `count` cells of target area fill",
          {}},
         {"rounds", ParamType::kInteger, "1", 0.0, std::nullopt, "10", "Eden growth rounds", {}},
         {"other_kind",
          ParamType::kString,
          "",
          std::nullopt,
          std::nullopt,
          "\"\"",
          "optional second kind, for mixtures (cell sorting)",
          {}},
         {"other_fraction",
          ParamType::kReal,
          "1",
          0.0,
          1.0,
          "0",
          "probability that a cell is of other_kind",
          {}}}},
       apply_eden_disc});
  r.push_back({{"image",
                "cell ids from a PNG (grey or RGB value = id) or CSV file, all of `kind`",
                {kind_spec(),
                 {"file",
                  ParamType::kString,
                  "",
                  std::nullopt,
                  std::nullopt,
                  "",
                  "path, relative to the scenario file",
                  {}}}},
               apply_image});
  return r;
}

}  // namespace

std::vector<SiteIndex> nearest_medium_sites(const CpmState& state, double cx, double cy, int area) {
  const Lattice& lattice = state.lattice();
  const int reach = static_cast<int>(std::ceil(std::sqrt(area / std::numbers::pi) * 2 + 2));
  struct Candidate {
    double d2, angle;
    SiteIndex site;
  };
  std::vector<Candidate> candidates;
  const int x0 = static_cast<int>(std::floor(cx)), y0 = static_cast<int>(std::floor(cy));
  for (int y = y0 - reach; y <= y0 + reach + 1; ++y) {
    for (int x = x0 - reach; x <= x0 + reach + 1; ++x) {
      if (x < 0 || y < 0 || x >= lattice.width() || y >= lattice.height()) continue;
      if (lattice.at(x, y) != kMediumCell) continue;
      const double dx = x - cx, dy = y - cy;
      candidates.push_back({dx * dx + dy * dy, std::atan2(dy, dx), lattice.index(x, y)});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    if (a.d2 != b.d2) return a.d2 < b.d2;
    return a.angle < b.angle;
  });
  std::vector<SiteIndex> sites;
  for (std::size_t i = 0; i < candidates.size() && static_cast<int>(i) < area; ++i) {
    sites.push_back(candidates[i].site);
  }
  return sites;
}

int eden_growth_round(CpmState& state, double cx, double cy, double radius, RandomStream& random) {
  const Lattice& lattice = state.lattice();
  const auto von_neumann = Neighbourhood::of_order(1).offsets();
  std::vector<std::pair<SiteIndex, CellId>> growth;
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const double dx = x - cx, dy = y - cy;
      if (dx * dx + dy * dy > radius * radius) continue;
      const SiteIndex site = lattice.index(x, y);
      if (lattice.at(site) != kMediumCell) continue;
      CellId candidates[4];
      int n = 0;
      for (const Offset& o : von_neumann) {
        const CellId c = lattice.at(site + lattice.padded_offset(o));
        if (c != kMediumCell && c != kOutsideLattice) candidates[n++] = c;
      }
      if (n > 0) growth.emplace_back(site, candidates[random.below(static_cast<std::uint32_t>(n))]);
    }
  }
  for (const auto& [site, cell] : growth) state.copy_site(site, cell);
  return static_cast<int>(growth.size());
}

const std::vector<InitialiserFactory>& initialiser_registry() {
  static const std::vector<InitialiserFactory> registry = build_registry();
  return registry;
}

const InitialiserFactory* find_initialiser(const std::string& type) {
  for (const InitialiserFactory& f : initialiser_registry()) {
    if (f.spec.type == type) return &f;
  }
  return nullptr;
}

}  // namespace cellmatrix
