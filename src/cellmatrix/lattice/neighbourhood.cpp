#include "cellmatrix/lattice/neighbourhood.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace cellmatrix {
namespace {

// Sorted by (distance, angle) so that the order of offsets is deterministic and every
// stencil lists an offset and its mirror image.
std::vector<Offset> offsets_within(int max_squared_distance) {
  const int reach = static_cast<int>(std::floor(std::sqrt(max_squared_distance)));
  std::vector<Offset> offsets;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int d2 = dx * dx + dy * dy;
      if (d2 > 0 && d2 <= max_squared_distance) offsets.push_back({dx, dy});
    }
  }
  std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& a, const Offset& b) {
    const int da = a.dx * a.dx + a.dy * a.dy;
    const int db = b.dx * b.dx + b.dy * b.dy;
    if (da != db) return da < db;
    return std::atan2(a.dy, a.dx) < std::atan2(b.dy, b.dx);
  });
  return offsets;
}

}  // namespace

int squared_distance_of_shell(int order) {
  if (order < 1) throw std::invalid_argument("neighbourhood order must be >= 1");
  std::set<int> shells;
  for (int dy = 0; dy <= order + 1; ++dy) {
    for (int dx = 0; dx <= order + 1; ++dx) {
      if (dx + dy > 0) shells.insert(dx * dx + dy * dy);
    }
  }
  auto it = shells.begin();
  std::advance(it, order - 1);
  return *it;
}

Neighbourhood::Neighbourhood(std::vector<Offset> offsets, std::string description)
    : offsets_(std::move(offsets)), description_(std::move(description)) {
  for (const Offset& o : offsets_) reach_ = std::max({reach_, std::abs(o.dx), std::abs(o.dy)});
}

Neighbourhood Neighbourhood::of_order(int order) {
  if (order < 1 || order > kMaxOrder) {
    throw std::invalid_argument("neighbourhood order must be in [1, 10]");
  }
  return Neighbourhood(offsets_within(squared_distance_of_shell(order)),
                       "order " + std::to_string(order));
}

Neighbourhood Neighbourhood::disc(double radius) {
  if (!(radius >= 1.0)) throw std::invalid_argument("disc radius must be >= 1");
  const int max_d2 = static_cast<int>(std::floor(radius * radius + 1e-9));
  char text[64];
  std::snprintf(text, sizeof text, "disc r=%g", radius);
  return Neighbourhood(offsets_within(max_d2), text);
}

}  // namespace cellmatrix
