#include "cellmatrix/io/frame_renderer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cellmatrix {
namespace {

constexpr int kGlyphWidth = 5;
constexpr int kGlyphHeight = 7;
constexpr int kGlyphAdvance = kGlyphWidth + 1;

// Five bits per row, most significant bit on the left; rows from the top.
using Glyph = std::array<std::uint8_t, kGlyphHeight>;

constexpr Glyph glyph_for(char c) {
  switch (c) {
    case '0':
      return {0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110};
    case '1':
      return {0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110};
    case '2':
      return {0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111};
    case '3':
      return {0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110};
    case '4':
      return {0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010};
    case '5':
      return {0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110};
    case '6':
      return {0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110};
    case '7':
      return {0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000};
    case '8':
      return {0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110};
    case '9':
      return {0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100};
    case '.':
      return {0, 0, 0, 0, 0, 0b01100, 0b01100};
    case '-':
      return {0, 0, 0, 0b01110, 0, 0, 0};
    case '+':
      return {0, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0};
    case 'e':
      return {0, 0, 0b01110, 0b10001, 0b11111, 0b10000, 0b01110};
    case 'u':
      return {0, 0, 0b10001, 0b10001, 0b10001, 0b10011, 0b01101};
    case 'm':
      return {0, 0, 0b11010, 0b10101, 0b10101, 0b10001, 0b10001};
    case 'M':
      return {0b10001, 0b11011, 0b10101, 0b10101, 0b10001, 0b10001, 0b10001};
    case 'C':
      return {0b01110, 0b10001, 0b10000, 0b10000, 0b10000, 0b10001, 0b01110};
    case 'S':
      return {0b01111, 0b10000, 0b10000, 0b01110, 0b00001, 0b00001, 0b11110};
    default:
      return {};
  }
}

constexpr std::array<Rgb, 8> kKindPalette = {{
    {204, 85, 85},
    {66, 120, 196},
    {84, 160, 84},
    {230, 150, 40},
    {140, 95, 180},
    {40, 165, 165},
    {150, 105, 70},
    {215, 110, 170},
}};

// A well-mixed 32-bit hash, so that consecutive ids (neighbours are often created in sequence)
// get unrelated shades.
std::uint32_t mix_id(std::uint32_t id) {
  std::uint32_t h = id * 0x9E3779B1u;
  h ^= h >> 16;
  h *= 0x85EBCA6Bu;
  h ^= h >> 13;
  h *= 0xC2B2AE35u;
  h ^= h >> 16;
  return h;
}

std::uint8_t to_channel(double value) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
}

Rgb scaled(Rgb c, double factor) {
  return {to_channel(c.r * factor), to_channel(c.g * factor), to_channel(c.b * factor)};
}

// t > 0 moves towards white, t < 0 towards black.
Rgb shade(Rgb c, double t) {
  if (t < 0) return scaled(c, 1.0 + t);
  auto lift = [t](std::uint8_t v) { return to_channel(v + (255.0 - v) * t); };
  return {lift(c.r), lift(c.g), lift(c.b)};
}

int auto_text_scale(const RgbImage& image) {
  return std::clamp(std::min(image.width, image.height) / 250, 1, 4);
}

// A label (with its background box, drawn or not) that does not fit in the image is left out
// rather than drawn cut off.
bool fits(const RgbImage& image, int x0, int y0, int x1, int y1) {
  return x0 >= 0 && y0 >= 0 && x1 <= image.width && y1 <= image.height;
}

void draw_scale_bar(RgbImage& image, const FrameInput& input, const FrameStyle& style, int scale) {
  if (!(input.spacing_um > 0)) return;
  const double bar_um = style.scale_bar_um > 0 ? style.scale_bar_um
                                               : auto_scale_bar_um(input.width * input.spacing_um);
  if (!(bar_um > 0)) return;
  const double bar_px_exact = bar_um / input.spacing_um * style.pixels_per_site;
  if (!(bar_px_exact < image.width)) return;
  const int bar_px = static_cast<int>(std::lround(bar_px_exact));
  if (bar_px < 1) return;

  const std::string label = fmt::format("{} um", bar_um);
  const int margin = 4 * scale;
  const int pad = 2 * scale;
  const int thickness = 3 * scale;
  const int bar_bottom = image.height - margin;  // exclusive
  const int bar_top = bar_bottom - thickness;
  const int label_top = bar_top - pad - text_height(scale);
  const int content_width = std::max(bar_px, text_width(label, scale));
  const int box_x0 = margin - pad;
  const int box_y0 = label_top - pad;
  const int box_x1 = margin + content_width + pad;
  const int box_y1 = bar_bottom + pad;
  if (!fits(image, box_x0, box_y0, box_x1, box_y1)) return;
  if (style.label_background) {
    image.fill_rect(box_x0, box_y0, box_x1 - box_x0, box_y1 - box_y0, kMediumColour);
  }
  image.fill_rect(margin, bar_top, bar_px, thickness, kTextColour);
  draw_text(image, margin, label_top, label, kTextColour, scale);
}

