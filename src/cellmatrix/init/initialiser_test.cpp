#include "cellmatrix/init/initialiser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/io/png_writer.hpp"

namespace cellmatrix {
namespace {

CpmState empty_state(int width = 60, int height = 50) {
  return CpmState(Lattice(width, height, Boundary::kWall, Boundary::kWall, 10),
                  CellRegistry({{"medium", 0}, {"cell", 50}}, 0, 0), Neighbourhood::of_order(2));
}

void apply(const std::string& type, const std::string& body, CpmState& state,
           std::uint64_t seed = 1, const std::string& dir = ".") {
  const InitialiserFactory* f = find_initialiser(type);
  ASSERT_NE(f, nullptr);
  RandomStream random(seed, 2, 0);
  f->apply(validate_object(toml::parse(body), f->spec, "t.toml", "init.0"), state, random, dir);
}

TEST(Initialisers, DiscHasExactAreaAndCentre) {
  CpmState state = empty_state();
  apply("disc", "kind = \"cell\"\narea = 317\ncenter = [30, 25]", state);
  ASSERT_EQ(state.cells().cell_count(), 2u);
  EXPECT_EQ(state.cells().area(1), 317);
  const CellShape s = state.cells().shape(1);
  EXPECT_NEAR(s.centroid_x, 30.0, 0.05);
  EXPECT_NEAR(s.centroid_y, 25.0, 0.05);
  EXPECT_LT(s.eccentricity, 0.2);
}

TEST(Initialisers, PairIsTheGivenDistanceApart) {
  CpmState state = empty_state();
  apply("pair", "kind = \"cell\"\ndistance = 14\nangle_deg = 90\narea = 1", state);
  ASSERT_EQ(state.cells().cell_count(), 3u);
  const CellShape a = state.cells().shape(1), b = state.cells().shape(2);
  EXPECT_NEAR(std::hypot(a.centroid_x - b.centroid_x, a.centroid_y - b.centroid_y), 14.0, 1.0);
  EXPECT_NEAR(a.centroid_x, b.centroid_x, 1.0);
}

TEST(Initialisers, ScatterByCountPlacesNonTouchingSeeds) {
  CpmState state = empty_state();
  apply("scatter", "kind = \"cell\"\ncount = 30\nseed_area = 5", state);
  EXPECT_EQ(state.cells().cell_count(), 31u);
  for (CellId c = 1; c <= 30; ++c) EXPECT_EQ(state.cells().area(c), 5);
}

TEST(Initialisers, ScatterByDensityFollowsTheOriginalRule) {
  CpmState state = empty_state(200, 200);
  apply("scatter", "kind = \"cell\"\ndensity = 0.25\nmargin = 1", state);
  // Expected 198² · 0.25/50 = 196 cells; sd ≈ 14, 5-sigma band ±70.
  EXPECT_NEAR(static_cast<double>(state.cells().cell_count() - 1), 196.0, 70.0);
  for (int x = 0; x < 200; ++x) EXPECT_EQ(state.lattice().at(x, 0), kMediumCell);  // margin
}

TEST(Initialisers, EdenDiscFillsTheDisc) {
  CpmState state = empty_state(120, 120);
  apply("eden_disc", "kind = \"cell\"\ncount = 100\nrounds = 10", state);
  EXPECT_EQ(state.cells().cell_count(), 101u);
  std::int64_t covered = 0;
  for (CellId c = 1; c <= 100; ++c) covered += state.cells().area(c);
  const double disc_area = 100 * 50.0;  // radius chosen so that 100 cells of 50 sites fill it
  EXPECT_GT(covered, 0.9 * disc_area);
  EXPECT_LT(covered, 1.05 * disc_area);
}

TEST(Initialisers, ImageFromCsvAndPng) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "init_image";
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "ids.csv");
    csv << "0,0,7\n0,3,3\n0,0,0\n";  // top row first
  }
  CpmState state = empty_state(3, 3);
  apply("image", "kind = \"cell\"\nfile = \"ids.csv\"", state, 1, dir.string());
  EXPECT_EQ(state.cells().cell_count(), 3u);
  EXPECT_NE(state.lattice().at(2, 2), kMediumCell);  // top-right
  EXPECT_EQ(state.lattice().at(1, 1), state.lattice().at(2, 1));
  std::vector<CellId> ids = {0, 5, 5, 0, 0, 9, 0, 0, 0};  // lattice order, y = 0 first
  write_png_atomically(dir / "ids.png", encode_ids_rgb(3, 3, ids));
  CpmState from_png = empty_state(3, 3);
  apply("image", "kind = \"cell\"\nfile = \"ids.png\"", from_png, 1, dir.string());
  EXPECT_EQ(from_png.cells().cell_count(), 3u);
  EXPECT_EQ(from_png.lattice().at(1, 0), from_png.lattice().at(2, 0));
  EXPECT_NE(from_png.lattice().at(2, 1), kMediumCell);
  CpmState wrong = empty_state(4, 3);
  EXPECT_THROW(apply("image", "kind = \"cell\"\nfile = \"ids.png\"", wrong, 1, dir.string()),
               InputError);
}

}  // namespace
}  // namespace cellmatrix
