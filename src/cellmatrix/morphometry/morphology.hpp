// Binary morphology (thesis §3.5: closing with a line; §6.4.4/§6.5.1: openings with discs).
//
// Conventions (those of MATLAB's imdilate/imerode, which the thesis's analysis used): the
// dilation A ⊕ B = {p : p − b ∈ A for some b ∈ B} treats pixels outside the image as
// background, the erosion A ⊖ B = {p : p + b ∈ A for every b ∈ B} as foreground, so that
// neither closing nor opening creates artefacts at the image border. Closing A • B =
// (A ⊕ B) ⊖ B, opening A ∘ B = (A ⊖ B) ⊕ B. Every structuring element here is symmetric
// (B = −B), so reflection conventions do not matter.
#pragma once

#include <cstdint>
#include <vector>

#include "cellmatrix/morphometry/image.hpp"

namespace cellmatrix::morphometry {

struct PixelOffset {
  int dx = 0;
  int dy = 0;
  friend bool operator==(const PixelOffset&, const PixelOffset&) = default;
};

using StructuringElement = std::vector<PixelOffset>;

// A line of `length` (odd) pixels through the origin at angle_deg counter-clockwise from +x:
// offsets round(k·(cos a, sin a)), k = −(length−1)/2 … (length−1)/2 (rounded half away from
// zero, so the line is symmetric), duplicates removed.
StructuringElement line_element(int length, double angle_deg);
// The disc B^r = {(x, y) ∈ Z² : x² + y² ≤ r²} (§6.4.4 prints "≤ r", a typo for r²).
StructuringElement disc_element(int radius);

BinaryImage dilate(const BinaryImage& image, const StructuringElement& element);
BinaryImage erode(const BinaryImage& image, const StructuringElement& element);
BinaryImage close(const BinaryImage& image, const StructuringElement& element);
BinaryImage open(const BinaryImage& image, const StructuringElement& element);

// Squared Euclidean distance from every pixel to the nearest pixel whose value is `target`
// (exact; the separable lower-envelope algorithm of Felzenszwalb & Huttenlocher, 2012).
// Pixels outside the image never count; with no target pixel at all every distance is
// kNoTarget.
inline constexpr std::int64_t kNoTarget = INT64_MAX;
std::vector<std::int64_t> squared_distance_to(const BinaryImage& image, bool target);

// A ∘ B^r, computed exactly from two distance transforms instead of r² shifts:
// p ∈ A ⊖ B^r ⇔ the nearest background pixel is farther than r, and
// p ∈ E ⊕ B^r ⇔ some pixel of E is within r.
BinaryImage open_with_disc(const BinaryImage& image, int radius);
// M_A(r) = |A ∘ B^r| for r = 0 … max_radius (the granulometry of §6.5.1; M_A(0) = |A|).
std::vector<std::int64_t> opening_areas(const BinaryImage& image, int max_radius);

}  // namespace cellmatrix::morphometry
