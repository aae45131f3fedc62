// Base64 (RFC 4648, standard alphabet, with padding, no line breaks), the encoding of VTK's
// "binary" inline data: the streaming encoder the VTI writer feeds value by value (VTK wants
// the byte-count header and the data in one continuous encoding) and the decoder the VTI
// reader uses.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace cellmatrix {

// Encodes a byte stream fed in pieces into `out` (anything with push_back(char): a
// std::string, an fmt::memory_buffer). finish() writes the last group and its padding.
template <typename Output>
class Base64Encoder {
 public:
  explicit Base64Encoder(Output& out) : out_(out) {}

  void add(std::uint8_t byte) {
    pending_ = (pending_ << 8) | byte;
    if (++count_ == 3) {
      emit(4);
      pending_ = 0;
      count_ = 0;
    }
  }
  // Little-endian regardless of the host, as a VTK file's byte_order says.
  void add_u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) add(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void add_u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) add(static_cast<std::uint8_t>(v >> (8 * i)));
  }

  void finish() {
    if (count_ == 0) return;
    const int chars = count_ + 1;
    pending_ <<= 8 * (3 - count_);
    emit(chars);
    for (int i = chars; i < 4; ++i) out_.push_back('=');
    pending_ = 0;
    count_ = 0;
  }

 private:
  void emit(int chars) {
    constexpr std::string_view kAlphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < chars; ++i) out_.push_back(kAlphabet[(pending_ >> (18 - 6 * i)) & 63u]);
  }

  Output& out_;
  std::uint32_t pending_ = 0;
  int count_ = 0;
};

// The bytes of `text` (a whole number of padded 4-character groups); nullopt if malformed.
std::optional<std::vector<std::uint8_t>> decode_base64(std::string_view text);
// decode_base64 of `text` less its leading and trailing whitespace (an XML element's body).
std::optional<std::vector<std::uint8_t>> decode_base64_block(std::string_view text);

}  // namespace cellmatrix
