#include "cellmatrix/morphometry/image.hpp"

#include <algorithm>
#include <array>
#include <queue>

namespace cellmatrix::morphometry {

namespace {

struct Step {
  int dx;
  int dy;
};

constexpr std::array<Step, 8> kMooreSteps{
    {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}}};

std::size_t step_count(Adjacency adjacency) {
  return adjacency == Adjacency::kFour ? 4 : 8;
}

// Labels the component that contains (x0, y0) with `index`; returns its size.
std::int64_t flood(const BinaryImage& image, Adjacency adjacency, int x0, int y0,
                   std::int32_t index, std::vector<std::int32_t>& label) {
  const int w = image.width();
  std::queue<std::pair<int, int>> pending;
  pending.emplace(x0, y0);
  label[static_cast<std::size_t>(x0 + y0 * w)] = index;
  std::int64_t size = 0;
  while (!pending.empty()) {
    const auto [x, y] = pending.front();
    pending.pop();
    ++size;
    for (std::size_t s = 0; s < step_count(adjacency); ++s) {
      const int nx = x + kMooreSteps[s].dx;
      const int ny = y + kMooreSteps[s].dy;
      if (!image.at_or(nx, ny, false)) continue;
      std::int32_t& l = label[static_cast<std::size_t>(nx + ny * w)];
      if (l >= 0) continue;
      l = index;
      pending.emplace(nx, ny);
    }
  }
  return size;
}

}  // namespace

std::int64_t BinaryImage::count() const {
  return std::count(pixels_.begin(), pixels_.end(), std::uint8_t{1});
}

BinaryImage tissue_mask(const Lattice& lattice) {
  BinaryImage image(lattice.width(), lattice.height());
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) image.set(x, y, lattice.at(x, y) != kMediumCell);
  }
  return image;
}

BinaryImage cell_mask(const Lattice& lattice, CellId cell) {
  BinaryImage image(lattice.width(), lattice.height());
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) image.set(x, y, lattice.at(x, y) == cell);
  }
  return image;
}

ComponentLabels label_components(const BinaryImage& image, Adjacency adjacency) {
  ComponentLabels out;
  out.label.assign(image.pixels().size(), -1);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (!image.at(x, y) || out.label[static_cast<std::size_t>(x + y * image.width())] >= 0) {
        continue;
      }
      const auto index = static_cast<std::int32_t>(out.sizes.size());
      out.sizes.push_back(flood(image, adjacency, x, y, index, out.label));
    }
  }
  return out;
}

BinaryImage component_mask(const BinaryImage& image, const ComponentLabels& labels,
                           std::int32_t index) {
  BinaryImage out(image.width(), image.height());
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      out.set(x, y, labels.label[static_cast<std::size_t>(x + y * image.width())] == index);
    }
  }
  return out;
}

BinaryImage largest_component(const BinaryImage& image, Adjacency adjacency) {
  const ComponentLabels labels = label_components(image, adjacency);
  if (labels.sizes.empty()) return BinaryImage(image.width(), image.height());
  const auto largest = std::max_element(labels.sizes.begin(), labels.sizes.end());
  return component_mask(image, labels, static_cast<std::int32_t>(largest - labels.sizes.begin()));
}

}  // namespace cellmatrix::morphometry
