// Crash-safe file output.
//
// Every output file of a run (frames, tables, summary.json) is written to a temporary file
// beside its target and renamed over it only once complete, so a reader (or a crashed run)
// sees either the old file or the whole new one, never a truncated one. rename(2) within one
// directory is atomic on POSIX file systems; the fsync before it makes sure the data is on disk
// before the name points at it, otherwise a power loss could leave a complete-looking name
// with empty contents.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

namespace cellmatrix {

// Writes `contents` to `path` atomically (temp file + fsync + rename). Throws
// std::runtime_error naming the path on any failure; the target is then left untouched.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);
void write_binary_atomically(const std::filesystem::path& path,
                             std::span<const std::uint8_t> contents);

// fsyncs the file `from`, renames it onto `to` (replacing `to` if present) and fsyncs the
// directory so that the rename itself survives a power loss. Used by CsvWriter.
// Throws std::runtime_error naming the path and the system error.
void durable_rename(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace cellmatrix
