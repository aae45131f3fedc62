#include "cellmatrix/morphometry/morphology.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cellmatrix::morphometry {

namespace {

// Squared distances along one line: d[q] = min_j (q − j)² + f[j], with kNoTarget as +∞
// (Felzenszwalb & Huttenlocher, "Distance transforms of sampled functions", 2012): the lower
// envelope of the parabolas rooted at the finite f[j], then one pass to read it off.
// vertex[k]: root of the k-th envelope parabola; boundary[k]: where it starts to be lowest.
double crossing(const std::vector<std::int64_t>& f, int p, int q) {
  const auto height = [&](int j) { return static_cast<double>(f[j] + std::int64_t{j} * j); };
  return (height(q) - height(p)) / (2.0 * (q - p));
}

void distance_1d(const std::vector<std::int64_t>& f, std::vector<std::int64_t>& d,
                 std::vector<int>& vertex, std::vector<double>& boundary) {
  const int n = static_cast<int>(f.size());
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kNoTarget) continue;
    double s = -INFINITY;
    while (k >= 0) {
      s = crossing(f, vertex[k], q);
      if (s > boundary[k]) break;
      --k;
      s = -INFINITY;
    }
    ++k;
    vertex[k] = q;
    boundary[k] = s;
  }
  if (k < 0) {
    std::fill(d.begin(), d.end(), kNoTarget);
    return;
  }
  boundary[k + 1] = INFINITY;
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (boundary[j + 1] < q) ++j;
    const std::int64_t dq = q - vertex[j];
    d[q] = dq * dq + f[vertex[j]];
  }
}

}  // namespace

StructuringElement line_element(int length, double angle_deg) {
  if (length < 1 || length % 2 == 0) throw std::invalid_argument("line length must be odd");
  const double a = angle_deg * std::numbers::pi / 180.0;
  StructuringElement element;
  const int half = (length - 1) / 2;
  for (int k = -half; k <= half; ++k) {
    const PixelOffset o{static_cast<int>(std::lround(k * std::cos(a))),
                        static_cast<int>(std::lround(k * std::sin(a)))};
    if (std::find(element.begin(), element.end(), o) == element.end()) element.push_back(o);
  }
  return element;
}

StructuringElement disc_element(int radius) {
  StructuringElement element;
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      if (dx * dx + dy * dy <= radius * radius) element.push_back({dx, dy});
    }
  }
  return element;
}

BinaryImage dilate(const BinaryImage& image, const StructuringElement& element) {
  BinaryImage out(image.width(), image.height());
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const bool hit = std::any_of(element.begin(), element.end(), [&](const PixelOffset& o) {
        return image.at_or(x - o.dx, y - o.dy, false);
      });
      out.set(x, y, hit);
    }
  }
  return out;
}

BinaryImage erode(const BinaryImage& image, const StructuringElement& element) {
  BinaryImage out(image.width(), image.height());
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const bool all = std::all_of(element.begin(), element.end(), [&](const PixelOffset& o) {
        return image.at_or(x + o.dx, y + o.dy, true);
      });
      out.set(x, y, all);
    }
  }
  return out;
}

BinaryImage close(const BinaryImage& image, const StructuringElement& element) {
  return erode(dilate(image, element), element);
}

BinaryImage open(const BinaryImage& image, const StructuringElement& element) {
  return dilate(erode(image, element), element);
}

std::vector<std::int64_t> squared_distance_to(const BinaryImage& image, bool target) {
  const int w = image.width();
  const int h = image.height();
  std::vector<std::int64_t> dist(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < dist.size(); ++i) {
    dist[i] = (image.pixels()[i] != 0) == target ? 0 : kNoTarget;
  }
  const int n = std::max(w, h);
  std::vector<int> vertex(static_cast<std::size_t>(n));
  std::vector<double> boundary(static_cast<std::size_t>(n) + 1);
  // Columns first, then rows (the transform is separable).
  std::vector<std::int64_t> line(static_cast<std::size_t>(h)), out(line.size());
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h; ++y) line[y] = dist[static_cast<std::size_t>(x + y * w)];
    distance_1d(line, out, vertex, boundary);
    for (int y = 0; y < h; ++y) dist[static_cast<std::size_t>(x + y * w)] = out[y];
  }
  line.resize(static_cast<std::size_t>(w));
  out.resize(line.size());
  for (int y = 0; y < h; ++y) {
    std::copy_n(dist.begin() + static_cast<std::ptrdiff_t>(y) * w, w, line.begin());
    distance_1d(line, out, vertex, boundary);
    std::copy(out.begin(), out.end(), dist.begin() + static_cast<std::ptrdiff_t>(y) * w);
  }
  return dist;
}

BinaryImage open_with_disc(const BinaryImage& image, int radius) {
  const std::int64_t r2 = std::int64_t{radius} * radius;
  const std::vector<std::int64_t> to_background = squared_distance_to(image, false);
  BinaryImage eroded(image.width(), image.height());
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      eroded.set(x, y, image.at(x, y) && to_background[x + y * image.width()] > r2);
    }
  }
  const std::vector<std::int64_t> to_eroded = squared_distance_to(eroded, true);
  BinaryImage opened(image.width(), image.height());
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      opened.set(x, y, to_eroded[x + y * image.width()] <= r2);
    }
  }
  return opened;
}

std::vector<std::int64_t> opening_areas(const BinaryImage& image, int max_radius) {
  std::vector<std::int64_t> areas;
  for (int r = 0; r <= max_radius; ++r) areas.push_back(open_with_disc(image, r).count());
  return areas;
}

}  // namespace cellmatrix::morphometry
