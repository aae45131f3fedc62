// `cellmatrix report` end to end, looked at as a person would: the page is rendered by a real
// browser (Debian's chromium, headless), which must decode every image, and its screenshot
// must show content; the page must need no network.
#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cellmatrix::cli_harness;  // NOLINT(google-build-using-namespace)

const fs::path kCellSorting = fs::path(CELLMATRIX_SOURCE_DIR) / "scenarios/cpm/cell_sorting.toml";
const std::string kChromium = "/usr/bin/chromium";

std::vector<std::string> small_run(const fs::path& out, const fs::path& scenario = kCellSorting) {
  return {"run",
          scenario.string(),
          "--quiet",
          "--mcs",
          "30",
          "--out",
          out.string(),
          "--set",
          "lattice.width=50",
          "--set",
          "lattice.height=50",
          "--set",
          "init.0.count=15",
          "--set",
          "output.frame_every=10",
          "--set",
          "output.cells_every=5",
          "--set",
          "output.metrics_every=5",
          "--set",
          R"(output.metrics=["compactness","contacts_per_cell"])"};
}

void run_ok(const std::vector<std::string>& args, const fs::path& dir) {
  const Result r = run_cli(args, dir);
  ASSERT_EQ(r.status, 0) << describe(args, r);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Chromium's DOM of the page after its load event (the page's own check of its images runs
// then and writes body[data-images]).
std::string rendered_dom(const fs::path& page, const fs::path& dir) {
  const Result r = run_program(
      {kChromium, "--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=5000",
       "--dump-dom", "file://" + fs::absolute(page).string()},
      dir, {"HOME=" + dir.string()});
  EXPECT_EQ(r.status, 0) << r.err;
  return r.out;
}

struct Png {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  bool has(int x, int y, unsigned char r, unsigned char g, unsigned char b) const {
    const std::size_t at = 3 * (static_cast<std::size_t>(y) * width + x);
    return rgb[at] == r && rgb[at + 1] == g && rgb[at + 2] == b;
  }
};

Png read_png(const fs::path& path) {
  Png png;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    ADD_FAILURE() << "cannot read " << path;
    return png;
  }
  image.format = PNG_FORMAT_RGB;
  png.rgb.resize(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, png.rgb.data(), 0, nullptr));
  png.width = static_cast<int>(image.width);
  png.height = static_cast<int>(image.height);
  return png;
}

struct Screenshot {
  int width = 0, height = 0;
  double inked = 0.0;       // fraction of pixels that are not (near) white
  std::size_t colours = 0;  // distinct colours (quantised to 4 bits per channel)
};

Screenshot screenshot(const fs::path& page, const fs::path& dir) {
  const fs::path png = dir / "screenshot.png";
  const Result r =
      run_program({kChromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                   "--window-size=1360,1800", "--virtual-time-budget=5000",
                   "--screenshot=" + png.string(), "file://" + fs::absolute(page).string()},
                  dir, {"HOME=" + dir.string()});
  EXPECT_EQ(r.status, 0) << r.err;
  const Png image = read_png(png);
  const std::vector<unsigned char>& pixels = image.rgb;
  Screenshot s;
  s.width = image.width;
  s.height = image.height;
  if (pixels.empty()) return s;
  std::set<int> colours;
  std::size_t inked = 0;
  for (std::size_t i = 0; i + 2 < pixels.size(); i += 3) {
    const int r8 = pixels[i], g8 = pixels[i + 1], b8 = pixels[i + 2];
    inked += (r8 < 235 || g8 < 235 || b8 < 235) ? 1 : 0;
    colours.insert(((r8 >> 4) << 8) | ((g8 >> 4) << 4) | (b8 >> 4));
  }
  s.inked = static_cast<double>(inked) / static_cast<double>(pixels.size() / 3);
  s.colours = colours.size();
  return s;
}

