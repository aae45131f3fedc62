#include "cellmatrix/core/checkpoint_archive.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <stdexcept>

namespace cellmatrix {
namespace {

constexpr std::array<std::uint8_t, 8> kMagic = {'C', 'M', 'X', 'C', 'K', 'P', 'T', 0};

// resize + memcpy rather than insert(): GCC 12 reports a false -Wstringop-overflow for a
// range insert into a freshly reserved vector.
void append_bytes(std::vector<std::uint8_t>& out, const void* data, std::size_t size) {
  if (size == 0) return;
  const std::size_t at = out.size();
  out.resize(at + size);
  std::memcpy(out.data() + at, data, size);
}

template <class T>
void append_value(std::vector<std::uint8_t>& out, const T& value) {
  append_bytes(out, &value, sizeof(T));
}

void append_string(std::vector<std::uint8_t>& out, std::string_view text) {
  append_value(out, static_cast<std::uint32_t>(text.size()));
  append_bytes(out, text.data(), text.size());
}

// Sequential reads of the header bytes, failing with `source` named.
class HeaderSource {
 public:
  HeaderSource(std::span<const std::uint8_t> bytes, const std::string& source)
      : bytes_(bytes), source_(source) {}
  template <class T>
  T value() {
    T v;
    take(&v, sizeof(T));
    return v;
  }
  std::string text() {
    const auto size = value<std::uint32_t>();
    std::string s(size, '\0');
    take(s.data(), size);
    return s;
  }
  std::size_t position() const { return position_; }

 private:
  void take(void* data, std::size_t size) {
    if (size > bytes_.size() - position_) {
      throw std::runtime_error("checkpoint " + source_ + ": header is truncated");
    }
    std::memcpy(data, bytes_.data() + position_, size);
    position_ += size;
  }
  std::span<const std::uint8_t> bytes_;
  const std::string& source_;
  std::size_t position_ = 0;
};

}  // namespace

// zlib's CRC-32 (the IEEE 802.3 polynomial, reflected; "123456789" → 0xCBF43926), fed in
// chunks because its length argument is a 32-bit uInt.
std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  uLong c = ::crc32(0L, Z_NULL, 0);
  constexpr std::size_t kChunk = std::size_t{1} << 30;
  for (std::size_t at = 0; at < bytes.size(); at += kChunk) {
    const std::size_t n = std::min(kChunk, bytes.size() - at);
    c = ::crc32(c, bytes.data() + at, static_cast<uInt>(n));
  }
  return static_cast<std::uint32_t>(c);
}

std::string content_hash(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a offset basis and prime
  for (char c : text) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 0x100000001b3ull;
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = kHex[h & 0xFu];
  return out;
}

void CheckpointWriter::begin_section(std::string_view name) {
  if (open_section_) throw std::logic_error("checkpoint: sections do not nest");
  append_string(body_, name);
  open_section_ = body_.size();
  append_value(body_, std::uint64_t{0});  // the payload length, patched by end_section()
}

void CheckpointWriter::end_section() {
  if (!open_section_) throw std::logic_error("checkpoint: end_section() without a section");
  const std::uint64_t length = body_.size() - *open_section_ - sizeof(std::uint64_t);
  std::memcpy(body_.data() + *open_section_, &length, sizeof(length));
  open_section_.reset();
}

void CheckpointWriter::append(const void* data, std::size_t size) {
  if (!open_section_) throw std::logic_error("checkpoint: write outside a section");
  append_bytes(body_, data, size);
}

void CheckpointWriter::write_raw_array(const void* data, std::size_t count,
                                       std::size_t element_size) {
  write(static_cast<std::uint64_t>(count));
  write(static_cast<std::uint32_t>(element_size));
  append(data, count * element_size);
}

void CheckpointWriter::write_string(std::string_view text) {
  write_raw_array(text.data(), text.size(), 1);
}

const std::vector<std::uint8_t>& CheckpointWriter::body() const {
  if (open_section_) throw std::logic_error("checkpoint: a section is still open");
  return body_;
}

CheckpointReader::CheckpointReader(std::vector<std::uint8_t> body, std::string source)
    : body_(std::move(body)), source_(std::move(source)) {}

void CheckpointReader::fail(const std::string& message) const {
  std::string text = "checkpoint " + source_;
  if (!section_.empty()) text.append(", section '").append(section_).append("'");
  throw std::runtime_error(text.append(": ").append(message));
}

std::string CheckpointReader::peek_section() const {
  if (at_end() || section_end_) return {};
  std::uint32_t size = 0;
  if (body_.size() - position_ < sizeof(size)) return {};
  std::memcpy(&size, body_.data() + position_, sizeof(size));
  if (size > body_.size() - position_ - sizeof(size)) return {};
  const auto* name = reinterpret_cast<const char*>(body_.data() + position_ + sizeof(size));
  return std::string(name, size);
}

void CheckpointReader::begin_section(std::string_view name) {
  if (section_end_) throw std::logic_error("checkpoint: sections do not nest");
  const std::string found = peek_section();
  if (found != name) {
    fail(at_end() ? "expected section '" + std::string(name) + "', found the end of the file"
                  : "expected section '" + std::string(name) + "', found '" + found +
                        "' (a checkpoint of another scenario layout?)");
  }
  position_ += sizeof(std::uint32_t) + found.size();
  std::uint64_t length = 0;
  if (body_.size() - position_ < sizeof(length)) fail("section '" + found + "' is truncated");
  std::memcpy(&length, body_.data() + position_, sizeof(length));
  position_ += sizeof(length);
  if (length > body_.size() - position_) fail("section '" + found + "' is truncated");
  section_ = found;
  section_end_ = position_ + static_cast<std::size_t>(length);
}

