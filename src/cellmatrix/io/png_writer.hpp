// PNG images: frames out (RgbImage), initial cell layouts in (read_png_ids).
//
// Orientation: an RgbImage is stored the way PNG stores it, top row first. The lattice has
// y = 0 at the bottom, so every conversion between lattice order and image order flips the
// rows; the functions below say which order they take or return.
#pragma once

#include <cassert>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <vector>

#include "cellmatrix/core/ids.hpp"

namespace cellmatrix {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// An 8-bit RGB image. Pixel (x, y) has x to the right and y DOWN from the top-left corner;
// its bytes are rgb[3 * (x + y * width) + 0..2].
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  RgbImage() = default;
  RgbImage(int width, int height, Rgb fill = {});

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }

  // Pixels outside the image are ignored, so drawing code can clip by simply drawing.
  void set(int x, int y, Rgb colour) {
    if (!contains(x, y)) return;
    std::uint8_t* pixel = &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
    pixel[0] = colour.r;
    pixel[1] = colour.g;
    pixel[2] = colour.b;
  }
  void set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) { set(x, y, {r, g, b}); }

  Rgb get(int x, int y) const {
    assert(contains(x, y));
    const std::uint8_t* pixel = &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
    return {pixel[0], pixel[1], pixel[2]};
  }

  // Fills the rectangle [x, x + w) × [y, y + h), clipped to the image.
  void fill_rect(int x, int y, int w, int h, Rgb colour);
};

// PNG bytes of the image (8-bit RGB, no time stamp or other varying chunk, so equal images
// give equal files). Throws std::invalid_argument for an empty image or a pixel buffer of the
// wrong size, std::runtime_error if libpng fails.
std::vector<std::uint8_t> encode_png(const RgbImage& image);

// encode_png + write_binary_atomically. Errors name the path.
void write_png_atomically(const std::filesystem::path& path, const RgbImage& image);

// Reads a PNG whose pixel values are cell ids, for initial layouts drawn in an image editor:
//   grey (1 to 16 bit, alpha ignored): id = grey value, unscaled (a 1-bit image gives 0 / 1);
//   RGB / RGBA, 8 bit (alpha ignored), and palette images: id = r << 16 | g << 8 | b.
// 16-bit colour images are rejected, as are files that are not PNG. Transparency, gamma and
// colour-profile chunks are ignored: ids must come out exactly as stored.
// The result is in LATTICE order: index x + y * width with y = 0 the BOTTOM row of the image,
// so a layout appears in the simulation (and in its frames) the same way up as in the file.
// Throws std::runtime_error naming the file; only a regular file of at most 1 GiB is read
// (core/input_files.hpp). With expected_width > 0 the header's size is checked before any
// pixel is decoded: PngSizeMismatch (a runtime_error) when it differs.
struct PngSizeMismatch : std::runtime_error {
  using std::runtime_error::runtime_error;
};
std::vector<std::uint32_t> read_png_ids(const std::filesystem::path& path, int& width, int& height,
                                        int expected_width = 0, int expected_height = 0);

// The inverse of read_png_ids for RGB files: `ids` in lattice order (y = 0 at the bottom),
// each id stored as r << 16 | g << 8 | b. Throws std::invalid_argument if ids.size() !=
// width * height or an id does not fit in 24 bits.
RgbImage encode_ids_rgb(int width, int height, std::span<const CellId> ids);

}  // namespace cellmatrix
