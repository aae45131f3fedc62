// Rendering of lattice frames (frames/frame_000100.png) and a few drawing primitives that later
// layers use to draw overlays (e.g. substrate strain lines) on top of a frame.
//
// Colours (fixed so that frames of different runs compare at a glance):
//   medium (cell 0, or any cell of kind 0)   (245, 245, 245) off-white
//   kind 1 (204,  85,  85) muted red       kind 5 (140,  95, 180) purple
//   kind 2 ( 66, 120, 196) blue            kind 6 ( 40, 165, 165) teal
//   kind 3 ( 84, 160,  84) green           kind 7 (150, 105,  70) brown
//   kind 4 (230, 150,  40) orange          kind 8 (215, 110, 170) pink
//   kind k > 8 reuses the colour of kind ((k - 1) mod 8) + 1
//   kOutsideLattice sites (walls)          (150, 150, 150) grey
//   cell boundaries                        ( 60,  60,  60) dark grey
//   scale bar and text                     (  0,   0,   0) black
// Each cell's colour is lightened or darkened by up to 15 % by a hash of its id, so that
// neighbouring cells of one kind stay distinguishable; the same id always gets the same shade.
//
// Chemical field maps (FrameInput::underlay) lie under everything: medium sites show the map,
// cell sites blend their colour over it with FrameStyle::cell_opacity and cell boundaries are
// drawn on top, so the tissue and its outline stay visible over the field (thesis fig. 6.2A).
//   grey map    t = 0 white (255, 255, 255) → t = 1 black (0, 0, 0): darker = more, as in
//               the thesis's greyscale figures
//   colour map  viridis-like: dark purple (68, 1, 84) → blue → teal → green → yellow
//               (253, 231, 37), nearly uniform in perceived lightness steps, readable in grey
//
// Geometry: site (i, j) of the lattice is the square [i, i + 1) × [j, j + 1) in lattice
// coordinates (its centre is (i + 0.5, j + 0.5)), y up. It is drawn as a block of
// pixels_per_site² pixels; the image has y down, so lattice row 0 is the bottom block row.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "cellmatrix/core/ids.hpp"
#include "cellmatrix/io/png_writer.hpp"

