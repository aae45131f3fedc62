#include "cellmatrix/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace cellmatrix {
namespace {

// std::error_code::message is thread-safe, unlike std::strerror (frames may be written from a
// background thread while the main thread writes tables).
std::string error_text(int error) {
  return std::error_code(error, std::generic_category()).message();
}

[[noreturn]] void throw_io_error(std::string_view what, const std::filesystem::path& path,
                                 int error) {
  throw std::runtime_error(fmt::format("{} '{}': {}", what, path.string(), error_text(error)));
}

std::filesystem::path temp_path_for(const std::filesystem::path& path) {
  std::filesystem::path temp = path;
  temp += fmt::format(".tmp.{}", ::getpid());
  return temp;
}

// Closes a file descriptor on scope exit.
class FdCloser {
 public:
  explicit FdCloser(int fd) : fd_(fd) {}
  ~FdCloser() {
    if (fd_ >= 0) ::close(fd_);
  }
  FdCloser(const FdCloser&) = delete;
  FdCloser& operator=(const FdCloser&) = delete;

  // Closes now, reporting the error: on NFS a failed close can be the first sign of lost data.
  int close_now() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }

 private:
  int fd_;
};

void write_bytes_atomically(const std::filesystem::path& path, const char* data, std::size_t size) {
  const std::filesystem::path temp = temp_path_for(path);
  // O_NOFOLLOW: a link planted at the temp name is refused (ELOOP), not written through.
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd < 0) throw_io_error("cannot create", temp, errno);
  FdCloser closer(fd);
  try {
    while (size > 0) {
      const ssize_t written = ::write(fd, data, size);
      if (written < 0) {
        if (errno == EINTR) continue;
        throw_io_error("cannot write", temp, errno);
      }
      data += written;
      size -= static_cast<std::size_t>(written);
    }
    if (::fsync(fd) != 0) throw_io_error("cannot fsync", temp, errno);
    if (closer.close_now() != 0) throw_io_error("cannot close", temp, errno);
    durable_rename(temp, path);
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  write_bytes_atomically(path, contents.data(), contents.size());
}

void write_binary_atomically(const std::filesystem::path& path,
                             std::span<const std::uint8_t> contents) {
  write_bytes_atomically(path, reinterpret_cast<const char*>(contents.data()), contents.size());
}

void durable_rename(const std::filesystem::path& from, const std::filesystem::path& to) {
  {
    // fsync does not need write access; a fresh descriptor flushes the pages written through
    // any other descriptor of the same file.
    const int fd = ::open(from.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) throw_io_error("cannot open", from, errno);
    FdCloser closer(fd);
    if (::fsync(fd) != 0) throw_io_error("cannot fsync", from, errno);
  }
  if (::rename(from.c_str(), to.c_str()) != 0) {
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", from.string(),
                                         to.string(), error_text(errno)));
  }
  // Persist the directory entry too. Some file systems refuse fsync on directories (EINVAL);
  // the rename has still happened then, so that is not an error worth failing a run for.
  std::filesystem::path dir = to.parent_path();
  if (dir.empty()) dir = ".";
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace cellmatrix
