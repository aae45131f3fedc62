// Observers of chemical fields: the field map under the cells of frames and fields/*.vti.
#include "cellmatrix/analysis/observers.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cellmatrix/io/base64.hpp"
#include "cellmatrix/io/png_writer.hpp"

namespace cellmatrix {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 40;
constexpr int kHeight = 30;
constexpr int kPixelsPerSite = 3;

// A 40 × 30 lattice with one cell of kind 1 on the rectangle [10, 20) × [2, 8) and a field
// c(x, y) = x·(1 + 0.01·(29 − y)), so that the expected colour of a site is known by hand: 0 on
// the left edge, largest at the bottom right (clear of the MCS label and the colour bar, which
// sit at the top).
struct FieldFixture : ::testing::Test {
  FieldFixture()
      : state(Lattice(kWidth, kHeight, Boundary::kWall, Boundary::kWall, 2),
              CellRegistry({{"medium", 0.0}, {"epithelial", 50.0}}, 0, 0),
              Neighbourhood::of_order(1)),
        field(fields.add<double>("inhibitor", LatticeGeometry(state.lattice()), 0.0)),
        dir(fs::path(::testing::TempDir()) /
            ("cellmatrix_observers_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    const CellId cell = state.add_cell(1);
    for (int y = 2; y < 8; ++y)
      for (int x = 10; x < 20; ++x) state.copy_site(state.lattice().index(x, y), cell);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) field.at(x, y) = value(x, y);
    fs::remove_all(dir);
  }
  ~FieldFixture() override { fs::remove_all(dir); }

  static double value(int x, int y) { return x * (1 + 0.01 * (kHeight - 1 - y)); }
  static double largest() { return value(kWidth - 1, 0); }

  // Renders MCS `mcs` with the given map and returns the frame's pixels, y up (see
  // site_pixel).
  std::vector<std::uint32_t> frame(FieldMap map, std::int64_t mcs = 3) {
    map.field = &field;
    FrameStyle style;
    style.pixels_per_site = kPixelsPerSite;
    style.draw_scale_bar = false;
    FrameObserver observer(dir / "frames", style, 2.0, {}, map);
    const Hamiltonian hamiltonian;
    observer.observe({state, hamiltonian, mcs});
    int w = 0, h = 0;
    std::vector<std::uint32_t> pixels =
        read_png_ids(dir / "frames" / mcs_file_name(mcs, "png"), w, h);
    EXPECT_EQ(w, kWidth * kPixelsPerSite);
    EXPECT_EQ(h, kHeight * kPixelsPerSite);
    return pixels;
  }

  // Renders MCS 3 with `field` as the frame's Young's-modulus background.
  std::vector<std::uint32_t> modulus_frame() {
    StrainOverlay overlay;
    overlay.background = FrameBackground::kYoungsModulus;
    overlay.background_scalar = &field;
    FrameStyle style;
    style.pixels_per_site = kPixelsPerSite;
    style.draw_scale_bar = false;
    FrameObserver observer(dir / "frames", style, 2.0, overlay);
    observer.observe({state, Hamiltonian{}, 3});
    int w = 0, h = 0;
    return read_png_ids(dir / "frames" / mcs_file_name(3, "png"), w, h);
  }

  // The centre pixel of site (x, y). read_png_ids returns rows bottom first, as the lattice.
  static Rgb site_pixel(const std::vector<std::uint32_t>& pixels, int x, int y) {
    const int px = kPixelsPerSite * x + 1, py = kPixelsPerSite * y + 1;
    const std::uint32_t v = pixels[static_cast<std::size_t>(px + py * kWidth * kPixelsPerSite)];
    return {static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 8),
            static_cast<std::uint8_t>(v)};
  }

  static Rgb blend(Rgb under, Rgb over, double opacity) {
    auto channel = [&](int u, int o) {
      return static_cast<std::uint8_t>(std::lround(u + (o - u) * opacity));
    };
    return {channel(under.r, over.r), channel(under.g, over.g), channel(under.b, over.b)};
  }

  CpmState state;
  FieldRegistry fields;
  SiteField<double>& field;
  fs::path dir;
};

