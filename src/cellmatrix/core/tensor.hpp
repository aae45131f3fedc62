// Small value types for 2D mechanics: vectors, symmetric tensors and their principal values.
#pragma once

#include <algorithm>
#include <cmath>

namespace cellmatrix {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  Vec2& operator+=(const Vec2& o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  friend Vec2 operator+(Vec2 a, const Vec2& b) { return a += b; }
  friend Vec2 operator-(const Vec2& a, const Vec2& b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double s, const Vec2& v) { return {s * v.x, s * v.y}; }
  friend bool operator==(const Vec2&, const Vec2&) = default;
};

// Symmetric 2×2 tensor; for strains `xy` is the tensor component ε_xy (half the engineering
// shear γ_xy).
struct SymTensor2 {
  double xx = 0.0;
  double yy = 0.0;
  double xy = 0.0;
};

// Principal values and directions of a symmetric tensor, sorted: first ≥ second. (cos, sin) is
// the unit direction of the first; the second direction is perpendicular, (−sin, cos).
struct Principal {
  double first = 0.0;
  double second = 0.0;
  double cos = 1.0;
  double sin = 0.0;
};

inline Principal principal_of(const SymTensor2& t) {
  const double mean = 0.5 * (t.xx + t.yy);
  const double half_difference = 0.5 * (t.xx - t.yy);
  const double radius = std::sqrt(half_difference * half_difference + t.xy * t.xy);
  Principal p;
  p.first = mean + radius;
  p.second = mean - radius;
  if (radius > 0.0) {
    // Eigenvector of the first eigenvalue without trigonometry: (λ₁ − yy, xy) or
    // (xy, λ₁ − xx), whichever is longer (the other may vanish), normalised.
    const double ax = p.first - t.yy, ay = t.xy;
    const double bx = t.xy, by = p.first - t.xx;
    const double a2 = ax * ax + ay * ay, b2 = bx * bx + by * by;
    const double vx = a2 >= b2 ? ax : bx, vy = a2 >= b2 ? ay : by;
    const double inverse_length = 1.0 / std::sqrt(std::max(a2, b2));
    p.cos = vx * inverse_length;
    p.sin = vy * inverse_length;
    if (p.cos < 0.0 || (p.cos == 0.0 && p.sin < 0.0)) {  // canonical sign: angle in (−90°, 90°]
      p.cos = -p.cos;
      p.sin = -p.sin;
    }
  }
  return p;
}

}  // namespace cellmatrix
