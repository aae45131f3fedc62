// Text on images: what is drawn where, in which colour, deterministically; UTF-8 decoding.
#include "cellmatrix/io/text_renderer.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace cellmatrix {
namespace {

constexpr Rgb kWhite{255, 255, 255};

// The bounding box of the pixels that are no longer white.
struct Ink {
  int left = 1 << 30, right = -1, top = 1 << 30, bottom = -1, pixels = 0;
};

Ink ink_of(const RgbImage& image) {
  Ink ink;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.get(x, y) == kWhite) continue;
      ink.left = std::min(ink.left, x), ink.right = std::max(ink.right, x);
      ink.top = std::min(ink.top, y), ink.bottom = std::max(ink.bottom, y);
      ++ink.pixels;
    }
  }
  return ink;
}

TEST(TextRenderer, DrawsInsideItsLineBoxAndAdvancesByItsWidth) {
  const TextRenderer text(16);
  RgbImage image(200, 40, kWhite);
  const int end = text.draw(image, 10, 5, "endothelial 25 µm²", {0, 0, 0});
  EXPECT_EQ(end, 10 + text.width("endothelial 25 µm²"));
  const Ink ink = ink_of(image);
  EXPECT_GT(ink.pixels, 150);
  EXPECT_GE(ink.left, 10);
  EXPECT_LE(ink.right, end);
  EXPECT_GE(ink.top, 5);
  EXPECT_LE(ink.bottom, 5 + text.line_height());
  // Anti-aliased: black at full coverage, greys at the edges.
  bool black = false, grey = false;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Rgb p = image.get(x, y);
      black |= p == Rgb{0, 0, 0};
      grey |= p.r > 0 && p.r < 255 && p.r == p.g && p.g == p.b;
    }
  }
  EXPECT_TRUE(black);
  EXPECT_TRUE(grey);
}

TEST(TextRenderer, ColourClippingAndDeterminism) {
  const TextRenderer text(12);
  RgbImage a(30, 20, kWhite), b(30, 20, kWhite);
  text.draw(a, 20, 2, "Wide text past the edge", {200, 30, 30});  // clipped, no crash
  text.draw(b, 20, 2, "Wide text past the edge", {200, 30, 30});
  EXPECT_EQ(a.rgb, b.rgb);
  const Ink ink = ink_of(a);
  EXPECT_GT(ink.pixels, 0);
  EXPECT_LE(ink.right, 29);
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const Rgb p = a.get(x, y);
      EXPECT_GE(p.r, p.g);  // a blend of red over white: never greener than red
    }
  }
  EXPECT_GT(text.width("MM"), text.width("ii"));
}

TEST(TextRenderer, AMissingFontNamesThePackage) {
  try {
    TextRenderer text(12, "/nonexistent/font.ttf");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fonts-dejavu-core"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TextRenderer(2), std::invalid_argument);
}

TEST(Utf8, DecodesAndReplacesMalformedBytes) {
  EXPECT_EQ(decode_utf8("aµε₁²"), std::u32string(U"aµε₁²"));
  EXPECT_EQ(decode_utf8("a\xff"
                        "b"),
            std::u32string(U"a\uFFFDb"));
  EXPECT_EQ(decode_utf8("\xe2\x82"), std::u32string(U"\uFFFD\uFFFD"));  // truncated
}

}  // namespace
}  // namespace cellmatrix
