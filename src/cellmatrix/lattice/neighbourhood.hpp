// Neighbourhood stencils: the sets of offsets (dx, dy) around a site.
//
// Order n (1 ≤ n ≤ 10) holds every site within the n-th smallest Euclidean distance, i.e.
// the first n distance shells d² ∈ {1, 2, 4, 5, 8, 9, 10, 13, 16, 17}: order 1 is von Neumann
// (4 sites), order 2 Moore (8), order 10 has 56 sites (the line-tension approximation of
// thesis ch. 4). A disc of radius r holds every offset with 0 < dx² + dy² ≤ r² (the original
// FA code's "order 10" is the disc r = 10, 316 sites, thesis §4.4.1).
#pragma once

#include <string>
#include <vector>

namespace cellmatrix {

struct Offset {
  int dx = 0;
  int dy = 0;
  friend bool operator==(const Offset&, const Offset&) = default;
};

class Neighbourhood {
 public:
  static constexpr int kMaxOrder = 10;

  static Neighbourhood of_order(int order);
  static Neighbourhood disc(double radius);

  const std::vector<Offset>& offsets() const { return offsets_; }
  int size() const { return static_cast<int>(offsets_.size()); }
  // Largest |dx| or |dy|: the halo width the lattice needs for this stencil.
  int reach() const { return reach_; }
  const std::string& description() const { return description_; }

 private:
  Neighbourhood(std::vector<Offset> offsets, std::string description);

  std::vector<Offset> offsets_;
  int reach_ = 0;
  std::string description_;
};

// Squared distance of the n-th shell (1-based): 1, 2, 4, 5, 8, 9, 10, 13, 16, 17, ...
int squared_distance_of_shell(int order);

}  // namespace cellmatrix