void draw_mcs_label(RgbImage& image, std::int64_t mcs, const FrameStyle& style, int scale) {
  const std::string label = fmt::format("MCS {}", mcs);
  const int margin = 4 * scale;
  const int pad = 2 * scale;
  const int box_x0 = margin - pad;
  const int box_y0 = margin - pad;
  const int box_x1 = margin + text_width(label, scale) + pad;
  const int box_y1 = margin + text_height(scale) + pad;
  if (!fits(image, box_x0, box_y0, box_x1, box_y1)) return;
  if (style.label_background) {
    image.fill_rect(box_x0, box_y0, box_x1 - box_x0, box_y1 - box_y0, kMediumColour);
  }
  draw_text(image, margin, margin, label, kTextColour, scale);
}

}  // namespace

Rgb kind_colour(KindId kind) {
  if (kind == kMediumKind) return kMediumColour;
  return kKindPalette[(kind - 1u) % kKindPalette.size()];
}

Rgb cell_colour(CellId cell, KindId kind) {
  if (cell == kMediumCell || kind == kMediumKind) return kMediumColour;
  if (cell == kOutsideLattice) return kOutsideColour;
  // Uniform in [-0.15, 0.15] in 256 steps.
  const double t = ((mix_id(cell) & 0xFFu) / 255.0 - 0.5) * 0.3;
  return shade(kind_colour(kind), t);
}

double auto_scale_bar_um(double lattice_width_um) {
  if (!(lattice_width_um > 0) || !std::isfinite(lattice_width_um)) return 0;
  const double target = lattice_width_um / 5;
  const int exponent = static_cast<int>(std::floor(std::log10(target)));
  // Dividing by an exact power of ten (rather than multiplying by 10^-k, which is inexact)
  // keeps lengths like 0.05 at their shortest decimal form for the label.
  const double power = std::pow(10.0, std::abs(exponent));
  auto value = [&](double mantissa) { return exponent >= 0 ? mantissa * power : mantissa / power; };
  for (const double mantissa : {5.0, 2.0, 1.0}) {
    if (value(mantissa) <= target) return value(mantissa);
  }
  // log10 rounding can put target just below 10^exponent.
  return exponent >= 0 ? 0.5 * power : 0.5 / power;
}