namespace cellmatrix {

enum class FieldColourMap { kGrey, kColour };

// A legend for an underlay: a bar of the colour map from 0 to `max_value`, labelled at both
// ends, at the top right of the frame.
struct ColourBar {
  FieldColourMap map = FieldColourMap::kGrey;
  double max_value = 0;
};

struct FrameInput {
  int width = 0;   // lattice sites along x
  int height = 0;  // lattice sites along y
  // Row-major, index x + y * width, y = 0 the BOTTOM row (drawn at the bottom of the image).
  std::span<const CellId> cells;
  // Indexed by CellId; every id in `cells` other than kMediumCell and kOutsideLattice must be
  // a valid index.
  std::span<const KindId> kind_of_cell;
  double spacing_um = 1.0;  // edge length of one site
  std::int64_t mcs = -1;    // >= 0: draw "MCS <mcs>" at the top left
  // Optional colour per site for medium sites (a colour map of a substrate field), in the
  // order of `cells`; empty: kMediumColour.
  std::span<const Rgb> medium_colour = {};
  // Optional colour per site under the cells (a chemical field map, see field_colours), in
  // the order of `cells`: medium sites show it, cell sites blend their own colour over it with
  // FrameStyle::cell_opacity. Exclusive with medium_colour (both: std::invalid_argument).
  std::span<const Rgb> underlay = {};
  std::optional<ColourBar> colour_bar = {};  // drawn when set
};

struct FrameStyle {
  int pixels_per_site = 3;
  // Length of the scale bar; 0 picks a round length (1, 2 or 5 × 10^k µm) of at most a fifth
  // of the lattice width. A bar that does not fit in the image is not drawn.
  double scale_bar_um = 0;
  bool draw_scale_bar = true;
  bool draw_boundaries = true;
  // Text and scale-bar magnification (1 = 5×7 pixel glyphs); 0 picks one from the image size.
  int text_scale = 0;
  // Put the scale bar and the MCS label on a small box of medium colour, so they stay
  // readable over cells (at the cost of hiding the few sites beneath).
  bool label_background = true;
  // Opacity of cell colours over an underlay (1: cells hide it; 0: only their boundaries
  // show). 0.45 keeps both the tissue and the field under it readable.
  double cell_opacity = 0.45;
};

inline constexpr Rgb kMediumColour{245, 245, 245};
inline constexpr Rgb kOutsideColour{150, 150, 150};
inline constexpr Rgb kBoundaryColour{60, 60, 60};
inline constexpr Rgb kTextColour{0, 0, 0};

// Base colour of a cell kind (see the table above); kMediumKind gives kMediumColour.
Rgb kind_colour(KindId kind);
// kind_colour with the per-cell lightness jitter; the medium and kind 0 are never jittered.
Rgb cell_colour(CellId cell, KindId kind);

// The image is (width * pixels_per_site) × (height * pixels_per_site) pixels. Boundaries: with
// pixels_per_site >= 2, every pixel of a site that lies along an edge shared with a site of a
// different cell id is drawn in kBoundaryColour (so a boundary is 1 pixel on each side); with
// 1 pixel per site, a site of a cell (not the medium) next to a different id is drawn darker.
// Edges on the lattice border get no boundary. Throws std::invalid_argument for a bad size,
// a `cells` span of the wrong length or an id without a kind.
// `overlay` (optional) draws on the image after the cells and before the scale bar, colour bar
// and labels, so that the labels stay readable (strain lines, traction arrows).
RgbImage render_frame(const FrameInput& input, const FrameStyle& style = {},
                      const std::function<void(RgbImage&)>& overlay = {});

// The colour of t ∈ [0, 1] in a field colour map (see the table above); t is clamped, NaN
// gives the colour of 0.
Rgb field_colour(double t, FieldColourMap map);

// The largest finite value, 0 if there is none (or none is positive): the top of an
// automatically scaled field map.
double field_scale_max(std::span<const double> values);

// One colour per value: field_colour(value / scale_max). scale_max <= 0 (or not finite) takes
// field_scale_max(values); a field that is zero everywhere maps to the colour of 0. Values above
// the scale saturate, negative ones map to 0.
std::vector<Rgb> field_colours(std::span<const double> values, FieldColourMap map,
                               double scale_max);

// The largest 1, 2 or 5 × 10^k not above `limit` (0 if `limit` is not positive or finite): the
// round lengths of scale bars and of the strain lines' scale.
double round_value_at_most(double limit);
// The scale-bar length chosen when FrameStyle::scale_bar_um is 0: round_value_at_most of a
// fifth of lattice_width_um.
inline double auto_scale_bar_um(double lattice_width_um) {
  return round_value_at_most(lattice_width_um / 5);
}

// A point in image pixel coordinates: pixel (px, py) is the square [px, px + 1) × [py, py + 1),
// y down.
struct PixelPoint {
  double x = 0;
  double y = 0;
};

// Lattice coordinates (in sites, y up, see the geometry note above) to image pixel coordinates
// of a frame rendered with `pixels_per_site` from a lattice `lattice_height` sites tall.
// E.g. the centre of site (i, j) is site_to_pixel(i + 0.5, j + 0.5, ...).
inline PixelPoint site_to_pixel(double x, double y, int lattice_height, int pixels_per_site) {
  return {x * pixels_per_site, (lattice_height - y) * pixels_per_site};
}

// Draws a straight line between two points in pixel coordinates, clipped to the image;
// `thickness` pixels wide (a square brush).
void draw_line(RgbImage& image, double x0, double y0, double x1, double y1, Rgb colour,
               int thickness = 1);

// Text in the built-in 5×7 font (digits, '.', '-', '+', 'e', 'u', 'm', 'M', 'C', 'S', space;
// other characters leave a blank), top-left corner at pixel (x, y), each font pixel drawn as
// scale × scale image pixels.
void draw_text(RgbImage& image, int x, int y, std::string_view text, Rgb colour, int scale = 1);
int text_width(std::string_view text, int scale = 1);  // pixels, without trailing spacing
inline int text_height(int scale = 1) {
  return 7 * scale;
}

}  // namespace cellmatrix
