#include "cellmatrix/io/vti_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <system_error>
#include <type_traits>

#include "cellmatrix/io/base64.hpp"

namespace cellmatrix {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

bool is_name_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

struct Tag {
  std::string name;
  bool closing = false;       // </name>
  bool self_closing = false;  // <name ... />
  std::map<std::string, std::string, std::less<>> attributes;
  std::size_t offset = 0;  // of the '<'
};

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

class VtiParser {
 public:
  VtiParser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  VtiImage parse() {
    skip_declaration();
    const Tag file = expect_open("VTKFile");
    require_attribute(file, "type", "ImageData");
    require_attribute(file, "version", "1.0");
    require_attribute(file, "byte_order", "LittleEndian");
    require_attribute(file, "header_type", "UInt64");
    const Tag image_tag = expect_open("ImageData");
    VtiImage image;
    read_extent(image_tag, attribute(image_tag, "WholeExtent"), image);
    image.spacing_um = read_spacing(image_tag);
    read_numbers<double>(image_tag, "Origin", 3);
    const Tag piece = expect_open("Piece");
    if (words(attribute(piece, "Extent")) != words(attribute(image_tag, "WholeExtent"))) {
      fail(piece.offset, "the Piece's Extent differs from the WholeExtent (one piece expected)");
    }
    expect_open("CellData");
    const std::size_t sites =
        static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
    for (Tag tag = next_tag(); !(tag.closing && tag.name == "CellData"); tag = next_tag()) {
      if (tag.closing || tag.name != "DataArray")
        fail(tag.offset, "expected <DataArray> or </CellData>");
      image.arrays.push_back(read_array(tag, sites, image));
    }
    expect_close("Piece");
    expect_close("ImageData");
    expect_close("VTKFile");
    skip_space();
    if (pos_ != text_.size()) fail(pos_, "unexpected text after </VTKFile>");
    return image;
  }

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    const std::size_t at = std::min(offset, text_.size());
    const auto line =
        1 + std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    throw VtiReadError(fmt::format("{}:{}: {}", source_, line, message));
  }

  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }

  void skip_declaration() {
    skip_space();
    if (text_.substr(pos_, 5) != "<?xml") return;
    const std::size_t end = text_.find("?>", pos_);
    if (end == std::string_view::npos) fail(pos_, "unterminated <?xml ... ?> declaration");
    pos_ = end + 2;
  }

  std::string read_name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && is_name_char(text_[pos_])) ++pos_;
    if (pos_ == start) fail(start, "expected a name");
    return std::string(text_.substr(start, pos_ - start));
  }

  std::string read_quoted_value() {
    if (pos_ >= text_.size() || text_[pos_] != '"') fail(pos_, "expected '\"'");
    const std::size_t end = text_.find('"', pos_ + 1);
    if (end == std::string_view::npos) fail(pos_, "unterminated attribute value");
    const std::string value = unescape(text_.substr(pos_ + 1, end - pos_ - 1), pos_);
    pos_ = end + 1;
    return value;
  }

  // The four entities the writer escapes, and &apos;.
  std::string unescape(std::string_view text, std::size_t offset) const {
    static constexpr std::array<std::pair<std::string_view, char>, 5> kEntities{
        {{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}}};
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] != '&') {
        out.push_back(text[i]);
        continue;
      }
      const auto entity = std::find_if(kEntities.begin(), kEntities.end(), [&](const auto& e) {
        return text.substr(i, e.first.size()) == e.first;
      });
      if (entity == kEntities.end()) fail(offset, "unknown XML entity in an attribute value");
      out.push_back(entity->second);
      i += entity->first.size() - 1;
    }
    return out;
  }

  Tag next_tag() {
    skip_space();
    Tag tag;
    tag.offset = pos_;
    if (pos_ >= text_.size()) fail(pos_, "unexpected end of file (truncated?)");
    if (text_[pos_] != '<') fail(pos_, "expected a tag");
    ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '/') {
      tag.closing = true;
      ++pos_;
    }
    tag.name = read_name();
    for (;;) {
      skip_space();
      if (pos_ >= text_.size()) fail(tag.offset, "unterminated <" + tag.name + "> tag");
      if (text_[pos_] == '>') break;
      if (text_.substr(pos_, 2) == "/>") {
        tag.self_closing = true;
        ++pos_;
        break;
      }
      if (tag.closing) fail(pos_, "attributes in a closing tag");
      const std::size_t key_at = pos_;
      std::string key = read_name();
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] != '=') fail(pos_, "expected '=' after " + key);
      ++pos_;
      skip_space();
      if (!tag.attributes.emplace(std::move(key), read_quoted_value()).second) {
        fail(key_at, "attribute given twice");
      }
    }
    ++pos_;  // '>'
    return tag;
  }

  Tag expect_open(std::string_view name) {
    Tag tag = next_tag();
    if (tag.closing || tag.self_closing || tag.name != name) {
      fail(tag.offset, fmt::format("expected <{}>", name));
    }
    return tag;
  }

  void expect_close(std::string_view name) {
    const Tag tag = next_tag();
    if (!tag.closing || tag.name != name) fail(tag.offset, fmt::format("expected </{}>", name));
  }

  const std::string& attribute(const Tag& tag, std::string_view key) const {
    const auto it = tag.attributes.find(key);
    if (it == tag.attributes.end()) {
      fail(tag.offset, fmt::format("<{}> has no {} attribute", tag.name, key));
    }
    return it->second;
  }

  void require_attribute(const Tag& tag, std::string_view key, std::string_view expected) const {
    if (attribute(tag, key) != expected) {
      fail(tag.offset, fmt::format("<{}> {}=\"{}\" is not supported (expected \"{}\")", tag.name,
                                   key, attribute(tag, key), expected));
    }
  }

  template <typename T>
  std::vector<T> read_numbers(const Tag& tag, std::string_view key, std::size_t count) const {
    std::vector<T> out;
    for (const std::string_view w : words(attribute(tag, key))) {
      const std::optional<T> v = number_from<T>(w);
      if (!v) fail(tag.offset, fmt::format("<{}> {}: '{}' is not a number", tag.name, key, w));
      out.push_back(*v);
    }
    if (out.size() != count) {
      fail(tag.offset, fmt::format("<{}> {} must have {} numbers", tag.name, key, count));
    }
    return out;
  }

  // WholeExtent "0 width 0 height 0 0": cell data on a width × height image.
  void read_extent(const Tag& tag, const std::string& extent, VtiImage& image) const {
    const std::vector<int> e = read_numbers<int>(tag, "WholeExtent", 6);
    if (e[0] != 0 || e[2] != 0 || e[4] != 0 || e[5] != 0 || e[1] < 1 || e[3] < 1) {
      fail(tag.offset, "WholeExtent \"" + extent + "\" is not \"0 width 0 height 0 0\"");
    }
    image.width = e[1];
    image.height = e[3];
  }

  double read_spacing(const Tag& tag) const {
    const std::vector<double> s = read_numbers<double>(tag, "Spacing", 3);
    if (!(s[0] > 0) || !std::isfinite(s[0]) || s[1] != s[0]) {
      fail(tag.offset, "Spacing must be positive and equal along x and y");
    }
    return s[0];
  }

  // The text of a DataArray up to its closing tag.
  std::string_view array_text(const Tag& tag) {
    const std::size_t end = text_.find("</", pos_);
    if (end == std::string_view::npos) fail(tag.offset, "unterminated <DataArray>");
    const std::string_view content = text_.substr(pos_, end - pos_);
    pos_ = end;
    expect_close("DataArray");
    return content;
  }

  VtiArray read_array(const Tag& tag, std::size_t sites, const VtiImage& image) {
    VtiArray array;
    array.name = attribute(tag, "Name");
    const std::optional<int> components = number_from<int>(attribute(tag, "NumberOfComponents"));
    if (!components || *components < 1) fail(tag.offset, "bad NumberOfComponents");
    array.components = *components;
    if (tag.self_closing) fail(tag.offset, "DataArray '" + array.name + "' has no values");
    const std::string& type = attribute(tag, "type");
    const std::string& format = attribute(tag, "format");
    if (format != "ascii" && format != "binary") {
      fail(tag.offset, "DataArray '" + array.name + "': format \"" + format +
                           "\" is not supported (ascii or binary)");
    }
    const std::size_t count = sites * static_cast<std::size_t>(array.components);
    const std::string_view content = array_text(tag);
    if (type == "UInt32") {
      array.values = values<std::uint32_t>(tag, array.name, content, format, count);
    } else if (type == "Float64") {
      array.values = values<double>(tag, array.name, content, format, count);
    } else {
      fail(tag.offset, "DataArray '" + array.name + "': type \"" + type +
                           "\" is not supported (UInt32 or Float64)");
    }
    if (image.find(array.name) != nullptr)
      fail(tag.offset, "DataArray '" + array.name + "' given twice");
    return array;
  }

  template <typename T>
  std::vector<T> values(const Tag& tag, const std::string& name, std::string_view content,
                        const std::string& format, std::size_t count) const {
    std::vector<T> out = format == "ascii" ? ascii_values<T>(tag, name, content)
                                           : binary_values<T>(tag, name, content);
    if (out.size() != count) {
      fail(tag.offset,
           fmt::format("DataArray '{}' has {} values, expected {}", name, out.size(), count));
    }
    return out;
  }

  template <typename T>
  std::vector<T> ascii_values(const Tag& tag, const std::string& name,
                              std::string_view content) const {
    std::vector<T> out;
    for (const std::string_view w : words(content)) {
      const std::optional<T> v = number_from<T>(w);
      if (!v) {
        fail(tag.offset,
             fmt::format("DataArray '{}': '{}' is not a{}", name, w,
                         std::is_same_v<T, double> ? " number" : "n unsigned 32-bit integer"));
      }
      out.push_back(*v);
    }
    return out;
  }

  template <typename T>
  std::vector<T> binary_values(const Tag& tag, const std::string& name,
                               std::string_view content) const {
    const std::vector<std::string_view> parts = words(content);
    if (parts.size() != 1) fail(tag.offset, "DataArray '" + name + "': expected one base64 block");
    const std::optional<std::vector<std::uint8_t>> bytes = decode_base64(parts[0]);
    if (!bytes) fail(tag.offset, "DataArray '" + name + "': malformed base64");
    if (bytes->size() < sizeof(std::uint64_t)) {
      fail(tag.offset, "DataArray '" + name + "': no byte-count header");
    }
    const auto stated = little_endian_at<std::uint64_t>(*bytes, 0);
    const std::size_t present = bytes->size() - sizeof(std::uint64_t);
    if (stated != present || present % sizeof(T) != 0) {
      fail(tag.offset, fmt::format("DataArray '{}': the header says {} bytes, the data has {}",
                                   name, stated, present));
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

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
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
