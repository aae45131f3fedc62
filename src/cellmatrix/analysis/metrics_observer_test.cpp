// metrics.csv: header, values of hand-made configurations, time_s, H_cum from the sweep totals,
// bad measure lists, and that observing changes nothing.
#include "cellmatrix/analysis/metrics_observer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace cellmatrix {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot read " << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A 30 × 20 walled lattice; cells are filled rectangles, so every measure is known by hand.
struct MetricsFixture : ::testing::Test {
  MetricsFixture()
      : state(Lattice(30, 20, Boundary::kWall, Boundary::kWall, 2),
              CellRegistry({{"medium", 0.0}, {"cell", 50.0}}, 0, 0), Neighbourhood::of_order(2)),
        dir(fs::path(::testing::TempDir()) /
            ("cellmatrix_metrics_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~MetricsFixture() override { fs::remove_all(dir); }

  // A new cell on [x0, x1) × [y0, y1).
  void add_rectangle(int x0, int x1, int y0, int y1) {
    const CellId cell = state.add_cell(1);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) state.copy_site(state.lattice().index(x, y), cell);
  }

  void observe(MetricsObserver& observer, std::int64_t mcs) {
    observer.observe({state, hamiltonian, mcs});
  }

  CpmState state;
  Hamiltonian hamiltonian;
  fs::path dir;
};

TEST_F(MetricsFixture, HeaderAndValuesOfTwoTouchingRectangles) {
  // Two 5 × 4 cells side by side: one 10 × 4 rectangle of tissue, one contact.
  add_rectangle(5, 10, 3, 7);
  add_rectangle(10, 15, 3, 7);
  MetricsObserver observer(
      dir / "metrics.csv",
      {{"cell_count", "tissue_area", "compactness", "contact_pairs", "contacts_per_cell"}, 2.5});
  observe(observer, 0);
  observe(observer, 4);
  EXPECT_TRUE(fs::exists(dir / "metrics.csv.partial"));
  EXPECT_FALSE(fs::exists(dir / "metrics.csv"));
  observer.finish();
  EXPECT_EQ(read_text(dir / "metrics.csv"),
            "mcs,time_s,cell_count,tissue_area,compactness,contact_pairs,contacts_per_cell\n"
            "0,0,2,40,1,1,1\n"
            "4,10,2,40,1,1,1\n");
}

// A horizontal and a vertical 8 × 2 bar far apart: globally their orientations cancel
// (S = 0), within r = 3 sites each cell sees only itself (S(3) = 1).
TEST_F(MetricsFixture, OrderParameterUsesTheConfiguredRadius) {
  add_rectangle(2, 10, 2, 4);
  add_rectangle(20, 22, 8, 16);
  const auto last_value = [&](double radius) {
    MetricsSettings settings{{"order_parameter"}, 0.0};
    settings.order_radius = radius;
    MetricsObserver observer(dir / "metrics.csv", settings);
    observe(observer, 0);
    observer.finish();
    const std::string text = read_text(dir / "metrics.csv");
    return std::stod(text.substr(text.rfind(',') + 1));
  };
  EXPECT_NEAR(last_value(0.0), 0.0, 1e-12);
  EXPECT_NEAR(last_value(3.0), 1.0, 1e-12);
}

TEST_F(MetricsFixture, TimeIsEmptyWithoutATimeScaleAndUndefinedMeasuresAreNan) {
  MetricsObserver observer(dir / "metrics.csv", {{"cell_count", "compactness"}, 0.0});
  observe(observer, 7);
  observer.finish();
  EXPECT_EQ(read_text(dir / "metrics.csv"), "mcs,time_s,cell_count,compactness\n7,,0,nan\n");
}

TEST_F(MetricsFixture, CumulativeEnergyIsTheLedgerSinceTheFirstRow) {
  SweepStatistics totals;
  totals.accepted_delta_energy = 5.0;
  MetricsObserver observer(dir / "metrics.csv", {{"H_cum", "cell_count"}, 0.0}, nullptr, &totals);
  observe(observer, 0);
  totals.accepted_delta_energy = 3.5;
  observe(observer, 10);
  totals.accepted_delta_energy = -2.0;
  observe(observer, 20);
  observer.finish();
  EXPECT_EQ(read_text(dir / "metrics.csv"),
            "mcs,time_s,H_cum,cell_count\n0,,0,0\n10,,-1.5,0\n20,,-7,0\n");
}

TEST_F(MetricsFixture, BadMeasureListsAreRefusedBeforeAFileExists) {
  EXPECT_THROW(MetricsObserver(dir / "a.csv", {{"compactnes"}, 0.0}), std::invalid_argument);
  EXPECT_THROW(MetricsObserver(dir / "b.csv", {{"cell_count", "cell_count"}, 0.0}),
               std::invalid_argument);
  // H_cum is the sampler's ledger: without the sweep totals there is nothing to record.
  EXPECT_THROW(MetricsObserver(dir / "c.csv", {{"H_cum"}, 0.0}), std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST_F(MetricsFixture, ObservingChangesNothing) {
  add_rectangle(2, 8, 2, 9);
  add_rectangle(8, 12, 2, 5);
  const std::vector<CellId> before = state.lattice().snapshot();
  const std::uint64_t version = state.version();
  const SweepStatistics totals;
  MetricsObserver observer(dir / "metrics.csv", {default_metrics(false), 1.0}, nullptr, &totals);
  observe(observer, 0);
  observer.finish();
  EXPECT_EQ(state.version(), version);
  EXPECT_EQ(state.lattice().snapshot(), before);
}

TEST(MetricNames, EveryScalarMeasureThenCumulativeEnergy) {
  const std::vector<std::string> names = metric_names();
  ASSERT_EQ(names.size(), morphometry::scalar_measures().size() + 1);
  for (const morphometry::ScalarMeasure& m : morphometry::scalar_measures()) {
    EXPECT_NE(std::find(names.begin(), names.end(), m.name), names.end()) << m.name;
  }
  EXPECT_EQ(names.back(), kCumulativeEnergyMetric);
}

TEST(MetricNames, DefaultsLeaveOutTheAdhesionSizeWithoutFocalAdhesions) {
  const std::vector<std::string> without = default_metrics(false);
  const std::vector<std::string> with = default_metrics(true);
  EXPECT_EQ(with, metric_names());
  EXPECT_EQ(std::count(without.begin(), without.end(), "mean_adhesion_size"), 0);
  EXPECT_EQ(without.size() + 1, with.size());
}

}  // namespace
}  // namespace cellmatrix
