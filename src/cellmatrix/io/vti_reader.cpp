#include "cellmatrix/io/vti_reader.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <pugixml.hpp>
#include <system_error>
#include <type_traits>

#include "cellmatrix/io/base64.hpp"

namespace cellmatrix {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

// The whitespace-separated words of an attribute value such as "0 40 0 30 0 0".
std::vector<std::string_view> words(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_space(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !is_space(text[i])) ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
  return out;
}

template <typename T>
std::optional<T> number_from(std::string_view word) {
  T value{};
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

template <typename Word>
Word little_endian_at(const std::vector<std::uint8_t>& bytes, std::size_t at) {
  Word value = 0;
  for (std::size_t k = 0; k < sizeof(Word); ++k) value |= Word{bytes[at + k]} << (8 * k);
  return value;
}

// The XML is parsed by pugixml; this class checks that the tree is the writer's layout and
// decodes the arrays, reporting problems with the line of the element they concern.
class VtiParser {
 public:
  VtiParser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  VtiImage parse() {
    const pugi::xml_parse_result parsed =
        document_.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!parsed) {
      const bool at_end = parsed.status == pugi::status_no_document_element ||
                          static_cast<std::size_t>(parsed.offset) + 1 >= text_.size();
      fail(static_cast<std::size_t>(parsed.offset),
           fmt::format("malformed XML: {}{}", parsed.description(),
                       at_end ? " (unexpected end of file: truncated?)" : ""));
    }
    const pugi::xml_node file = only_child(document_, "VTKFile", "the document");
    require_attribute(file, "type", "ImageData");
    require_attribute(file, "version", "1.0");
    require_attribute(file, "byte_order", "LittleEndian");
    require_attribute(file, "header_type", "UInt64");
    if (const pugi::xml_attribute c = file.attribute("compressor")) {
      if (std::string_view(c.value()) != "vtkZLibDataCompressor") {
        fail(file, fmt::format("<VTKFile> compressor=\"{}\" is not supported "
                               "(vtkZLibDataCompressor or none)",
                               c.value()));
      }
      compressed_ = true;
    }
    const pugi::xml_node image_node = only_child(file, "ImageData", "<VTKFile>");
    VtiImage image;
    read_extent(image_node, image);
    image.spacing_um = read_spacing(image_node);
    read_numbers<double>(image_node, "Origin", 3);
    const pugi::xml_node piece = only_child(image_node, "Piece", "<ImageData>");
    if (words(attribute(piece, "Extent")) != words(attribute(image_node, "WholeExtent"))) {
      fail(piece, "the Piece's Extent differs from the WholeExtent (one piece expected)");
    }
    const std::size_t sites =
        static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
    const std::size_t nodes =
        static_cast<std::size_t>(image.width + 1) * static_cast<std::size_t>(image.height + 1);
    if (!piece.child("CellData")) fail(piece, "expected <CellData> in <Piece>");
    for (const pugi::xml_node data : piece.children()) {
      if (data.type() == pugi::node_comment) continue;
      const std::string_view kind = data.name();
      if (data.type() != pugi::node_element || (kind != "CellData" && kind != "PointData")) {
        fail(data, "expected <CellData> or <PointData> in <Piece>");
      }
      const bool points = kind == "PointData";
      for (const pugi::xml_node array : data.children()) {
        if (array.type() != pugi::node_element || std::string_view(array.name()) != "DataArray") {
          fail(array, fmt::format("expected <DataArray> or </{}>", kind));
        }
        image.arrays.push_back(read_array(array, points ? nodes : sites, image));
        image.arrays.back().point_data = points;
      }
    }
    return image;
  }

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    const std::size_t at = std::min(offset, text_.size());
    const auto line =
        1 + std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    throw VtiReadError(fmt::format("{}:{}: {}", source_, line, message));
  }

  [[noreturn]] void fail(const pugi::xml_node& node, const std::string& message) const {
    fail(static_cast<std::size_t>(std::max<std::ptrdiff_t>(node.offset_debug(), 0)), message);
  }

  // The one element child of `parent`, which must be called `name`; comments and the
  // declaration are skipped, anything else (a second element, text) is an error.
  pugi::xml_node only_child(const pugi::xml_node& parent, std::string_view name,
                            std::string_view where) const {
    pugi::xml_node found;
    for (const pugi::xml_node child : parent.children()) {
      if (child.type() == pugi::node_declaration || child.type() == pugi::node_comment) continue;
      if (found) {
        fail(child,
             parent.type() == pugi::node_document
                 ? std::string("unexpected text after </VTKFile>")
                 : fmt::format("{} has more than one child (expected <{}> alone)", where, name));
      }
      if (child.type() != pugi::node_element || std::string_view(child.name()) != name) {
        fail(child.type() == pugi::node_element ? child : parent,
             fmt::format("expected <{}> in {}", name, where));
      }
      found = child;
    }
    if (!found) fail(parent, fmt::format("expected <{}> in {}", name, where));
    return found;
  }

