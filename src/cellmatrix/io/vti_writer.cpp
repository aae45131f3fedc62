#include "cellmatrix/io/vti_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <unordered_set>

#include "cellmatrix/io/atomic_file.hpp"
#include "cellmatrix/io/base64.hpp"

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

template <typename T>
void append_data_array(const VtiField& field, std::span<const T> values, int width,
                       VtiEncoding encoding, Buffer& out) {
  bool base64 = encoding == VtiEncoding::kBase64;
  if constexpr (std::is_same_v<T, double>) {
    base64 = base64 ||
             !std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
  }
  out.append(std::string_view("        <DataArray type=\""));
  out.append(vtk_type_name<T>());
  out.append(std::string_view("\" Name=\""));
  append_xml_escaped(field.name, out);
  fmt::format_to(fmt::appender(out), "\" NumberOfComponents=\"{}\" format=\"{}\">\n",
                 field.components, base64 ? "binary" : "ascii");
  if (base64) {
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
    const std::size_t per_line = static_cast<std::size_t>(width) * field.components;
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
    if (size != sites * static_cast<std::size_t>(field.components)) {
      throw std::invalid_argument(
          fmt::format("vti: field '{}' has {} values, expected {} ({}x{}x{})", field.name, size,
                      sites * field.components, width, height, field.components));
    }
  }

  Buffer out;
  out.append(
      std::string_view("<?xml version=\"1.0\"?>\n"
                       "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
                       "header_type=\"UInt64\">\n"));
  fmt::format_to(fmt::appender(out),
                 "  <ImageData WholeExtent=\"0 {0} 0 {1} 0 0\" Origin=\"0 0 0\" "
                 "Spacing=\"{2} {2} {2}\">\n"
                 "    <Piece Extent=\"0 {0} 0 {1} 0 0\">\n"
                 "      <CellData>\n",
                 width, height, spacing_um);
  for (const VtiField& field : fields) {
    std::visit([&](const auto& span) { append_data_array(field, span, width, encoding, out); },
               field.data);
  }
  out.append(
      std::string_view("      </CellData>\n"
                       "    </Piece>\n"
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

}  // namespace cellmatrix