void CheckpointReader::end_section() {
  if (!section_end_) throw std::logic_error("checkpoint: end_section() without a section");
  if (position_ != *section_end_) {
    fail(std::to_string(*section_end_ - position_) +
         " bytes left unread (a checkpoint of another scenario layout?)");
  }
  section_end_.reset();
  section_.clear();
}

void CheckpointReader::take(void* data, std::size_t size) {
  if (!section_end_) throw std::logic_error("checkpoint: read outside a section");
  if (size > *section_end_ - position_) {
    fail("read past the end of the section (a checkpoint of another scenario layout?)");
  }
  if (size > 0) std::memcpy(data, body_.data() + position_, size);
  position_ += size;
}

std::uint64_t CheckpointReader::read_array_count(std::size_t element_size) {
  const auto count = read<std::uint64_t>();
  const auto stored_size = read<std::uint32_t>();
  if (stored_size != element_size) {
    fail("an array of " + std::to_string(stored_size) + "-byte elements where " +
         std::to_string(element_size) + "-byte elements were expected");
  }
  if (count > (*section_end_ - position_) / (element_size == 0 ? 1 : element_size)) {
    fail("an array of " + std::to_string(count) + " elements runs past the end of the section");
  }
  return count;
}

void CheckpointReader::read_raw_array_into(void* data, std::size_t count,
                                           std::size_t element_size) {
  const std::uint64_t stored = read_array_count(element_size);
  if (stored != count) {
    fail("an array of " + std::to_string(stored) + " elements where " + std::to_string(count) +
         " were expected (a checkpoint of another scenario or lattice?)");
  }
  take(data, count * element_size);
}

std::string CheckpointReader::read_string() {
  std::vector<char> chars;
  read_array(chars);
  return std::string(chars.begin(), chars.end());
}

std::vector<std::uint8_t> encode_checkpoint(const CheckpointHeader& header,
                                            std::span<const std::uint8_t> body) {
  std::vector<std::uint8_t> out;
  out.reserve(body.size() + 256);
  append_bytes(out, kMagic.data(), kMagic.size());
  append_value(out, header.format_version);
  append_string(out, header.cellmatrix_version);
  append_string(out, header.git_hash);
  append_string(out, header.scenario_hash);
  append_value(out, header.lattice_width);
  append_value(out, header.lattice_height);
  append_value(out, header.mcs);
  append_value(out, header.seed);
  append_value(out, static_cast<std::uint64_t>(body.size()));
  append_bytes(out, body.data(), body.size());
  append_value(out, crc32(out));
  return out;
}

DecodedCheckpoint decode_checkpoint(std::span<const std::uint8_t> bytes,
                                    const std::string& source) {
  auto fail = [&](const std::string& message) -> void {
    throw std::runtime_error("checkpoint " + source + ": " + message);
  };
  constexpr std::size_t kMinimum = sizeof(kMagic) + sizeof(std::uint32_t) * 2;
  if (bytes.size() < kMinimum || !std::equal(kMagic.begin(), kMagic.end(), bytes.begin())) {
    fail(bytes.size() < kMinimum ? "too short to be a checkpoint (truncated?)"
                                 : "not a cellmatrix checkpoint (wrong magic)");
  }
  HeaderSource in(bytes.first(bytes.size() - sizeof(std::uint32_t)), source);
  in.value<std::array<std::uint8_t, 8>>();
  DecodedCheckpoint out;
  out.header.format_version = in.value<std::uint32_t>();
  if (out.header.format_version != kCheckpointFormatVersion) {
    fail("format version " + std::to_string(out.header.format_version) +
         ", this build reads version " + std::to_string(kCheckpointFormatVersion));
  }
  std::uint32_t stored_crc = 0;
  std::memcpy(&stored_crc, bytes.data() + bytes.size() - sizeof(stored_crc), sizeof(stored_crc));
  if (crc32(bytes.first(bytes.size() - sizeof(stored_crc))) != stored_crc) {
    fail("checksum mismatch (the file is truncated or corrupt)");
  }
  out.header.cellmatrix_version = in.text();
  out.header.git_hash = in.text();
  out.header.scenario_hash = in.text();
  out.header.lattice_width = in.value<std::int32_t>();
  out.header.lattice_height = in.value<std::int32_t>();
  out.header.mcs = in.value<std::int64_t>();
  out.header.seed = in.value<std::uint64_t>();
  const auto body_size = in.value<std::uint64_t>();
  if (body_size != bytes.size() - sizeof(stored_crc) - in.position()) {
    fail("body length does not match the file size");
  }
  out.body.assign(bytes.begin() + static_cast<std::ptrdiff_t>(in.position()),
                  bytes.end() - static_cast<std::ptrdiff_t>(sizeof(stored_crc)));
  return out;
}

DecodedCheckpoint read_checkpoint_file(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) throw std::runtime_error("checkpoint " + path.string() + ": cannot open the file");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(file.tellg()));
  file.seekg(0);
  file.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!file) throw std::runtime_error("checkpoint " + path.string() + ": read failed");
  return decode_checkpoint(bytes, path.string());
}

}  // namespace cellmatrix
