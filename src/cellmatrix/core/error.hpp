// Errors raised while reading user input (scenario files, --set overrides, lattice images).
//
// An InputError carries the file, line and key it is about, so that the CLI can print the
// one-line message the user needs: `error: net.toml:12: unknown key 'cpm.temprature'`.
#pragma once

#include <stdexcept>
#include <string>

namespace cellmatrix {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& message)
      : std::runtime_error(message), file_(std::move(file)), line_(line), key_(std::move(key)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 0 when unknown
  const std::string& key() const { return key_; }

  // "FILE:LINE: message" (or "FILE: message" without a line).
  std::string located_message() const {
    // Built by appending: GCC 12 reports a false -Wrestrict for chained operator+ (PR 105329).
    std::string text;
    if (!file_.empty()) {
      text.append(file_);
      if (line_ > 0) text.append(":").append(std::to_string(line_));
      text.append(": ");
    }
    text.append(what());
    return text;
  }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace cellmatrix
