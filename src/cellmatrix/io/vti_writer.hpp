// Lattice fields as VTK XML ImageData (.vti), for ParaView.
//
// One value (or tuple) per lattice site, stored as VTK CellData: the image has width × height
// cells (WholeExtent "0 width 0 height 0 0", i.e. (width + 1) × (height + 1) points), each a
// spacing_um square, with the origin at the lower-left corner of site (0, 0). Data are in
// lattice order (index x + y * width, y = 0 the bottom row), which is also VTK's order.
//
// A field may instead be point data (VtiField::point_data): (width + 1) × (height + 1) tuples
// on the nodes, index i + j·(width + 1), such as the substrate's nodal displacement.
//
// Encodings (VtiEncoding):
//   kZlib   (the default) binary, zlib-compressed in blocks of 32 KiB as VTK's
//           vtkZLibDataCompressor does (compressor="vtkZLibDataCompressor", UInt64 header
//           [blocks, block size, last partial block size, compressed sizes...] and the blocks,
//           each base64-encoded): ParaView reads it, files are a fraction of the size, values
//           exact, non-finite values intact;
//   kBase64 binary uncompressed (format="binary", a UInt64 byte count, then the values);
//   kAscii  numbers in fmt's shortest round-trip form, one lattice row per line (readable and
//           diffable). VTK's ASCII reader cannot parse nan or inf, so a double field holding
//           any non-finite value is written as kBase64.
// All three read back bit-exactly, and equal fields give byte-identical files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace cellmatrix {

struct VtiField {
  std::string name;
  // width * height * components values, tuple components adjacent (x0y0c0, x0y0c1, x1y0c0...).
  std::variant<std::span<const std::uint32_t>, std::span<const double>> data;
  int components = 1;       // e.g. 3 for a vector field ParaView can draw glyphs of
  bool point_data = false;  // on the (width + 1) × (height + 1) nodes instead of the sites
};

enum class VtiEncoding { kAscii, kBase64, kZlib };

// The .vti document as text. Throws std::invalid_argument for a non-positive size or spacing,
// a field of the wrong length, an empty or duplicate name, or components < 1.
std::string vti_document(int width, int height, double spacing_um,
                         const std::vector<VtiField>& fields,
                         VtiEncoding encoding = VtiEncoding::kZlib);

// vti_document + write_file_atomically (std::runtime_error naming the path on I/O failure).
void write_vti_atomically(const std::filesystem::path& path, int width, int height,
                          double spacing_um, const std::vector<VtiField>& fields,
                          VtiEncoding encoding = VtiEncoding::kZlib);

// "ascii" | "base64" | "zlib" (the [output] key vti_encoding) to the encoding;
// std::invalid_argument for another word.
VtiEncoding vti_encoding_from(std::string_view name);

// DIR.pvd beside the folder DIR of mcs_NNNNNN.vti files: a ParaView time series of every VTI
// in it (timestep = MCS), written atomically; rewritten after each new file.
void write_pvd_series(const std::filesystem::path& directory);

}  // namespace cellmatrix
