#include "cellmatrix/io/csv_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>
#include <unordered_set>
#include <utility>

#include "cellmatrix/io/atomic_file.hpp"

namespace cellmatrix {
namespace {

// Rows are written out in chunks of about this size: large enough that write(2) calls are rare,
// small enough that the buffer stays negligible next to the lattice.
constexpr std::size_t kWriteChunkBytes = 1 << 20;

[[noreturn]] void throw_io_error(std::string_view what, const std::filesystem::path& path,
                                 int error) {
  throw std::runtime_error(fmt::format("{} '{}': {}", what, path.string(),
                                       std::error_code(error, std::generic_category()).message()));
}

void append_text(std::string_view text, fmt::memory_buffer& out) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
    out.append(text);
    return;
  }
  out.push_back('"');
  for (const char c : text) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
}

}  // namespace

void CsvValue::append_to(fmt::memory_buffer& out) const {
  switch (type_) {
    case Type::kSigned:
      fmt::format_to(fmt::appender(out), "{}", signed_);
      return;
    case Type::kUnsigned:
      fmt::format_to(fmt::appender(out), "{}", unsigned_);
      return;
    case Type::kDouble:
      fmt::format_to(fmt::appender(out), "{}", double_);
      return;
    case Type::kFloat:
      fmt::format_to(fmt::appender(out), "{}", float_);
      return;
    case Type::kText:
      append_text(text_, out);
      return;
  }
}

CsvWriter::CsvWriter(std::filesystem::path path, std::vector<std::string> header)
    : path_(std::move(path)), column_count_(header.size()) {
  if (header.empty()) throw std::logic_error("CsvWriter: empty header for " + path_.string());
  std::unordered_set<std::string_view> seen;
  for (const std::string& name : header) {
    if (!seen.insert(name).second) {
      throw std::logic_error(
          fmt::format("CsvWriter: duplicate column '{}' in {}", name, path_.string()));
    }
  }
  partial_path_ = path_;
  partial_path_ += ".partial";
  fd_ = ::open(partial_path_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd_ < 0) throw_io_error("cannot create", partial_path_, errno);
  buffer_.reserve(kWriteChunkBytes + 4096);
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i > 0) buffer_.push_back(',');
    append_text(header[i], buffer_);
  }
  buffer_.push_back('\n');
}

CsvWriter::~CsvWriter() {
  if (fd_ < 0) return;
  // Best effort: the rows buffered so far are worth keeping in the .partial file, but a
  // destructor must not throw.
  try {
    write_buffer();
  } catch (const std::exception&) {
  }
  close_file();
}

CsvWriter::CsvWriter(CsvWriter&& other) noexcept
    : path_(std::move(other.path_)),
      partial_path_(std::move(other.partial_path_)),
      column_count_(other.column_count_),
      rows_(other.rows_),
      fd_(std::exchange(other.fd_, -1)),
      write_error_(other.write_error_),
      truncate_pending_(other.truncate_pending_),
      file_bytes_(other.file_bytes_),
      finalized_(other.finalized_),
      buffer_(std::move(other.buffer_)) {}

CsvWriter& CsvWriter::operator=(CsvWriter&& other) noexcept {
  if (this == &other) return *this;
  if (fd_ >= 0) {
    try {
      write_buffer();
    } catch (const std::exception&) {
    }
    close_file();
  }
  path_ = std::move(other.path_);
  partial_path_ = std::move(other.partial_path_);
  column_count_ = other.column_count_;
  rows_ = other.rows_;
  fd_ = std::exchange(other.fd_, -1);
  write_error_ = other.write_error_;
  truncate_pending_ = other.truncate_pending_;
  file_bytes_ = other.file_bytes_;
  finalized_ = other.finalized_;
  buffer_ = std::move(other.buffer_);
  return *this;
}

void CsvWriter::row(std::span<const CsvValue> values) {
  if (finalized_ || fd_ < 0) {
    throw std::logic_error("CsvWriter: row after finalize for " + path_.string());
  }
  if (values.size() != column_count_) {
    throw std::logic_error(fmt::format("CsvWriter: row with {} values for {} columns in {}",
                                       values.size(), column_count_, path_.string()));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) buffer_.push_back(',');
    values[i].append_to(buffer_);
  }
  buffer_.push_back('\n');
  ++rows_;
  if (buffer_.size() >= kWriteChunkBytes) write_buffer();
}

void CsvWriter::flush() {
  if (fd_ >= 0) write_buffer();
}

void CsvWriter::finalize() {
  if (finalized_) return;
  if (fd_ < 0) throw std::logic_error("CsvWriter: finalize of a moved-from writer");
  write_buffer();
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) throw_io_error("cannot close", partial_path_, errno);
  durable_rename(partial_path_, path_);
  finalized_ = true;
}

void CsvWriter::resume_at(std::uint64_t bytes, std::size_t rows) {
  if (!truncate_pending_ || rows_ != 0 || finalized_ || fd_ < 0) {
    throw std::logic_error("CsvWriter: resume_at after rows for " + path_.string());
  }
  const std::string header(buffer_.data(), buffer_.size());
  std::string start(header.size(), '\0');
  const int in = ::open(partial_path_.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  const ssize_t got = in < 0 ? -1 : ::read(in, start.data(), start.size());
  struct stat info {};
  const bool sized = in >= 0 && ::fstat(in, &info) == 0;
  if (in >= 0) ::close(in);
  if (!sized || static_cast<std::uint64_t>(info.st_size) < bytes) {
    throw std::runtime_error(
        fmt::format("{}: shorter than the {} bytes its checkpoint records; cannot resume",
                    partial_path_.string(), bytes));
  }
  if (got != static_cast<ssize_t>(header.size()) || start != header || bytes < header.size()) {
    throw std::runtime_error(fmt::format(
        "{}: does not start with the expected header; cannot resume", partial_path_.string()));
  }
  if (::ftruncate(fd_, static_cast<off_t>(bytes)) != 0 ||
      ::lseek(fd_, static_cast<off_t>(bytes), SEEK_SET) != static_cast<off_t>(bytes)) {
    throw_io_error("cannot cut back", partial_path_, errno);
  }
  buffer_.clear();
  truncate_pending_ = false;
  file_bytes_ = bytes;
  rows_ = rows;
}

void CsvWriter::write_buffer() {
  // After a failed write the file has a gap, so it must never be finalized into a table that
  // looks complete: every later write (and so finalize) fails with the first error.
  if (write_error_ != 0) {
    buffer_.clear();
    throw_io_error("earlier write failed for", partial_path_, write_error_);
  }
  if (truncate_pending_) {
    if (::ftruncate(fd_, 0) != 0 || ::lseek(fd_, 0, SEEK_SET) != 0) {
      write_error_ = errno;
      buffer_.clear();
      throw_io_error("cannot truncate", partial_path_, write_error_);
    }
    truncate_pending_ = false;
  }
  const char* data = buffer_.data();
  std::size_t size = buffer_.size();
  file_bytes_ += size;
  while (size > 0) {
    const ssize_t written = ::write(fd_, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      write_error_ = errno;
      buffer_.clear();
      throw_io_error("cannot write", partial_path_, write_error_);
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
  buffer_.clear();
}

void CsvWriter::close_file() noexcept {
  if (fd_ >= 0) ::close(std::exchange(fd_, -1));
}

}  // namespace cellmatrix
