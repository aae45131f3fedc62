// Reads back the .vti files of vti_writer.hpp (lattice/, fields/, substrate/ of a run folder),
// for `cellmatrix analyze`.
//
// Only what the writer produces is accepted: VTK XML ImageData, version 1.0, little-endian,
// one Piece covering WholeExtent "0 width 0 height 0 0", equal spacing along x and y, and
// CellData (and optionally PointData) of DataArrays with type UInt32 or Float64, any
// NumberOfComponents, format "ascii" (whitespace-separated numbers) or "binary" (base64 of a
// UInt64 byte count, then the values, little-endian; or, in a file with
// compressor="vtkZLibDataCompressor", VTK's zlib blocks). Anything else (another VTK layout, a
// truncated file, a wrong number of values, bad base64) is a VtiReadError whose message starts with
// the file name and the line. The XML itself is parsed by pugixml (Debian libpugixml-dev).
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace cellmatrix {

class VtiReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct VtiArray {
  std::string name;
  int components = 1;
  // width * height * components values in lattice order (x + y·width, tuple components
  // adjacent), as VtiField holds them.
  std::variant<std::vector<std::uint32_t>, std::vector<double>> values;
  // Point data: (width + 1) × (height + 1) tuples on the nodes, index i + j·(width + 1).
  bool point_data = false;
};

struct VtiImage {
  int width = 0;
  int height = 0;
  double spacing_um = 0.0;
  std::vector<VtiArray> arrays;  // in file order

  // The array called `name`, or nullptr.
  const VtiArray* find(std::string_view name) const;
};

// `source` names the text in error messages (normally the file name).
VtiImage parse_vti(std::string_view text, const std::string& source);
// Reads and parses `path`; VtiReadError naming the path when it cannot be read or is malformed.
VtiImage read_vti(const std::filesystem::path& path);

}  // namespace cellmatrix
