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
#include <fstream>
#include <ostream>
#include <span>
#include <string_view>

namespace cellmatrix {

// Writes `contents` to `path` atomically (temp file + fsync + rename). Throws
// std::runtime_error naming the path on any failure; the target is then left untouched.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);
void write_binary_atomically(const std::filesystem::path& path,
                             std::span<const std::uint8_t> contents);

// fsyncs the file `from`, renames it onto `to` (replacing `to` if present) and fsyncs the
// directory so that the rename itself survives a power loss. Used by AtomicFile and CsvWriter.
// Throws std::runtime_error naming the path and the system error.
void durable_rename(const std::filesystem::path& from, const std::filesystem::path& to);

// A file that appears at its path only when commit() succeeds.
//
//   AtomicFile file(run_dir / "summary.json");
//   file.stream() << json.dump(2);
//   file.commit();
//
// The data goes to `<path>.tmp.<pid>` first; the pid keeps two processes writing the same
// target from clobbering each other's temp file. Two AtomicFile objects for the same path in
// one process are not supported. Destroying the object without commit() (e.g. while an
// exception unwinds) removes the temp file and leaves any existing file at `path` untouched.
class AtomicFile {
 public:
  // Creates (truncates) the temp file. Throws std::runtime_error if it cannot be opened.
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();

  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&&) = delete;
  AtomicFile& operator=(AtomicFile&&) = delete;

  // The stream to write the contents to; valid until commit().
  std::ostream& stream() { return stream_; }

  // Flushes, fsyncs and renames the temp file onto the target. Throws std::runtime_error if
  // any write failed or the rename fails (the temp file is then removed). Calling it twice is
  // a std::logic_error.
  void commit();

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& temp_path() const { return temp_path_; }
  bool committed() const { return committed_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path temp_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

}  // namespace cellmatrix
