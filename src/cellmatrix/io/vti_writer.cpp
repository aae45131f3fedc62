#include "cellmatrix/io/vti_writer.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <unordered_set>

#include "cellmatrix/io/atomic_file.hpp"
#include "cellmatrix/io/base64.hpp"
#include "cellmatrix/io/mcs_files.hpp"

namespace cellmatrix {
namespace {

using Buffer = fmt::memory_buffer;

void append_xml_escaped(std::string_view text, Buffer& out) {
  for (const char c : text) {
    switch (c) {
      case '&':
        out.append(std::string_view("&amp;"));
        break;
      case '<':
        out.append(std::string_view("&lt;"));
        break;
      case '>':
        out.append(std::string_view("&gt;"));
        break;
      case '"':
        out.append(std::string_view("&quot;"));
        break;
      default:
        out.push_back(c);
    }
  }
}

template <typename T>
constexpr std::string_view vtk_type_name() {
  if constexpr (std::is_same_v<T, std::uint32_t>) {
    return "UInt32";
  } else {
    return "Float64";
  }
}

// The values as little-endian bytes.
template <typename T>
std::vector<std::uint8_t> little_endian_bytes(std::span<const T> values) {
  std::vector<std::uint8_t> bytes;
  bytes.reserve(values.size() * sizeof(T));
  for (const T v : values) {
    std::uint64_t word = 0;
    if constexpr (std::is_same_v<T, double>) {
      word = std::bit_cast<std::uint64_t>(v);
    } else {
      word = v;
    }
    for (std::size_t k = 0; k < sizeof(T); ++k) {
      bytes.push_back(static_cast<std::uint8_t>(word >> (8 * k)));
    }
  }
  return bytes;
}

// VTK's compressed layout: the header and the concatenated zlib blocks, each base64-encoded
// on its own (VTK decodes the header first to learn the block sizes).
void append_zlib_blocks(const std::vector<std::uint8_t>& raw, Buffer& out) {
  constexpr std::size_t kBlock = 32768;
  const std::size_t blocks = (raw.size() + kBlock - 1) / kBlock;
  std::vector<std::uint64_t> header{blocks, kBlock, raw.size() % kBlock};
  std::vector<std::uint8_t> compressed;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t size = std::min(kBlock, raw.size() - b * kBlock);
    uLongf length = compressBound(static_cast<uLong>(size));
    const std::size_t at = compressed.size();
    compressed.resize(at + length);
    if (compress2(compressed.data() + at, &length, raw.data() + b * kBlock,
                  static_cast<uLong>(size), Z_DEFAULT_COMPRESSION) != Z_OK) {
      throw std::runtime_error("vti: zlib compression failed");
    }
    compressed.resize(at + length);
    header.push_back(length);
  }
  Base64Encoder<Buffer> head(out);
  for (const std::uint64_t h : header) head.add_u64(h);
  head.finish();
  Base64Encoder<Buffer> body(out);
  for (const std::uint8_t byte : compressed) body.add(byte);
  body.finish();
}

template <typename T>
void append_data_array(const VtiField& field, std::span<const T> values, int row_length,
                       VtiEncoding encoding, Buffer& out) {
  bool base64 = encoding == VtiEncoding::kBase64;
  if constexpr (std::is_same_v<T, double>) {
    base64 = base64 || (encoding == VtiEncoding::kAscii &&
                        !std::all_of(values.begin(), values.end(),
                                     [](double v) { return std::isfinite(v); }));
  }
  const bool zlib = encoding == VtiEncoding::kZlib;
  out.append(std::string_view("        <DataArray type=\""));
  out.append(vtk_type_name<T>());
  out.append(std::string_view("\" Name=\""));
  append_xml_escaped(field.name, out);
  fmt::format_to(fmt::appender(out), "\" NumberOfComponents=\"{}\" format=\"{}\">\n",
                 field.components, base64 || zlib ? "binary" : "ascii");
  if (zlib) {
    out.append(std::string_view("          "));
    append_zlib_blocks(little_endian_bytes(values), out);
    out.push_back('\n');
  } else if (base64) {
    out.append(std::string_view("          "));
    Base64Encoder<Buffer> encoder(out);
    encoder.add_u64(static_cast<std::uint64_t>(values.size()) * sizeof(T));
    for (const T v : values) {
      if constexpr (std::is_same_v<T, double>) {
        encoder.add_u64(std::bit_cast<std::uint64_t>(v));
      } else {
        encoder.add_u32(v);
      }
    }
    encoder.finish();
    out.push_back('\n');
  } else {
    // One lattice row per line keeps the file readable and diffable.
    const std::size_t per_line = static_cast<std::size_t>(row_length) * field.components;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i % per_line == 0) out.append(std::string_view("          "));
      fmt::format_to(fmt::appender(out), "{}", values[i]);
      out.push_back((i + 1) % per_line == 0 ? '\n' : ' ');
    }
  }
  out.append(std::string_view("        </DataArray>\n"));
}

}  // namespace