TEST_F(FieldFixture, GreyMapAutoScale) {
  const std::vector<std::uint32_t> pixels = frame({nullptr, FieldColourMap::kGrey, 0.0});
  const FieldColourMap grey = FieldColourMap::kGrey;
  // Medium: white at c = 0, black at the frame's maximum, grey in between.
  EXPECT_EQ(site_pixel(pixels, 0, 0), (Rgb{255, 255, 255}));
  EXPECT_EQ(site_pixel(pixels, 39, 0), (Rgb{0, 0, 0}));
  EXPECT_EQ(site_pixel(pixels, 30, 5), field_colour(value(30, 5) / largest(), grey));
  const Rgb mid = site_pixel(pixels, 20, 10);
  EXPECT_EQ(mid.r, mid.g);
  EXPECT_NEAR(mid.r, 255.0 * (1 - value(20, 10) / largest()), 0.51);
  // Inside the cell (site (14, 4) touches no other cell): the cell colour over the field.
  const double opacity = FrameStyle{}.cell_opacity;
  EXPECT_EQ(site_pixel(pixels, 14, 4),
            blend(field_colour(value(14, 4) / largest(), grey), cell_colour(1, 1), opacity));
  // The field shows through the cell: two cell sites at different c differ.
  EXPECT_NE(site_pixel(pixels, 11, 4), site_pixel(pixels, 18, 4));
}

TEST_F(FieldFixture, ColourMapAutoScale) {
  const std::vector<std::uint32_t> pixels = frame({nullptr, FieldColourMap::kColour, 0.0});
  EXPECT_EQ(site_pixel(pixels, 0, 0), (Rgb{68, 1, 84}));
  EXPECT_EQ(site_pixel(pixels, 39, 0), (Rgb{253, 231, 37}));
  EXPECT_EQ(site_pixel(pixels, 25, 20),
            field_colour(value(25, 20) / largest(), FieldColourMap::kColour));
}

TEST_F(FieldFixture, FixedScaleAndSaturation) {
  const FieldColourMap grey = FieldColourMap::kGrey;
  // Scale 2·max: the largest value is mid-grey.
  std::vector<std::uint32_t> pixels = frame({nullptr, grey, 2 * largest()});
  EXPECT_EQ(site_pixel(pixels, 39, 0), (Rgb{128, 128, 128}));
  EXPECT_EQ(site_pixel(pixels, 0, 0), (Rgb{255, 255, 255}));
  EXPECT_EQ(site_pixel(pixels, 30, 5), field_colour(value(30, 5) / (2 * largest()), grey));
  // Scale 10: everything from x = 10 on is black.
  pixels = frame({nullptr, grey, 10.0});
  EXPECT_EQ(site_pixel(pixels, 10, 20), (Rgb{0, 0, 0}));
  EXPECT_EQ(site_pixel(pixels, 35, 20), (Rgb{0, 0, 0}));
  EXPECT_EQ(site_pixel(pixels, 5, 20), field_colour(value(5, 20) / 10.0, grey));
  // A fixed scale does not follow the field: doubling c darkens the frame.
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) field.at(x, y) = value(x, y) / 8;
  pixels = frame({nullptr, grey, 10.0}, 4);
  EXPECT_EQ(site_pixel(pixels, 30, 5), field_colour(value(30, 5) / 80.0, grey));
  // ...whereas the automatic scale does: the top is black again.
  pixels = frame({nullptr, grey, 0.0}, 5);
  EXPECT_EQ(site_pixel(pixels, 39, 0), (Rgb{0, 0, 0}));
}

// Strain lines: a uniform stretch along y everywhere but a block around the cell where the
// strain varies along x. In the uniform part only every third sample point in each direction
// (rows and columns 1, 4, 7, ... of the 3-site grid) keeps its line; in the varying block every
// sample point has one.
TEST_F(FieldFixture, StrainLinesAreThinnedWhereTheStrainIsUniform) {
  SiteField<Principal>& strain =
      fields.add<Principal>("strain", LatticeGeometry(state.lattice()), Principal{});
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const bool varying = x >= 8 && x < 23 && y <= 10;
      // Along y (cos 0, sin 1) outside; along x inside, 0.03 more per 3-site step, far above
      // the 5 % of the reference strain (≈ 0.3) that counts as uniform.
      strain.at(x, y) =
          varying ? Principal{0.1 + 0.01 * x, 0.0, 1.0, 0.0} : Principal{0.1, 0.0, 0.0, 1.0};
    }
  }
  StrainOverlay overlay;
  overlay.strain = &strain;
  overlay.every = 3;
  FrameStyle style;
  style.pixels_per_site = kPixelsPerSite;
  style.draw_scale_bar = false;
  FrameObserver observer(dir / "frames", style, 2.0, overlay);
  const Hamiltonian hamiltonian;
  observer.observe({state, hamiltonian, 7});
  int w = 0, h = 0;
  const std::vector<std::uint32_t> pixels =
      read_png_ids(dir / "frames" / mcs_file_name(7, "png"), w, h);
  ASSERT_EQ(w, kWidth * kPixelsPerSite);
  const Rgb line{20, 20, 20};
  // Sample points are at 1 + 3k; uniform ones keep their line when k mod 3 = 1 (4, 13, 22, 31).
  EXPECT_EQ(site_pixel(pixels, 31, 22), line);
  EXPECT_EQ(site_pixel(pixels, 4, 13), line);
  EXPECT_EQ(site_pixel(pixels, 34, 22), kMediumColour);  // k = 11: thinned out
  EXPECT_EQ(site_pixel(pixels, 31, 25), kMediumColour);  // row k = 8
  EXPECT_EQ(site_pixel(pixels, 37, 1), kMediumColour);   // k = 12, 0
  // Varying: every sample point, also k = 5 and 6 (x = 16, 19) on row k = 3 (y = 10).
  EXPECT_EQ(site_pixel(pixels, 16, 10), line);
  EXPECT_EQ(site_pixel(pixels, 19, 10), line);
  // Lines are 2 pixels thick at 3 pixels per site: a line along y (x = 31) covers both pixel
  // columns 94 and 95 at its centre row.
  const std::size_t row = static_cast<std::size_t>(3 * 22 + 1) * w;
  EXPECT_EQ(pixels[row + 94], 0x141414u);
  EXPECT_EQ(pixels[row + 95], 0x141414u);
}

