// Input files named by a scenario (the scenario itself, init images and CSV layouts, modulus
// files): only regular files of a bounded size are read, so that /dev/zero, a FIFO or a
// device cannot make a run grow without bound or block, and file content shows up in error
// messages only as a short, escaped excerpt (a secret in a readable file is not printed).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace cellmatrix {

// The largest input file read: 1 GiB (a 16384² 16-bit PNG is far smaller; a CSV layout of the
// largest lattice would not be written by hand).
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{1} << 30;

// An empty string if `path` is a regular file (following symlinks) of at most max_bytes, or
// does not exist (the caller's open reports that, in its own words); else why not: "is a
// directory", "is not a regular file (a FIFO, socket or device ...)", "is N bytes, more than
// the ... an input file may have".
std::string input_file_problem(const std::filesystem::path& path,
                               std::uintmax_t max_bytes = kMaxInputFileBytes);

// At most `limit` characters of `text` for an error message: printable ASCII as is, other
// bytes as \xNN, and "…" when cut.
std::string excerpt(std::string_view text, std::size_t limit = 24);

}  // namespace cellmatrix
