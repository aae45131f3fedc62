// Text for frames and legends: FreeType (Debian libfreetype-dev) rasterising DejaVu Sans
// (Debian fonts-dejavu-core), anti-aliased and blended onto an RgbImage. Any UTF-8 text the
// font covers (µ, ε, ₁, ², °, Greek) draws, unlike the frame renderer's built-in 5×7 digits.
// Rasterisation is deterministic for a given FreeType and font, so equal text gives equal
// pixels (the run folders stay byte-identical between runs of one installation).
//
// The building block of frame legends (issue 14, item 3): kind swatches with names, colour
// bars with the field's name and unit, MCS and physical time.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "cellmatrix/io/png_writer.hpp"

namespace cellmatrix {

// DejaVu Sans as fonts-dejavu-core installs it.
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

class TextRenderer {
 public:
  // Glyphs `pixel_height` pixels tall (the em size); std::runtime_error naming the file when
  // the font cannot be loaded, std::invalid_argument for a height outside [4, 512].
  explicit TextRenderer(int pixel_height, const std::string& font_path = kDefaultFontPath);
  ~TextRenderer();
  TextRenderer(const TextRenderer&) = delete;
  TextRenderer& operator=(const TextRenderer&) = delete;

  // Advance width of `text` in pixels; the line height (ascender − descender).
  int width(std::string_view text) const;
  int line_height() const;
  // Draws `text` with the top of its line box at pixel row y, starting at column x; glyph
  // coverage blends `colour` over the image; pixels outside it are skipped. Returns the x
  // after the text. Invalid UTF-8 bytes draw as U+FFFD (or nothing if the font lacks it).
  int draw(RgbImage& image, int x, int y, std::string_view text, Rgb colour) const;

 private:
  struct Face;
  std::unique_ptr<Face> face_;
};

// The code points of UTF-8 text; a malformed sequence gives U+FFFD and resumes after it.
std::u32string decode_utf8(std::string_view text);

}  // namespace cellmatrix
