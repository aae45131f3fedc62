// The report plots: tick values, what is drawn for lines, bands, error bars and gaps, and
// escaping.
#include "cellmatrix/io/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace cellmatrix {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

TEST(NiceTicks, RoundStepsCoverTheRange) {
  EXPECT_EQ(nice_ticks(0.0, 10.0), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(0.13, 0.87), (std::vector<double>{0.0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  const std::vector<double> big = nice_ticks(1000.0, 101000.0);
  EXPECT_EQ(big.front(), 0.0);
  EXPECT_EQ(big.back(), 120000.0);
  EXPECT_EQ(big[1], 20000.0);
  // A constant series still gets an axis around its value.
  const std::vector<double> flat = nice_ticks(5.0, 5.0);
  EXPECT_LE(flat.front(), 4.5);
  EXPECT_GE(flat.back(), 5.5);
}

TEST(SvgPlot, ALineWithABandAndAGapAtNan) {
  PlotSeries s{
      "area", {0, 1, 2, 3, 4}, {1, 2, std::nan(""), 4, 5}, {0.1, 0.1, 0.1, 0.1, 0.1}, false};
  const std::string svg = svg_plot({"Area <µm²>", "MCS", "area", false, 420, 260}, {s});
  EXPECT_EQ(svg.rfind("<svg ", 0), 0u);
  EXPECT_EQ(count(svg, "<polyline"), 2u);  // broken at the NaN
  EXPECT_EQ(count(svg, "<polygon"), 2u);   // the ±SD band, likewise
  EXPECT_NE(svg.find("Area &lt;µm²&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("http"), std::string::npos);  // nothing to fetch
}

TEST(SvgPlot, PointsWithErrorBarsOnALogAxisAndALegend) {
  PlotSeries a{"M1", {1000, 50000, 100000}, {3e3, 6e3, 6.5e3}, {400, 300, 300}, true};
  PlotSeries b{"M2", {1000, 50000, 100000}, {2e3, 5e3, 5.5e3}, {}, true};
  const std::string svg = svg_plot({"area", "E (Pa)", "µm²", true, 420, 260}, {a, b});
  EXPECT_EQ(count(svg, "<circle"), 6u);
  EXPECT_NE(svg.find(">M1</text>"), std::string::npos);
  EXPECT_NE(svg.find(">M2</text>"), std::string::npos);
  EXPECT_NE(svg.find(">1e+04</text>"), std::string::npos);  // a decade tick
}

// An expected range: a shaded rect from its from_x to the right edge, labelled; the y axis
// grows to hold it even when the data stay below it.
TEST(SvgPlot, AnExpectedRangeIsABandTheAxisCovers) {
  PlotSeries s{"area", {0, 100, 200, 300}, {10, 20, 30, 40}, {}, false};
  PlotSpec spec{"area", "MCS", "µm²", false, 420, 260};
  spec.bands.push_back({90, 110, 100, "thesis: 90–110 µm² (fig. X)"});
  const std::string svg = svg_plot(spec, {s});
  EXPECT_EQ(count(svg, "<rect class=\"expected\""), 1u);
  EXPECT_NE(svg.find("thesis: 90–110 µm² (fig. X)"), std::string::npos);
  EXPECT_NE(svg.find(">100</text>"), std::string::npos);  // a tick at or above the band's top
  // The band starts at x = 100 of 0..300: a third of the way along the frame (62 to 396 px).
  const std::size_t at = svg.find("<rect class=\"expected\" x=\"");
  ASSERT_NE(at, std::string::npos);
  const double x = std::stod(svg.substr(at + 26));
  EXPECT_NEAR(x, 62 + (420 - 62 - 24) / 3.0, 0.2);
  // A band that starts after the data is left out, with its label.
  spec.bands = {{90, 110, 500, "late"}};
  const std::string late = svg_plot(spec, {s});
  EXPECT_EQ(count(late, "<rect class=\"expected\""), 0u);
  EXPECT_EQ(late.find("late"), std::string::npos);
}

TEST(SvgPlot, NoFinitePointSaysSo) {
  PlotSeries s{"x", {0, 1}, {std::nan(""), std::numeric_limits<double>::infinity()}, {}};
  const std::string svg = svg_plot({"empty", "MCS", "y", false, 420, 260}, {s});
  EXPECT_NE(svg.find("empty: no data"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline"), 0u);
}

}  // namespace
}  // namespace cellmatrix
