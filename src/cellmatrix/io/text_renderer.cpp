// Text with FreeType (text_renderer.hpp).
#include "cellmatrix/io/text_renderer.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <stdexcept>

namespace cellmatrix {

struct TextRenderer::Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Face() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

TextRenderer::TextRenderer(int pixel_height, const std::string& font_path)
    : face_(std::make_unique<Face>()) {
  if (pixel_height < 4 || pixel_height > 512) {
    throw std::invalid_argument("text: pixel height " + std::to_string(pixel_height) +
                                " outside [4, 512]");
  }
  if (FT_Init_FreeType(&face_->library) != 0) throw std::runtime_error("text: FreeType failed");
  if (FT_New_Face(face_->library, font_path.c_str(), 0, &face_->face) != 0) {
    throw std::runtime_error("text: cannot load the font " + font_path +
                             " (Debian package fonts-dejavu-core)");
  }
  if (FT_Set_Pixel_Sizes(face_->face, 0, static_cast<FT_UInt>(pixel_height)) != 0) {
    throw std::runtime_error("text: " + font_path + " has no size " + std::to_string(pixel_height));
  }
}

TextRenderer::~TextRenderer() = default;

int TextRenderer::line_height() const {
  const FT_Size_Metrics& m = face_->face->size->metrics;
  return static_cast<int>((m.ascender - m.descender + 63) / 64);
}

int TextRenderer::width(std::string_view text) const {
  long advance = 0;
  for (const char32_t c : decode_utf8(text)) {
    if (FT_Load_Char(face_->face, c, FT_LOAD_DEFAULT) == 0)
      advance += face_->face->glyph->advance.x;
  }
  return static_cast<int>((advance + 63) / 64);
}

int TextRenderer::draw(RgbImage& image, int x, int y, std::string_view text, Rgb colour) const {
  FT_Face face = face_->face;
  const int baseline = y + static_cast<int>((face->size->metrics.ascender + 63) / 64);
  long pen = static_cast<long>(x) * 64;
  for (const char32_t c : decode_utf8(text)) {
    if (FT_Load_Char(face, c, FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot glyph = face->glyph;
    const FT_Bitmap& bitmap = glyph->bitmap;
    const int left = static_cast<int>(pen / 64) + glyph->bitmap_left;
    const int top = baseline - glyph->bitmap_top;
    for (unsigned row = 0; row < bitmap.rows; ++row) {
      for (unsigned col = 0; col < bitmap.width; ++col) {
        const int px = left + static_cast<int>(col), py = top + static_cast<int>(row);
        if (!image.contains(px, py)) continue;
        const unsigned coverage = bitmap.buffer[row * static_cast<unsigned>(bitmap.pitch) + col];
        if (coverage == 0) continue;
        const Rgb under = image.get(px, py);
        const auto mix = [&](std::uint8_t a, std::uint8_t b) {
          return static_cast<std::uint8_t>((a * coverage + b * (255u - coverage) + 127u) / 255u);
        };
        image.set(px, py, {mix(colour.r, under.r), mix(colour.g, under.g), mix(colour.b, under.b)});
      }
    }
    pen += glyph->advance.x;
  }
  return static_cast<int>((pen + 63) / 64);
}

std::u32string decode_utf8(std::string_view text) {
  std::u32string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const int length = byte < 0x80           ? 1
                       : (byte >> 5) == 0x6  ? 2
                       : (byte >> 4) == 0xE  ? 3
                       : (byte >> 3) == 0x1E ? 4
                                             : 0;
    char32_t c = length == 1   ? byte
                 : length == 2 ? byte & 0x1Fu
                 : length == 3 ? byte & 0x0Fu
                               : byte & 0x07u;
    bool valid = length > 0 && i + static_cast<std::size_t>(length) <= text.size();
    for (int k = 1; valid && k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      valid = (next & 0xC0u) == 0x80u;
      c = (c << 6) | (next & 0x3Fu);
    }
    if (!valid) {
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    out.push_back(c);
    i += static_cast<std::size_t>(length);
  }
  return out;
}

}  // namespace cellmatrix
