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

// Straight-line mix of two colours: u = 0 gives a, u = 1 gives b.
Rgb mix(Rgb a, Rgb b, double u) {
  auto channel = [u](int x, int y) { return to_channel(x + (y - x) * u); };
  return {channel(a.r, b.r), channel(a.g, b.g), channel(a.b, b.b)};
}

// Anchors of the viridis-like map at t = 0, 1/8, ..., 1 (sampled from the published viridis
// colours); linear interpolation between them keeps it monotonic in lightness.
constexpr std::array<Rgb, 9> kColourMapAnchors = {{
    {68, 1, 84},
    {71, 45, 123},
    {59, 82, 139},
    {44, 114, 142},
    {33, 145, 140},
    {39, 173, 129},
    {94, 201, 98},
    {170, 220, 50},
    {253, 231, 37},
}};

// The legend of an underlay at the top right: the map from 0 to max_value as a framed bar,
// "0" under its left end and the maximum under its right end.
void draw_colour_bar(RgbImage& image, const ColourBar& bar, const FrameStyle& style, int scale) {
  const std::string high = fmt::format("{:.3g}", bar.max_value);
  const int margin = 4 * scale;
  const int pad = 2 * scale;
  const int thickness = 4 * scale;
  const int bar_width = std::max(
      40 * scale, text_width(high, scale) + text_width("0", scale) + kGlyphAdvance * scale);
  const int bar_x0 = image.width - margin - bar_width;
  const int bar_y0 = margin;
  const int label_top = bar_y0 + thickness + pad;
  const int box_x0 = bar_x0 - pad;
  const int box_y0 = bar_y0 - pad;
  const int box_x1 = image.width - margin + pad;
  const int box_y1 = label_top + text_height(scale) + pad;
  // Keep clear of the MCS label at the top left: the bar only goes in the right half.
  if (!fits(image, box_x0, box_y0, box_x1, box_y1) || box_x0 < image.width / 2) return;
  if (style.label_background) {
    image.fill_rect(box_x0, box_y0, box_x1 - box_x0, box_y1 - box_y0, kMediumColour);
  }
  for (int i = 0; i < bar_width; ++i) {
    const double t = bar_width > 1 ? static_cast<double>(i) / (bar_width - 1) : 0.0;
    image.fill_rect(bar_x0 + i, bar_y0, 1, thickness, field_colour(t, bar.map));
  }
  // A frame, so the white end of the grey map stays visible against the box.
  image.fill_rect(bar_x0 - 1, bar_y0 - 1, bar_width + 2, 1, kTextColour);
  image.fill_rect(bar_x0 - 1, bar_y0 + thickness, bar_width + 2, 1, kTextColour);
  image.fill_rect(bar_x0 - 1, bar_y0, 1, thickness, kTextColour);
  image.fill_rect(bar_x0 + bar_width, bar_y0, 1, thickness, kTextColour);
  draw_text(image, bar_x0, label_top, "0", kTextColour, scale);
  draw_text(image, bar_x0 + bar_width - text_width(high, scale), label_top, high, kTextColour,
            scale);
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

Rgb field_colour(double t, FieldColourMap map) {
  if (!(t > 0)) t = 0;  // also NaN
  t = std::min(t, 1.0);
  if (map == FieldColourMap::kGrey) {
    const std::uint8_t v = to_channel(255.0 * (1.0 - t));
    return {v, v, v};
  }
  const double position = t * (kColourMapAnchors.size() - 1);
  const auto below = std::min(static_cast<std::size_t>(position), kColourMapAnchors.size() - 2);
  return mix(kColourMapAnchors[below], kColourMapAnchors[below + 1],
             position - static_cast<double>(below));
}

double field_scale_max(std::span<const double> values) {
  double largest = 0;
  for (const double v : values) {
    if (std::isfinite(v)) largest = std::max(largest, v);
  }
  return largest;
}

std::vector<Rgb> field_colours(std::span<const double> values, FieldColourMap map,
                               double scale_max) {
  if (!(scale_max > 0) || !std::isfinite(scale_max)) scale_max = field_scale_max(values);
  std::vector<Rgb> colours;
  colours.reserve(values.size());
  for (const double v : values) {
    colours.push_back(field_colour(scale_max > 0 ? v / scale_max : 0.0, map));
  }
  return colours;
}

double round_value_at_most(double target) {
  if (!(target > 0) || !std::isfinite(target)) return 0;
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
  if (!input.underlay.empty() && input.underlay.size() != input.cells.size()) {
    throw std::invalid_argument("render_frame: underlay must have one colour per site");
  }
  if (!input.underlay.empty() && !input.medium_colour.empty()) {
    throw std::invalid_argument("render_frame: underlay and medium_colour are exclusive");
  }
  const double opacity = std::clamp(style.cell_opacity, 0.0, 1.0);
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
      if (!input.underlay.empty() && cell != kOutsideLattice) {
        const Rgb under = input.underlay[static_cast<std::size_t>(y) * w + x];
        colour = cell == kMediumCell ? under : mix(under, colour, opacity);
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
  if (input.colour_bar) draw_colour_bar(image, *input.colour_bar, style, scale);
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
