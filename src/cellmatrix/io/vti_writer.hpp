// Lattice fields as VTK XML ImageData (.vti), for ParaView.
//
// One value (or tuple) per lattice site, stored as VTK CellData: the image has width × height
// cells (WholeExtent "0 width 0 height 0 0", i.e. (width + 1) × (height + 1) points), each a
// spacing_um square, with the origin at the lower-left corner of site (0, 0). Data are in
// lattice order (index x + y * width, y = 0 the bottom row), which is also VTK's order.
//
// Values are written as ASCII, numbers in fmt's shortest round-trip form, so a field reads back
// bit-exactly and equal fields give byte-identical files. VTK's ASCII reader cannot parse nan
// or inf, though: a double field holding any non-finite value is therefore written base64
// encoded (format="binary", little-endian, UInt64 byte-count header), which ParaView reads
// with the non-finite values intact. VtiEncoding::kBase64 writes every field that way (files
// about half the size, and faster).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace cellmatrix {

struct VtiField {
  std::string name;
  // width * height * components values, tuple components adjacent (x0y0c0, x0y0c1, x1y0c0...).
  std::variant<std::span<const std::uint32_t>, std::span<const double>> data;
  int components = 1;  // e.g. 3 for a vector field ParaView can draw glyphs of
};

enum class VtiEncoding { kAscii, kBase64 };

// The .vti document as text. Throws std::invalid_argument for a non-positive size or spacing,
// a field of the wrong length, an empty or duplicate name, or components < 1.
std::string vti_document(int width, int height, double spacing_um,
                         const std::vector<VtiField>& fields,
                         VtiEncoding encoding = VtiEncoding::kAscii);

// vti_document + write_file_atomically (std::runtime_error naming the path on I/O failure).
void write_vti_atomically(const std::filesystem::path& path, int width, int height,
                          double spacing_um, const std::vector<VtiField>& fields,
                          VtiEncoding encoding = VtiEncoding::kAscii);

}  // namespace cellmatrix
