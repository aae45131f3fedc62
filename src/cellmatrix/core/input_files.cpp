#include "cellmatrix/core/input_files.hpp"

#include <cstdio>

namespace cellmatrix {

std::string input_file_problem(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || status.type() == std::filesystem::file_type::not_found) return {};
  if (status.type() == std::filesystem::file_type::directory) return "is a directory";
  if (status.type() != std::filesystem::file_type::regular) {
    return "is not a regular file (a FIFO, socket or device cannot be an input)";
  }
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) return "cannot be read (" + error.message() + ")";
  if (size > max_bytes) {
    return "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
           " an input file may have";
  }
  return {};
}

std::string excerpt(std::string_view text, std::size_t limit) {
  std::string out;
  std::size_t shown = 0;
  for (const char c : text) {
    if (shown == limit) return out + "…";
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    }
    ++shown;
  }
  return out;
}

}  // namespace cellmatrix
