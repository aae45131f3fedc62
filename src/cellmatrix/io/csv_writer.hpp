// Streaming CSV tables (cells.csv, energies.csv, ...).
//
// A run may append ~1e5 rows over hours, so the rows cannot wait in memory until the end, and a
// crash must not leave a truncated table that looks complete. CsvWriter therefore appends to
// `<path>.partial` and renames it to `<path>` only in finalize():
//
//   * a finished run has `cells.csv` (complete) and no `cells.csv.partial`;
//   * a crashed or aborted run has `cells.csv.partial` holding every row up to the last
//     flush() (a process crash loses only rows still in the buffer), and never a `cells.csv`;
//   * destroying the writer without finalize() (e.g. during exception unwinding) writes out the
//     buffered rows and leaves the `.partial` file in place for inspection.
//
// Numbers are formatted with fmt's shortest round-trip form ("{}"), so reading a value back
// gives the identical double and the same run always produces byte-identical tables
// (non-finite values are written as nan, inf and -inf). Text is quoted as in RFC 4180 only when
// it holds a comma, a double quote or a line break. Lines end with "\n".
#pragma once

#include <fmt/format.h>

#include <concepts>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace cellmatrix {

// One field of a row: an integer, a floating-point number or text. Text is viewed, not copied:
// a CsvValue must not outlive the string it was made from (it is meant to live only for the
// duration of one CsvWriter::row call).
class CsvValue {
 public:
  // The constructors are implicit on purpose, so that a row reads as a braced list.
  template <std::signed_integral T>
  CsvValue(T value) : type_(Type::kSigned), signed_(value) {}
  // bool lands here and is written as 0 / 1, which every CSV reader parses as a number.
  template <std::unsigned_integral T>
  CsvValue(T value) : type_(Type::kUnsigned), unsigned_(value) {}
  CsvValue(double value) : type_(Type::kDouble), double_(value) {}
  // A float keeps its own shortest form ("0.1", not "0.10000000149011612").
  CsvValue(float value) : type_(Type::kFloat), float_(value) {}
  CsvValue(std::string_view text) : type_(Type::kText), text_(text) {}
  CsvValue(const char* text) : CsvValue(std::string_view(text)) {}
  CsvValue(const std::string& text) : CsvValue(std::string_view(text)) {}
  // A lone char is far more likely a mistake than a one-letter field: spell it as a string.
  CsvValue(char) = delete;

  // Appends the field, quoted if needed, to `out`.
  void append_to(fmt::memory_buffer& out) const;

 private:
  enum class Type : std::uint8_t { kSigned, kUnsigned, kDouble, kFloat, kText };
  Type type_;
  union {
    std::int64_t signed_;
    std::uint64_t unsigned_;
    double double_;
    float float_;
    std::string_view text_;
  };
};

class CsvWriter {
 public:
  // Creates `<path>.partial` and writes the header line (the file is emptied at the first
  // write, so that resume_at() can still keep an earlier run's rows). Throws std::logic_error
  // for an empty header or duplicate column names, std::runtime_error if the file cannot be
  // created.
  CsvWriter(std::filesystem::path path, std::vector<std::string> header);
  ~CsvWriter();

  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  CsvWriter(CsvWriter&& other) noexcept;
  CsvWriter& operator=(CsvWriter&& other) noexcept;

  // Appends one row: writer.row({mcs, cell_id, "epithelial", area, perimeter});
  // Throws std::logic_error if the number of values differs from the header or after
  // finalize(); std::runtime_error if writing out a full buffer fails.
  void row(std::initializer_list<CsvValue> values) {
    row(std::span<const CsvValue>(values.begin(), values.size()));
  }
  void row(std::span<const CsvValue> values);

  // Hands the buffered rows to the operating system (no fsync): after flush() they survive a
  // crash of this process. Call it e.g. once per output interval.
  void flush();

  // Flushes, fsyncs and renames `<path>.partial` onto `<path>`. Further rows are a
  // std::logic_error; calling finalize() again is a no-op. If any earlier write failed, the
  // table has a gap: finalize() then throws std::runtime_error and leaves only the .partial.
  void finalize();

  // Checkpoints: the size the table has once everything written so far is flushed (header
  // included). Observers flush after every observation, so at a checkpoint this is the file's
  // size on disk.
  std::uint64_t committed_bytes() const { return file_bytes_ + buffer_.size(); }
  // Resuming a run from a checkpoint: instead of starting a new table, continue the existing
  // `<path>.partial` cut back to `bytes` (committed_bytes() when the checkpoint was written),
  // which holds `rows` data rows. Throws std::runtime_error (naming the file) if the file is
  // shorter or does not start with this writer's header; must be called before any row.
  void resume_at(std::uint64_t bytes, std::size_t rows);

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& partial_path() const { return partial_path_; }
  std::size_t column_count() const { return column_count_; }
  std::size_t rows_written() const { return rows_; }  // data rows, header excluded
  bool finalized() const { return finalized_; }

 private:
  void write_buffer();
  void close_file() noexcept;

  std::filesystem::path path_;
  std::filesystem::path partial_path_;
  std::size_t column_count_ = 0;
  std::size_t rows_ = 0;
  int fd_ = -1;
  int write_error_ = 0;           // errno of the first failed write, 0 if none
  bool truncate_pending_ = true;  // the file still holds what was there before this writer
  std::uint64_t file_bytes_ = 0;  // bytes written to the file
  bool finalized_ = false;
  fmt::memory_buffer buffer_;
};

}  // namespace cellmatrix