TEST_F(FieldFixture, YoungsModulusBackgroundSpansItsRangeAndAUniformOneIsNotSaturated) {
  // E = 1 kPa + 100 Pa·c: white (250, 250, 250) at the lowest E (left edge), dark red
  // (150, 20, 30) at the largest (bottom right), the cell's colour over both.
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) field.at(x, y) = 1000.0 + 100.0 * value(x, y);
  std::vector<std::uint32_t> pixels = modulus_frame();
  EXPECT_EQ(site_pixel(pixels, 0, 0), (Rgb{250, 250, 250}));
  EXPECT_EQ(site_pixel(pixels, kWidth - 1, 0), (Rgb{150, 20, 30}));
  // A uniform E (a run without a gradient or remodelling) is the middle colour, blue
  // (70, 110, 200), not the top of the map.
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) field.at(x, y) = 10e3;
  pixels = modulus_frame();
  EXPECT_EQ(site_pixel(pixels, 0, 0), (Rgb{70, 110, 200}));
  EXPECT_EQ(site_pixel(pixels, kWidth - 1, 0), (Rgb{70, 110, 200}));
}

TEST_F(FieldFixture, YoungsModulusSpanningMoreThanADecadeIsMappedLogarithmically) {
  // E from 100 Pa to 100 kPa (a remodelled matrix): the geometric middle, √(100 · 1e5) ≈
  // 3.16 kPa, takes the map's middle colour, blue (70, 110, 200); a linear map would draw it
  // almost white (t ≈ 0.03).
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) field.at(x, y) = 1000.0;
  field.at(0, 0) = 100.0;
  field.at(kWidth - 1, 0) = 1e5;
  field.at(1, 0) = std::sqrt(100.0 * 1e5);
  const std::vector<std::uint32_t> pixels = modulus_frame();
  EXPECT_EQ(site_pixel(pixels, 0, 0), (Rgb{250, 250, 250}));
  EXPECT_EQ(site_pixel(pixels, kWidth - 1, 0), (Rgb{150, 20, 30}));
  EXPECT_EQ(site_pixel(pixels, 1, 0), (Rgb{70, 110, 200}));
}

TEST_F(FieldFixture, FieldMapAndSubstrateBackgroundAreExclusive) {
  StrainOverlay overlay;
  overlay.background = FrameBackground::kYoungsModulus;
  overlay.background_scalar = &field;
  EXPECT_THROW(FrameObserver(dir, {}, 2.0, overlay, FieldMap{&field}), std::invalid_argument);
}

TEST_F(FieldFixture, ObserversLeaveTheStateAlone) {
  const std::uint64_t version = state.version();
  const std::vector<double> before = field.snapshot();
  frame({nullptr, FieldColourMap::kColour, 0.0});
  FieldVtiObserver vti(dir / "fields", 2.0, {{"inhibitor", &field}});
  vti.observe({state, Hamiltonian{}, 3});
  EXPECT_EQ(state.version(), version);
  EXPECT_EQ(field.snapshot(), before);
}

// ---- fields/*.vti ----

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The bytes of a base64 block between whitespace (io/base64's decoder).
std::vector<std::uint8_t> base64_bytes(std::string_view text) {
  const std::optional<std::vector<std::uint8_t>> bytes = decode_base64_block(text);
  EXPECT_TRUE(bytes) << "malformed base64";
  return bytes.value_or(std::vector<std::uint8_t>{});
}

// The bytes of the DataArray `name` (after its UInt64 byte-count header, which must match),
// and its opening tag in `tag`.
std::vector<std::uint8_t> array_bytes(const std::string& doc, const std::string& name,
                                      std::string& tag) {
  const std::size_t at = doc.find("Name=\"" + name + "\"");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no array " << name;
    return {};
  }
  const std::size_t open = doc.rfind('<', at);
  const std::size_t begin = doc.find('>', at) + 1;
  tag = doc.substr(open, begin - open);
  const std::vector<std::uint8_t> bytes =
      base64_bytes(doc.substr(begin, doc.find("</DataArray>", begin) - begin));
  if (bytes.size() < 8) {
    ADD_FAILURE() << "array " << name << " too short";
    return {};
  }
  std::uint64_t size = 0;
  for (int i = 7; i >= 0; --i) size = (size << 8) | bytes[i];
  EXPECT_EQ(size, bytes.size() - 8) << name;
  return {bytes.begin() + 8, bytes.end()};
}