std::string vti_document(int width, int height, double spacing_um,
                         const std::vector<VtiField>& fields, VtiEncoding encoding) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument(fmt::format("vti: bad lattice size {}x{}", width, height));
  }
  if (!(spacing_um > 0) || !std::isfinite(spacing_um)) {
    throw std::invalid_argument(fmt::format("vti: bad spacing {}", spacing_um));
  }
  const std::size_t sites = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t nodes =
      static_cast<std::size_t>(width + 1) * static_cast<std::size_t>(height + 1);
  std::unordered_set<std::string_view> names;
  for (const VtiField& field : fields) {
    if (field.name.empty()) throw std::invalid_argument("vti: field without a name");
    if (!names.insert(field.name).second) {
      throw std::invalid_argument(fmt::format("vti: duplicate field '{}'", field.name));
    }
    if (field.components < 1) {
      throw std::invalid_argument(
          fmt::format("vti: field '{}' has {} components", field.name, field.components));
    }
    const std::size_t size = std::visit([](const auto& span) { return span.size(); }, field.data);
    const std::size_t tuples = field.point_data ? nodes : sites;
    if (size != tuples * static_cast<std::size_t>(field.components)) {
      throw std::invalid_argument(
          fmt::format("vti: field '{}' has {} values, expected {} ({}x{}x{})", field.name, size,
                      tuples * field.components, width + (field.point_data ? 1 : 0),
                      height + (field.point_data ? 1 : 0), field.components));
    }
  }

  Buffer out;
  out.append(
      std::string_view("<?xml version=\"1.0\"?>\n"
                       "<VTKFile type=\"ImageData\" version=\"1.0\" "
                       "byte_order=\"LittleEndian\" header_type=\"UInt64\""));
  if (encoding == VtiEncoding::kZlib) {
    out.append(std::string_view(" compressor=\"vtkZLibDataCompressor\""));
  }
  fmt::format_to(fmt::appender(out),
                 ">\n"
                 "  <ImageData WholeExtent=\"0 {0} 0 {1} 0 0\" Origin=\"0 0 0\" "
                 "Spacing=\"{2} {2} {2}\">\n"
                 "    <Piece Extent=\"0 {0} 0 {1} 0 0\">\n",
                 width, height, spacing_um);
  // Point data first (VTK's order), then the cell data.
  for (const bool points : {true, false}) {
    const bool any = std::any_of(fields.begin(), fields.end(),
                                 [&](const VtiField& f) { return f.point_data == points; });
    if (!any && points) continue;
    out.append(points ? std::string_view("      <PointData>\n")
                      : std::string_view("      <CellData>\n"));
    for (const VtiField& field : fields) {
      if (field.point_data != points) continue;
      const int row = points ? width + 1 : width;
      std::visit([&](const auto& span) { append_data_array(field, span, row, encoding, out); },
                 field.data);
    }
    out.append(points ? std::string_view("      </PointData>\n")
                      : std::string_view("      </CellData>\n"));
  }
  out.append(
      std::string_view("    </Piece>\n"
                       "  </ImageData>\n"
                       "</VTKFile>\n"));
  return fmt::to_string(out);
}

void write_vti_atomically(const std::filesystem::path& path, int width, int height,
                          double spacing_um, const std::vector<VtiField>& fields,
                          VtiEncoding encoding) {
  std::string document;
  try {
    document = vti_document(width, height, spacing_um, fields, encoding);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(fmt::format("cannot write '{}': {}", path.string(), error.what()));
  }
  write_file_atomically(path, document);
}

VtiEncoding vti_encoding_from(std::string_view name) {
  if (name == "ascii") return VtiEncoding::kAscii;
  if (name == "base64") return VtiEncoding::kBase64;
  if (name == "zlib") return VtiEncoding::kZlib;
  throw std::invalid_argument(fmt::format("unknown VTI encoding '{}'", name));
}

void write_pvd_series(const std::filesystem::path& directory) {
  Buffer out;
  out.append(
      std::string_view("<?xml version=\"1.0\"?>\n"
                       "<VTKFile type=\"Collection\" version=\"1.0\" "
                       "byte_order=\"LittleEndian\">\n"
                       "  <Collection>\n"));
  const std::string folder = directory.filename().string();
  for (const auto& [mcs, path] : files_by_mcs(directory, "vti")) {
    fmt::format_to(fmt::appender(out), "    <DataSet timestep=\"{}\" part=\"0\" file=\"", mcs);
    append_xml_escaped(folder + "/" + path.filename().string(), out);
    out.append(std::string_view("\"/>\n"));
  }
  out.append(std::string_view("  </Collection>\n</VTKFile>\n"));
  std::filesystem::path pvd = directory;
  pvd += ".pvd";
  write_file_atomically(pvd, fmt::to_string(out));
}

}  // namespace cellmatrix