  std::string_view attribute(const pugi::xml_node& node, std::string_view key) const {
    const pugi::xml_attribute a = node.attribute(std::string(key).c_str());
    if (!a) fail(node, fmt::format("<{}> has no {} attribute", node.name(), key));
    return a.value();
  }

  void require_attribute(const pugi::xml_node& node, std::string_view key,
                         std::string_view expected) const {
    if (attribute(node, key) != expected) {
      fail(node, fmt::format("<{}> {}=\"{}\" is not supported (expected \"{}\")", node.name(), key,
                             attribute(node, key), expected));
    }
  }

  template <typename T>
  std::vector<T> read_numbers(const pugi::xml_node& node, std::string_view key,
                              std::size_t count) const {
    std::vector<T> out;
    for (const std::string_view w : words(attribute(node, key))) {
      const std::optional<T> v = number_from<T>(w);
      if (!v) fail(node, fmt::format("<{}> {}: '{}' is not a number", node.name(), key, w));
      out.push_back(*v);
    }
    if (out.size() != count) {
      fail(node, fmt::format("<{}> {} must have {} numbers", node.name(), key, count));
    }
    return out;
  }

  // WholeExtent "0 width 0 height 0 0": cell data on a width × height image.
  void read_extent(const pugi::xml_node& node, VtiImage& image) const {
    const std::vector<int> e = read_numbers<int>(node, "WholeExtent", 6);
    if (e[0] != 0 || e[2] != 0 || e[4] != 0 || e[5] != 0 || e[1] < 1 || e[3] < 1) {
      fail(node, fmt::format("WholeExtent \"{}\" is not \"0 width 0 height 0 0\"",
                             attribute(node, "WholeExtent")));
    }
    image.width = e[1];
    image.height = e[3];
  }

  double read_spacing(const pugi::xml_node& node) const {
    const std::vector<double> s = read_numbers<double>(node, "Spacing", 3);
    if (!(s[0] > 0) || !std::isfinite(s[0]) || s[1] != s[0]) {
      fail(node, "Spacing must be positive and equal along x and y");
    }
    return s[0];
  }

  // The text of a DataArray, which may hold nothing else.
  std::string_view array_text(const pugi::xml_node& node, const std::string& name) const {
    std::string_view content;
    for (const pugi::xml_node child : node.children()) {
      if (child.type() == pugi::node_comment) continue;
      if (child.type() != pugi::node_pcdata || !content.empty()) {
        fail(node, "DataArray '" + name + "' holds more than its values");
      }
      content = child.value();
    }
    if (content.empty()) fail(node, "DataArray '" + name + "' has no values");
    return content;
  }

  VtiArray read_array(const pugi::xml_node& node, std::size_t sites, const VtiImage& image) const {
    VtiArray array;
    array.name = attribute(node, "Name");
    const std::optional<int> components = number_from<int>(attribute(node, "NumberOfComponents"));
    if (!components || *components < 1) fail(node, "bad NumberOfComponents");
    array.components = *components;
    const std::string_view type = attribute(node, "type");
    const std::string_view format = attribute(node, "format");
    if (format != "ascii" && format != "binary") {
      fail(node, fmt::format("DataArray '{}': format \"{}\" is not supported (ascii or binary)",
                             array.name, format));
    }
    const std::size_t count = sites * static_cast<std::size_t>(array.components);
    const std::string_view content = array_text(node, array.name);
    if (type == "UInt32") {
      array.values = values<std::uint32_t>(node, array.name, content, format, count);
    } else if (type == "Float64") {
      array.values = values<double>(node, array.name, content, format, count);
    } else {
      fail(node, fmt::format("DataArray '{}': type \"{}\" is not supported (UInt32 or Float64)",
                             array.name, type));
    }
    if (image.find(array.name) != nullptr) fail(node, "DataArray '" + array.name + "' given twice");
    return array;
  }

  template <typename T>
  std::vector<T> values(const pugi::xml_node& node, const std::string& name,
                        std::string_view content, std::string_view format,
                        std::size_t count) const {
    std::vector<T> out = format == "ascii" ? ascii_values<T>(node, name, content)
                         : compressed_     ? from_bytes<T>(zlib_bytes(node, name, content))
                                           : binary_values<T>(node, name, content);
    if (out.size() != count) {
      fail(node, fmt::format("DataArray '{}' has {} values, expected {}", name, out.size(), count));
    }
    return out;
  }

  template <typename T>
  std::vector<T> ascii_values(const pugi::xml_node& node, const std::string& name,
                              std::string_view content) const {
    std::vector<T> out;
    for (const std::string_view w : words(content)) {
      const std::optional<T> v = number_from<T>(w);
      if (!v) {
        fail(node,
             fmt::format("DataArray '{}': '{}' is not a{}", name, w,
                         std::is_same_v<T, double> ? " number" : "n unsigned 32-bit integer"));
      }
      out.push_back(*v);
    }
    return out;
  }