template <class T>
std::vector<T> little_endian_values(const std::vector<std::uint8_t>& bytes) {
  using Bits = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
  std::vector<T> values;
  for (std::size_t i = 0; i + sizeof(T) <= bytes.size(); i += sizeof(T)) {
    Bits v = 0;
    for (int b = sizeof(T) - 1; b >= 0; --b) v = (v << 8) | bytes[i + b];
    values.push_back(std::bit_cast<T>(v));
  }
  return values;
}

TEST_F(FieldFixture, VtiHasEveryFieldAndTheCellIds) {
  SiteField<double>& second = fields.add<double>("attractant", LatticeGeometry(state.lattice()));
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) second.at(x, y) = 1.0 / (1 + x * y);
  // Uncompressed binary, so that the test reads the bytes itself (the zlib default is read
  // back by the VTI reader's tests).
  FieldVtiObserver observer(dir / "fields", 2.0, {{"inhibitor", &field}, {"attractant", &second}},
                            VtiEncoding::kBase64);
  observer.observe({state, Hamiltonian{}, 60});
  observer.observe({state, Hamiltonian{}, 120});
  // Beside the folder, the ParaView series of its files in MCS order.
  const std::string pvd = read_text(dir / "fields.pvd");
  const std::size_t first =
      pvd.find("<DataSet timestep=\"60\" part=\"0\" file=\"fields/mcs_000060.vti\"/>");
  const std::size_t second_set =
      pvd.find("<DataSet timestep=\"120\" part=\"0\" file=\"fields/mcs_000120.vti\"/>");
  EXPECT_NE(first, std::string::npos) << pvd;
  EXPECT_NE(second_set, std::string::npos) << pvd;
  EXPECT_LT(first, second_set);
  const fs::path file = dir / "fields" / "mcs_000120.vti";
  ASSERT_TRUE(fs::is_regular_file(file));
  const std::string doc = read_text(file);
  EXPECT_NE(doc.find("WholeExtent=\"0 40 0 30 0 0\""), std::string::npos);
  EXPECT_NE(doc.find("Spacing=\"2 2 2\""), std::string::npos);

  std::string tag;
  const std::vector<std::uint32_t> ids =
      little_endian_values<std::uint32_t>(array_bytes(doc, "cell_id", tag));
  EXPECT_NE(tag.find("type=\"UInt32\""), std::string::npos) << tag;
  ASSERT_EQ(ids.size(), static_cast<std::size_t>(kWidth * kHeight));
  EXPECT_EQ(ids[14 + 4 * kWidth], 1u);
  EXPECT_EQ(ids[9 + 4 * kWidth], kMediumCell);
  EXPECT_EQ(ids[14 + 8 * kWidth], kMediumCell);

  const std::vector<double> inhibitor =
      little_endian_values<double>(array_bytes(doc, "inhibitor", tag));
  EXPECT_NE(tag.find("type=\"Float64\""), std::string::npos) << tag;
  const std::vector<double> attractant =
      little_endian_values<double>(array_bytes(doc, "attractant", tag));
  ASSERT_EQ(inhibitor.size(), ids.size());
  ASSERT_EQ(attractant.size(), ids.size());
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const std::size_t k = static_cast<std::size_t>(x + y * kWidth);
      EXPECT_EQ(inhibitor[k], value(x, y)) << x << "," << y;  // bit for bit
      EXPECT_EQ(attractant[k], 1.0 / (1 + x * y)) << x << "," << y;
    }
  }
}

TEST_F(FieldFixture, VtiRejectsBadFieldLists) {
  EXPECT_THROW(FieldVtiObserver(dir, 2.0, {{"cell_id", &field}}), std::invalid_argument);
  EXPECT_THROW(FieldVtiObserver(dir, 2.0, {{"a", &field}, {"a", &field}}), std::invalid_argument);
  EXPECT_THROW(FieldVtiObserver(dir, 2.0, {{"a", nullptr}}), std::invalid_argument);
  EXPECT_THROW(FieldVtiObserver(dir, 2.0, {{"", &field}}), std::invalid_argument);
}

}  // namespace
}  // namespace cellmatrix