TEST(Report, ARunsPageOpensInABrowserWithEveryImageAndNoNetwork) {
  const fs::path dir = test_dir();
  run_ok(small_run(dir / "run"), dir);
  run_ok({"movie", (dir / "run").string()}, dir);
  const Result r = run_cli({"report", (dir / "run").string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path page = dir / "run" / "report.html";
  const std::string html = read_file(page);
  // Self-contained: nothing to fetch (frames and movie are data URIs, plots inline SVG).
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  EXPECT_EQ(count(html, "src=\""), count(html, "src=\"data:"));
  EXPECT_EQ(count(html, "<img class=\"frame\""), 3u);  // MCS 0, 10 (middle) and 30
  EXPECT_EQ(count(html, "<video"), 1u);
  // Cells: count, area, perimeter, length, eccentricity, speed; metrics: its two measures.
  EXPECT_EQ(count(html, "<svg "), 8u);
  EXPECT_NE(html.find("<td>cpm</td><td>temperature</td>"), std::string::npos);
  EXPECT_NE(html.find("cellular temperature"), std::string::npos);  // the spec's documentation
  EXPECT_NE(html.find("<th>git_hash</th>"), std::string::npos);     // provenance
  EXPECT_NE(html.find(">cpm_sweep</td>"), std::string::npos);       // phase times

  EXPECT_NE(rendered_dom(page, dir).find("data-images=\"ok:3\""), std::string::npos);
  const Screenshot shot = screenshot(page, dir);
  EXPECT_EQ(shot.width, 1360);
  // Frames and plots ink a good part of the first screen in many colours: the default
  // scenario's report inks 11 % of it in 70 colours; a page of a heading and a line of text
  // inks 0.06 % in 16 (greys of the anti-aliased text), and a blank page none.
  EXPECT_GT(shot.inked, 0.05) << shot.inked;
  EXPECT_GT(shot.colours, 40u) << shot.colours;
}

// A scenario's [[expected]] ranges appear as shaded bands on the plots of their measures,
// labelled with their source, and only there.
TEST(Report, ExpectedRangesAreDrawnOnTheirMeasuresPlots) {
  const fs::path dir = test_dir();
  const fs::path scenario = dir / "with_expected.toml";
  write_file(scenario, read_file(kCellSorting) +
                           "\n[[expected]]\nmeasure = \"cells.area\"\nlow = 150.0\nhigh = 250.0\n"
                           "from_mcs = 10\nsource = \"made-up source A\"\n"
                           "[[expected]]\nmeasure = \"metrics.contacts_per_cell\"\nlow = 2.0\n"
                           "high = 4.0\nsource = \"made-up source B\"\n");
  run_ok(small_run(dir / "run", scenario), dir);
  const Result r = run_cli({"report", (dir / "run").string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_file(dir / "run" / "report.html");
  EXPECT_EQ(count(html, "<rect class=\"expected\""), 2u);
  EXPECT_NE(html.find("shaded, thesis: 150–250 from MCS 10: made-up source A"), std::string::npos);
  EXPECT_NE(html.find("shaded, thesis: 2–4: made-up source B"), std::string::npos);
  // Each in its own figure: the area band and its source between the area plot's title and
  // the next plot.
  const std::size_t area = html.find("<title>cell area (mean ± SD over the cells)</title>");
  ASSERT_NE(area, std::string::npos);
  const std::size_t next = html.find("<svg ", area);
  EXPECT_LT(html.find("<rect class=\"expected\"", area), next);
  EXPECT_LT(html.find("made-up source A", area), next);
}

TEST(Report, ASweepsPagePlotsEachMeasureAgainstTheVariedKeyWithN) {
  const fs::path dir = test_dir();
  run_ok({"sweep", kCellSorting.string(), "--vary", "cpm.temperature=2,8", "--replicates", "2",
          "--mcs", "10", "--jobs", "1", "--quiet", "--out", (dir / "sweep").string(), "--set",
          "lattice.width=40", "--set", "lattice.height=40", "--set", "init.0.count=12"},
         dir);
  const Result r = run_cli({"report", (dir / "sweep").string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_file(dir / "sweep" / "report.html");
  EXPECT_GT(count(html, "<svg "), 5u);
  EXPECT_NE(html.find("2: n=2, 8: n=2"), std::string::npos);
  EXPECT_NE(html.find("<title>mean_area_px</title>"), std::string::npos);
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_NE(rendered_dom(dir / "sweep" / "report.html", dir).find("data-images=\"ok:0\""),
            std::string::npos);
}

// Frames carry a legend strip below the lattice: text (near-black anti-aliased pixels), the
// kind's swatch in its colour (kind 1: 204, 85, 85) and, with a background, the colour bar;
// `output.legend = false` leaves the bare lattice.
TEST(FrameLegend, FramesExplainThemselvesBelowTheLattice) {
  const fs::path dir = test_dir();
  const fs::path network = fs::path(CELLMATRIX_SOURCE_DIR) / "scenarios/ch2/network.toml";
  const std::vector<std::string> run = {"run",
                                        network.string(),
                                        "--quiet",
                                        "--mcs",
                                        "5",
                                        "--set",
                                        "lattice.width=60",
                                        "--set",
                                        "lattice.height=60",
                                        "--set",
                                        "output.frame_every=5",
                                        "--set",
                                        "output.frame_background=hydrostatic_stress"};
  std::vector<std::string> with = run, without = run;
  with.insert(with.end(), {"--out", (dir / "with").string()});
  without.insert(without.end(),
                 {"--out", (dir / "without").string(), "--set", "output.legend=false"});
  run_ok(with, dir);
  run_ok(without, dir);
  const Png bare = read_png(dir / "without" / "frames" / "mcs_000005.png");
  const Png framed = read_png(dir / "with" / "frames" / "mcs_000005.png");
  EXPECT_EQ(bare.width, 60 * 3);
  EXPECT_EQ(bare.height, 60 * 3);
  ASSERT_EQ(framed.width, bare.width);
  ASSERT_GT(framed.height, bare.height + 20);  // two or three lines of text
  // The lattice part is the same picture but for the MCS label at the top left, which the
  // legend takes over (the bare frame keeps it): every differing pixel lies in that box.
  int differing = 0;
  for (int y = 0; y < bare.height; ++y) {
    for (int x = 0; x < bare.width; ++x) {
      const std::size_t at = 3 * (static_cast<std::size_t>(y) * bare.width + x);
      if (std::equal(bare.rgb.begin() + at, bare.rgb.begin() + at + 3, framed.rgb.begin() + at)) {
        continue;
      }
      ++differing;
      EXPECT_TRUE(x < 60 && y < 16) << "pixel (" << x << ", " << y << ") differs";
    }
  }
  EXPECT_GT(differing, 20) << "the bare frame's MCS label should be missing from the framed one";
  int dark = 0, swatch = 0, bar_blue = 0;
  for (int y = bare.height; y < framed.height; ++y) {
    for (int x = 0; x < framed.width; ++x) {
      const std::size_t at = 3 * (static_cast<std::size_t>(y) * framed.width + x);
      const int r = framed.rgb[at], g = framed.rgb[at + 1], b = framed.rgb[at + 2];
      dark += (r < 80 && g < 80 && b < 80) ? 1 : 0;
      swatch += framed.has(x, y, 204, 85, 85) ? 1 : 0;
      bar_blue += (b > 150 && r < 120) ? 1 : 0;
    }
  }
  EXPECT_GT(dark, 100) << "no legend text";
  EXPECT_GT(swatch, 10) << "no kind swatch";
  EXPECT_GT(bar_blue, 10) << "no colour bar";
}

TEST(Report, AFolderThatIsNeitherIsBadInput) {
  const fs::path dir = test_dir();
  const Result r = run_cli({"report", dir.string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("neither a run folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "report.html"));
}

}  // namespace
