// Errors raised while reading user input (scenario files, --set overrides, lattice images).
//
// An InputError carries the file, line and key it is about, so that the CLI can print the
// one-line message the user needs: `error: net.toml:12: unknown key 'cpm.temprature'`.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace cellmatrix {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& message)
      : std::runtime_error(message), file_(std::move(file)), line_(line), key_(std::move(key)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 0 when unknown
  const std::string& key() const { return key_; }

  // "FILE:LINE: message" (or "FILE: message" without a line), on one line: control
  // characters and Unicode line breaks (which a message may quote from the input, e.g. the
  // TOML parser's "saw '\u2028'") are written as escapes, so a message is always one line
  // and cannot carry terminal escape sequences.
  std::string located_message() const {
    // Built by appending: GCC 12 reports a false -Wrestrict for chained operator+ (PR 105329).
    std::string text;
    if (!file_.empty()) {
      text.append(file_);
      if (line_ > 0) text.append(":").append(std::to_string(line_));
      text.append(": ");
    }
    append_escaped(text, what());
    return text;
  }

  static void append_escaped(std::string& out, std::string_view text) {
    static constexpr char kHex[] = "0123456789abcdef";
    for (std::size_t i = 0; i < text.size(); ++i) {
      const auto byte = static_cast<unsigned char>(text[i]);
      // U+2028, U+2029 (E2 80 A8/A9) and U+0085 (C2 85) break lines in many viewers.
      if (byte == 0xE2 && i + 2 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0x80 &&
          (static_cast<unsigned char>(text[i + 2]) & 0xFE) == 0xA8) {
        out.append(static_cast<unsigned char>(text[i + 2]) == 0xA8 ? "\\u2028" : "\\u2029");
        i += 2;
      } else if (byte == 0xC2 && i + 1 < text.size() &&
                 static_cast<unsigned char>(text[i + 1]) == 0x85) {
        out.append("\\u0085");
        i += 1;
      } else if (byte < 0x20 || byte == 0x7F) {
        out.append("\\x").push_back(kHex[byte >> 4]);
        out.push_back(kHex[byte & 15]);
      } else {
        out.push_back(text[i]);
      }
    }
  }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace cellmatrix