  template <typename T>
  std::vector<T> binary_values(const pugi::xml_node& node, const std::string& name,
                               std::string_view content) const {
    const std::vector<std::string_view> parts = words(content);
    if (parts.size() != 1) fail(node, "DataArray '" + name + "': expected one base64 block");
    const std::optional<std::vector<std::uint8_t>> bytes = decode_base64(parts[0]);
    if (!bytes) fail(node, "DataArray '" + name + "': malformed base64");
    if (bytes->size() < sizeof(std::uint64_t)) {
      fail(node, "DataArray '" + name + "': no byte-count header");
    }
    const auto stated = little_endian_at<std::uint64_t>(*bytes, 0);
    const std::size_t present = bytes->size() - sizeof(std::uint64_t);
    if (stated != present || present % sizeof(T) != 0) {
      fail(node, fmt::format("DataArray '{}': the header says {} bytes, the data has {}", name,
                             stated, present));
    }
    std::vector<T> out(present / sizeof(T));
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::size_t at = sizeof(std::uint64_t) + i * sizeof(T);
      if constexpr (std::is_same_v<T, double>) {
        out[i] = std::bit_cast<double>(little_endian_at<std::uint64_t>(*bytes, at));
      } else {
        out[i] = little_endian_at<std::uint32_t>(*bytes, at);
      }
    }
    return out;
  }

  template <typename T>
  static std::vector<T> from_bytes(const std::vector<std::uint8_t>& bytes) {
    std::vector<T> out(bytes.size() / sizeof(T));
    for (std::size_t i = 0; i < out.size(); ++i) {
      if constexpr (std::is_same_v<T, double>) {
        out[i] = std::bit_cast<double>(little_endian_at<std::uint64_t>(bytes, i * sizeof(T)));
      } else {
        out[i] = little_endian_at<std::uint32_t>(bytes, i * sizeof(T));
      }
    }
    return out;
  }

  // VTK's zlib layout (vti_writer.hpp): a base64 header [blocks, block size, last partial
  // block size, compressed sizes...], then the base64 of the blocks; the inflated bytes.
  std::vector<std::uint8_t> zlib_bytes(const pugi::xml_node& node, const std::string& name,
                                       std::string_view content) const {
    const std::vector<std::string_view> parts = words(content);
    if (parts.size() != 1) fail(node, "DataArray '" + name + "': expected one base64 block");
    const std::string_view text = parts[0];
    const auto decode = [&](std::string_view piece) {
      std::optional<std::vector<std::uint8_t>> bytes = decode_base64(piece);
      if (!bytes) fail(node, "DataArray '" + name + "': malformed base64");
      return *bytes;
    };
    const auto header_chars = [](std::size_t words64) { return 4 * ((8 * words64 + 2) / 3); };
    if (text.size() < header_chars(3)) fail(node, "DataArray '" + name + "': no zlib header");
    const std::uint64_t blocks = little_endian_at<std::uint64_t>(decode(text.substr(0, 32)), 0);
    if (blocks > text.size() || header_chars(3 + blocks) > text.size()) {
      fail(node, "DataArray '" + name + "': truncated zlib header");
    }
    const std::vector<std::uint8_t> header = decode(text.substr(0, header_chars(3 + blocks)));
    const auto entry = [&](std::size_t k) {
      return little_endian_at<std::uint64_t>(header, 8 * k);
    };
    const std::vector<std::uint8_t> data = decode(text.substr(header_chars(3 + blocks)));
    std::vector<std::uint8_t> out;
    std::size_t at = 0;
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const std::uint64_t size = b + 1 == blocks && entry(2) != 0 ? entry(2) : entry(1);
      const std::uint64_t packed = entry(3 + b);
      if (packed > data.size() - at || size > (std::uint64_t{1} << 30)) {
        fail(node, "DataArray '" + name + "': zlib block sizes exceed the data");
      }
      const std::size_t start = out.size();
      out.resize(start + size);
      uLongf length = static_cast<uLongf>(size);
      if (uncompress(out.data() + start, &length, data.data() + at, static_cast<uLong>(packed)) !=
              Z_OK ||
          length != size) {
        fail(node, "DataArray '" + name + "': corrupt zlib block " + std::to_string(b));
      }
      at += packed;
    }
    if (at != data.size()) fail(node, "DataArray '" + name + "': data beyond the zlib blocks");
    return out;
  }

  std::string_view text_;
  const std::string& source_;
  pugi::xml_document document_;
  bool compressed_ = false;
};

}  // namespace

const VtiArray* VtiImage::find(std::string_view name) const {
  const auto it =
      std::find_if(arrays.begin(), arrays.end(), [&](const VtiArray& a) { return a.name == name; });
  return it == arrays.end() ? nullptr : &*it;
}

VtiImage parse_vti(std::string_view text, const std::string& source) {
  return VtiParser(text, source).parse();
}

VtiImage read_vti(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw VtiReadError(fmt::format("{}: cannot open", path.string()));
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw VtiReadError(fmt::format("{}: read error", path.string()));
  return parse_vti(text, path.string());
}

}  // namespace cellmatrix
