// Checkpoint archives: the binary container that Simulation::write_checkpoint fills.
//
// A checkpoint is a header and a sequence of named sections, sealed by a checksum:
//
//   magic      8 bytes "CMXCKPT\0"
//   format     u32 kCheckpointFormatVersion (bumped whenever any section's layout changes)
//   header     cellmatrix version, git hash, scenario hash (strings: u32 length + bytes),
//              lattice width and height (i32), MCS completed (i64), seed (u64)
//   body       u64 length, then sections: name (u32 length + bytes), u64 payload length,
//              payload
//   checksum   u32 CRC-32 (IEEE 802.3, the zlib/PNG polynomial) of every byte before it
//
// Inside a section, components write scalars (raw bytes) and arrays (u64 count, u32 element
// size, raw bytes). Sizes are checked on read: an array of another element size, a read past
// the end of a section or unread bytes at its end are errors naming the file and section, so
// a checkpoint of another scenario layout cannot be read silently. Numbers are stored in the
// machine's byte order (little-endian on every platform cellmatrix builds on; the magic
// catches a file from a machine of the other order). Reads are sequential: a component reads
// its values in the order it wrote them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace cellmatrix {

// 2: SweepStatistics gained accepted_bias_work (copy biases apart from ΔH).
inline constexpr std::uint32_t kCheckpointFormatVersion = 2;

struct CheckpointHeader {
  std::uint32_t format_version = kCheckpointFormatVersion;
  std::string cellmatrix_version;
  std::string git_hash;
  std::string scenario_hash;  // supplied by the caller (e.g. content_hash of scenario.toml)
  std::int32_t lattice_width = 0;
  std::int32_t lattice_height = 0;
  std::int64_t mcs = 0;  // MCS completed when the checkpoint was written
  std::uint64_t seed = 0;
};

// CRC-32 (reflected polynomial 0xEDB88320), as used by zlib and PNG.
std::uint32_t crc32(std::span<const std::uint8_t> bytes);
// A short hex digest of a text (64-bit FNV-1a), for scenario hashes: equal texts give equal
// digests; it is a consistency check, not a cryptographic hash.
std::string content_hash(std::string_view text);

// Collects the sections of a checkpoint body in memory.
class CheckpointWriter {
 public:
  // Opens a section; sections do not nest.
  void begin_section(std::string_view name);
  void end_section();

  template <class T>
  void write(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    append(&value, sizeof(T));
  }
  // An array of trivially copyable values: count, element size, bytes.
  template <class T>
  void write_array(std::span<const T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    write_raw_array(values.data(), values.size(), sizeof(T));
  }
  template <class T>
  void write_array(const std::vector<T>& values) {
    write_array(std::span<const T>(values));
  }
  void write_raw_array(const void* data, std::size_t count, std::size_t element_size);
  void write_string(std::string_view text);

  // The finished body; every section must be closed.
  const std::vector<std::uint8_t>& body() const;

 private:
  void append(const void* data, std::size_t size);

  std::vector<std::uint8_t> body_;
  std::optional<std::size_t> open_section_;  // offset of the open section's length field
};

// Reads the sections of a checkpoint body in the order they were written. Every error is a
// std::runtime_error naming the source file and the section.
class CheckpointReader {
 public:
  CheckpointReader(std::vector<std::uint8_t> body, std::string source);

  // Opens the next section, which must be called `name`.
  void begin_section(std::string_view name);
  // Closes the open section; all of its bytes must have been read.
  void end_section();
  // The name of the next section (empty at the end of the body), without consuming it.
  std::string peek_section() const;
  bool at_end() const { return position_ == body_.size(); }

  template <class T>
  T read() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    take(&value, sizeof(T));
    return value;
  }
  // An array of any length into `values` (resized).
  template <class T>
  void read_array(std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t count = read_array_count(sizeof(T));
    values.resize(static_cast<std::size_t>(count));
    take(values.data(), values.size() * sizeof(T));
  }
  // An array that must have exactly values.size() elements (a fixed-size buffer).
  template <class T>
  void read_array_into(std::span<T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    read_raw_array_into(values.data(), values.size(), sizeof(T));
  }
  void read_raw_array_into(void* data, std::size_t count, std::size_t element_size);
  std::string read_string();

  // Throws the std::runtime_error "checkpoint FILE, section S: message".
  [[noreturn]] void fail(const std::string& message) const;
  const std::string& source() const { return source_; }

 private:
  void take(void* data, std::size_t size);
  std::uint64_t read_array_count(std::size_t element_size);

  std::vector<std::uint8_t> body_;
  std::string source_;
  std::string section_;
  std::size_t position_ = 0;
  std::optional<std::size_t> section_end_;  // end of the open section
};

// The whole file: header, body and checksum.
std::vector<std::uint8_t> encode_checkpoint(const CheckpointHeader& header,
                                            std::span<const std::uint8_t> body);

struct DecodedCheckpoint {
  CheckpointHeader header;
  std::vector<std::uint8_t> body;
};
// Checks magic, format version, length and checksum; `source` names the file in errors
// (std::runtime_error), e.g. "checkpoint run/checkpoint.bin: checksum mismatch (the file is
// truncated or corrupt)".
DecodedCheckpoint decode_checkpoint(std::span<const std::uint8_t> bytes, const std::string& source);

// Reads and decodes a checkpoint file (throws std::runtime_error naming the path).
DecodedCheckpoint read_checkpoint_file(const std::filesystem::path& path);

}  // namespace cellmatrix
