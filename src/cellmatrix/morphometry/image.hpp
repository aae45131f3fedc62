// Binary images over the lattice, the masks the tissue measures start from, and connected
// components (thesis §3.5 aggregates, §6.4.4 largest component).
//
// Pixel (x, y) of an image is site (x, y) of the lattice, with coordinates (x, y), y up (the
// convention of the cell centroids, eq. 2.11), stored row-major at x + y·width. Images are
// plain rectangles: a periodic lattice is analysed as an image cut open at its boundary, so a
// component that crosses a periodic boundary counts as two (the chapter 3 and 6 scenarios the
// tissue measures are for have walled lattices).
#pragma once

#include <cstdint>
#include <vector>

#include "cellmatrix/core/ids.hpp"
#include "cellmatrix/lattice/lattice.hpp"

namespace cellmatrix::morphometry {

class BinaryImage {
 public:
  BinaryImage() = default;
  BinaryImage(int width, int height)
      : width_(width), height_(height), pixels_(static_cast<std::size_t>(width) * height, 0) {}

  int width() const { return width_; }
  int height() const { return height_; }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  bool at(int x, int y) const { return pixels_[offset(x, y)] != 0; }
  // Pixels outside the image read as `outside`.
  bool at_or(int x, int y, bool outside) const { return contains(x, y) ? at(x, y) : outside; }
  void set(int x, int y, bool value) { pixels_[offset(x, y)] = value ? 1 : 0; }
  std::int64_t count() const;
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }
  friend bool operator==(const BinaryImage&, const BinaryImage&) = default;

 private:
  std::size_t offset(int x, int y) const {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(y) * width_;
  }
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> pixels_;
};

// The tissue: every site that holds a cell (σ > 0).
BinaryImage tissue_mask(const Lattice& lattice);
// The sites of one cell.
BinaryImage cell_mask(const Lattice& lattice, CellId cell);

enum class Adjacency { kFour, kEight };

struct ComponentLabels {
  std::vector<std::int32_t> label;  // per pixel (row-major): component index, or -1
  std::vector<std::int64_t> sizes;  // pixels per component, by index
};

// Connected components of the foreground (breadth-first labelling, components numbered in
// row-major order of their first pixel).
ComponentLabels label_components(const BinaryImage& image, Adjacency adjacency);
// The pixels of component `index`.
BinaryImage component_mask(const BinaryImage& image, const ComponentLabels& labels,
                           std::int32_t index);
// The largest component (the first of equal largest ones); an empty image if there is none.
BinaryImage largest_component(const BinaryImage& image, Adjacency adjacency);

}  // namespace cellmatrix::morphometry