RgbImage render_frame(const FrameInput& input, const FrameStyle& style,
                      const std::function<void(RgbImage&)>& overlay) {
  const int w = input.width;
  const int h = input.height;
  const int pps = style.pixels_per_site;
  if (w <= 0 || h <= 0) {
    throw std::invalid_argument(fmt::format("render_frame: bad lattice size {}x{}", w, h));
  }
  if (pps < 1 || pps > 64) {
    throw std::invalid_argument(fmt::format("render_frame: pixels_per_site {} not in 1..64", pps));
  }
  if (input.cells.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {
    throw std::invalid_argument(
        fmt::format("render_frame: {} cell ids for a {}x{} lattice", input.cells.size(), w, h));
  }

  if (!input.medium_colour.empty() && input.medium_colour.size() != input.cells.size()) {
    throw std::invalid_argument("render_frame: medium_colour must have one colour per site");
  }
  RgbImage image(w * pps, h * pps, kMediumColour);
  auto cell_at = [&](int x, int y) { return input.cells[static_cast<std::size_t>(y) * w + x]; };

  for (int y = 0; y < h; ++y) {
    const int py0 = (h - 1 - y) * pps;  // top pixel row of this lattice row
    for (int x = 0; x < w; ++x) {
      const CellId cell = cell_at(x, y);
      KindId kind = kMediumKind;
      if (cell != kMediumCell && cell != kOutsideLattice) {
        if (cell >= input.kind_of_cell.size()) {
          throw std::invalid_argument(
              fmt::format("render_frame: cell {} at site ({}, {}) has no kind ({} kinds given)",
                          cell, x, y, input.kind_of_cell.size()));
        }
        kind = input.kind_of_cell[cell];
      }
      Rgb colour = cell == kOutsideLattice ? kOutsideColour : cell_colour(cell, kind);
      if (cell == kMediumCell && !input.medium_colour.empty()) {
        colour = input.medium_colour[static_cast<std::size_t>(y) * w + x];
      }
      const int px0 = x * pps;

      // Which of the four edges this site shares with a different cell.
      bool left = false, right = false, up = false, down = false;
      if (style.draw_boundaries) {
        left = x > 0 && cell_at(x - 1, y) != cell;
        right = x + 1 < w && cell_at(x + 1, y) != cell;
        up = y + 1 < h && cell_at(x, y + 1) != cell;
        down = y > 0 && cell_at(x, y - 1) != cell;
      }
      if (pps == 1) {
        // No room for a line inside the site: darken the cell's own outline sites instead,
        // and leave the medium clean so that a contour is one pixel wide.
        if ((left || right || up || down) && cell != kMediumCell) colour = scaled(colour, 0.55);
        image.set(px0, py0, colour);
        continue;
      }
      image.fill_rect(px0, py0, pps, pps, colour);
      // Lattice y grows upwards, image y downwards: the lattice "up" edge is the block's top.
      if (left) image.fill_rect(px0, py0, 1, pps, kBoundaryColour);
      if (right) image.fill_rect(px0 + pps - 1, py0, 1, pps, kBoundaryColour);
      if (up) image.fill_rect(px0, py0, pps, 1, kBoundaryColour);
      if (down) image.fill_rect(px0, py0 + pps - 1, pps, 1, kBoundaryColour);
    }
  }

  if (overlay) overlay(image);
  const int scale = style.text_scale > 0 ? style.text_scale : auto_text_scale(image);
  if (style.draw_scale_bar) draw_scale_bar(image, input, style, scale);
  if (input.mcs >= 0) draw_mcs_label(image, input.mcs, style, scale);
  return image;
}

void draw_line(RgbImage& image, double x0, double y0, double x1, double y1, Rgb colour,
               int thickness) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) {
    return;
  }
  thickness = std::max(thickness, 1);
  // Clip the segment (Liang–Barsky) to the image grown by the brush size, so a wild segment
  // costs no more than one across the image.
  const double lo_x = -thickness, lo_y = -thickness;
  const double hi_x = image.width + thickness, hi_y = image.height + thickness;
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  double t0 = 0, t1 = 1;
  auto clip = [&](double p, double q) {
    if (p == 0) return q >= 0;
    const double r = q / p;
    if (p < 0) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
    return true;
  };
  if (!clip(-dx, x0 - lo_x) || !clip(dx, hi_x - x0) || !clip(-dy, y0 - lo_y) ||
      !clip(dy, hi_y - y0)) {
    return;
  }
  const double ax = x0 + t0 * dx, ay = y0 + t0 * dy;
  const double bx = x0 + t1 * dx, by = y0 + t1 * dy;
  // One sample per pixel step along the longer axis keeps the line gap-free.
  const int steps = static_cast<int>(std::ceil(std::max(std::abs(bx - ax), std::abs(by - ay))));
  const int before = (thickness - 1) / 2;
  for (int k = 0; k <= steps; ++k) {
    const double t = steps == 0 ? 0.0 : static_cast<double>(k) / steps;
    const int px = static_cast<int>(std::floor(ax + t * (bx - ax)));
    const int py = static_cast<int>(std::floor(ay + t * (by - ay)));
    image.fill_rect(px - before, py - before, thickness, thickness, colour);
  }
}

void draw_text(RgbImage& image, int x, int y, std::string_view text, Rgb colour, int scale) {
  scale = std::max(scale, 1);
  for (const char c : text) {
    const Glyph glyph = glyph_for(c);
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if ((glyph[row] >> (kGlyphWidth - 1 - col)) & 1u) {
          image.fill_rect(x + col * scale, y + row * scale, scale, scale, colour);
        }
      }
    }
    x += kGlyphAdvance * scale;
  }
}

int text_width(std::string_view text, int scale) {
  if (text.empty()) return 0;
  scale = std::max(scale, 1);
  return (static_cast<int>(text.size()) * kGlyphAdvance - 1) * scale;
}

}  // namespace cellmatrix
