#include "cellmatrix/io/png_writer.hpp"

#include <fmt/format.h>
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>

#include "cellmatrix/core/input_files.hpp"
#include "cellmatrix/io/atomic_file.hpp"

namespace cellmatrix {
namespace {

// libpng reports errors by calling an error function that must not return; the only safe way
// out of it from C++ is png_longjmp back to a setjmp in our code (throwing through libpng's C
// frames is undefined). The frames between setjmp and the error therefore hold no C++ objects
// with destructors: all state lives in the job structs below, owned by the caller, and the
// setjmp functions do nothing but call a separate body function.
struct PngErrorSink {
  char message[256] = {};
};

[[noreturn]] void on_png_error(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof(sink->message), "%s", message ? message : "libpng error");
  png_longjmp(png, 1);
}

// Warnings (unknown chunks, odd colour profiles from image editors) never affect the pixels.
void on_png_warning(png_structp /*png*/, png_const_charp /*message*/) {}

// ---- writing ----

struct PngWriteJob {
  const RgbImage* image = nullptr;
  std::vector<std::uint8_t>* out = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
};

void on_png_write(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  bool out_of_memory = false;
  try {
    out->insert(out->end(), data, data + length);
  } catch (const std::bad_alloc&) {
    out_of_memory = true;
  }
  // Outside the catch block: longjmp out of a handler would leak the exception object.
  if (out_of_memory) png_error(png, "out of memory");
}

void on_png_flush(png_structp /*png*/) {}

[[gnu::noinline]] void write_png_body(PngWriteJob& job) {
  const RgbImage& image = *job.image;
  png_set_write_fn(job.png, job.out, on_png_write, on_png_flush);
  png_set_IHDR(job.png, job.info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(job.png, job.info);
  const std::size_t stride = 3 * static_cast<std::size_t>(image.width);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(job.png, image.rgb.data() + static_cast<std::size_t>(y) * stride);
  }
  png_write_end(job.png, job.info);
}

bool run_png_write(PngWriteJob& job) {
  if (setjmp(png_jmpbuf(job.png))) return false;
  write_png_body(job);
  return true;
}

// ---- reading ----

struct PngReadJob {
  const std::vector<std::uint8_t>* file = nullptr;
  std::size_t offset = 0;
  std::vector<std::uint8_t>* pixels = nullptr;
  std::vector<png_bytep>* rows = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int channels = 0;
  int bit_depth = 0;
  bool unsupported_format = false;
  // > 0: the size the image must have, checked from its header before any row is decoded (a
  // tiny file can declare 100000 × 100000 pixels).
  png_uint_32 expected_width = 0;
  png_uint_32 expected_height = 0;
  bool wrong_size = false;
};

void on_png_read(png_structp png, png_bytep data, png_size_t length) {
  auto* job = static_cast<PngReadJob*>(png_get_io_ptr(png));
  if (job->file->size() - job->offset < length) png_error(png, "unexpected end of file");
  std::memcpy(data, job->file->data() + job->offset, length);
  job->offset += length;
}

[[gnu::noinline]] void read_png_body(PngReadJob& job) {
  png_set_read_fn(job.png, &job, on_png_read);
  png_read_info(job.png, job.info);
  job.width = png_get_image_width(job.png, job.info);
  job.height = png_get_image_height(job.png, job.info);
  if (job.expected_width > 0 &&
      (job.width != job.expected_width || job.height != job.expected_height)) {
    job.wrong_size = true;
    return;
  }
  const int colour_type = png_get_color_type(job.png, job.info);
  const int bit_depth = png_get_bit_depth(job.png, job.info);
  if (colour_type == PNG_COLOR_TYPE_PALETTE) {
    png_set_palette_to_rgb(job.png);
  } else if ((colour_type & PNG_COLOR_MASK_COLOR) != 0 && bit_depth == 16) {
    job.unsupported_format = true;
    return;
  } else if (bit_depth < 8) {
    // One byte per pixel holding the raw value; png_set_expand would rescale 1 to 255.
    png_set_packing(job.png);
  }
  png_set_interlace_handling(job.png);
  png_read_update_info(job.png, job.info);
  job.width = png_get_image_width(job.png, job.info);
  job.height = png_get_image_height(job.png, job.info);
  job.channels = png_get_channels(job.png, job.info);
  job.bit_depth = png_get_bit_depth(job.png, job.info);
  const std::size_t row_bytes = png_get_rowbytes(job.png, job.info);
  job.pixels->resize(row_bytes * job.height);
  job.rows->resize(job.height);
  for (png_uint_32 y = 0; y < job.height; ++y) {
    (*job.rows)[y] = job.pixels->data() + y * row_bytes;
  }
  png_read_image(job.png, job.rows->data());
  png_read_end(job.png, nullptr);
}

bool run_png_read(PngReadJob& job) {
  if (setjmp(png_jmpbuf(job.png))) return false;
  read_png_body(job);
  return true;
}

std::vector<std::uint8_t> read_whole_file(const std::filesystem::path& path) {
  if (const std::string problem = input_file_problem(path); !problem.empty()) {
    throw std::runtime_error(fmt::format("cannot read '{}': it {}", path.string(), problem));
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(fmt::format(
        "cannot open '{}': {}", path.string(),
        std::error_code(errno != 0 ? errno : ENOENT, std::generic_category()).message()));
  }
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(fmt::format("cannot read '{}'", path.string()));
  return bytes;
}

}  // namespace

RgbImage::RgbImage(int width, int height, Rgb fill) : width(width), height(height) {
  if (width < 0 || height < 0) throw std::invalid_argument("RgbImage: negative size");
  rgb.resize(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

void RgbImage::fill_rect(int x, int y, int w, int h, Rgb colour) {
  const int x0 = std::max(x, 0);
  const int y0 = std::max(y, 0);
  const int x1 = std::min(x + w, width);
  const int y1 = std::min(y + h, height);
  for (int py = y0; py < y1; ++py) {
    for (int px = x0; px < x1; ++px) set(px, py, colour);
  }
}

std::vector<std::uint8_t> encode_png(const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0) {
    throw std::invalid_argument(
        fmt::format("encode_png: empty image ({}x{})", image.width, image.height));
  }
  if (image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * image.height) {
    throw std::invalid_argument(fmt::format("encode_png: {} bytes for a {}x{} RGB image",
                                            image.rgb.size(), image.width, image.height));
  }
  std::vector<std::uint8_t> out;
  // Frames are mostly flat areas and compress well; a tenth of the raw size is a fair guess.
  out.reserve(image.rgb.size() / 10 + 1024);
  PngErrorSink sink;
  PngWriteJob job;
  job.image = &image;
  job.out = &out;
  job.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
  if (job.png == nullptr) throw std::runtime_error("encode_png: cannot create libpng writer");
  // A guard, not a plain call after run_png_write: growing `out` may throw std::bad_alloc.
  struct WriteStructGuard {
    PngWriteJob& job;
    ~WriteStructGuard() { png_destroy_write_struct(&job.png, &job.info); }
  } guard{job};
  job.info = png_create_info_struct(job.png);
  const bool ok = job.info != nullptr && run_png_write(job);
  if (!ok) throw std::runtime_error(fmt::format("encode_png: libpng: {}", sink.message));
  return out;
}

void write_png_atomically(const std::filesystem::path& path, const RgbImage& image) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = encode_png(image);
  } catch (const std::exception& error) {
    throw std::runtime_error(fmt::format("cannot write '{}': {}", path.string(), error.what()));
  }
  write_binary_atomically(path, bytes);
}

std::vector<std::uint32_t> read_png_ids(const std::filesystem::path& path, int& width, int& height,
                                        int expected_width, int expected_height) {
  const std::vector<std::uint8_t> file = read_whole_file(path);
  constexpr std::size_t kSignatureBytes = 8;
  if (file.size() < kSignatureBytes || png_sig_cmp(file.data(), 0, kSignatureBytes) != 0) {
    throw std::runtime_error(fmt::format("'{}' is not a PNG file", path.string()));
  }
  std::vector<std::uint8_t> pixels;
  std::vector<png_bytep> rows;
  PngErrorSink sink;
  PngReadJob job;
  job.file = &file;
  job.pixels = &pixels;
  job.rows = &rows;
  job.expected_width = static_cast<png_uint_32>(std::max(expected_width, 0));
  job.expected_height = static_cast<png_uint_32>(std::max(expected_height, 0));
  job.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
  if (job.png == nullptr) {
    throw std::runtime_error(fmt::format("cannot read '{}': no libpng reader", path.string()));
  }
  // A guard, not a plain call after run_png_read: resizing `pixels` may throw std::bad_alloc.
  struct ReadStructGuard {
    PngReadJob& job;
    ~ReadStructGuard() { png_destroy_read_struct(&job.png, &job.info, nullptr); }
  } guard{job};
  job.info = png_create_info_struct(job.png);
  const bool ok = job.info != nullptr && run_png_read(job);
  if (!ok) {
    throw std::runtime_error(fmt::format("cannot read PNG '{}': {}", path.string(), sink.message));
  }
  if (job.wrong_size) {
    width = static_cast<int>(std::min<png_uint_32>(job.width, 2147483647u));
    height = static_cast<int>(std::min<png_uint_32>(job.height, 2147483647u));
    throw PngSizeMismatch(fmt::format("'{}' is {}×{}, the lattice is {}×{}", path.string(),
                                      job.width, job.height, expected_width, expected_height));
  }
  if (job.unsupported_format) {
    throw std::runtime_error(fmt::format(
        "cannot read cell ids from '{}': 16-bit colour PNGs are not supported (use 8-bit RGB "
        "or 8/16-bit greyscale)",
        path.string()));
  }

  const int w = static_cast<int>(job.width);
  const int h = static_cast<int>(job.height);
  const int bytes_per_sample = job.bit_depth == 16 ? 2 : 1;
  const std::size_t row_bytes = static_cast<std::size_t>(w) * job.channels * bytes_per_sample;
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(w) * h);
  for (int row = 0; row < h; ++row) {
    const std::uint8_t* in = pixels.data() + static_cast<std::size_t>(row) * row_bytes;
    // Image row 0 is the top; lattice row 0 is the bottom.
    std::uint32_t* out = ids.data() + static_cast<std::size_t>(h - 1 - row) * w;
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = in + static_cast<std::size_t>(x) * job.channels * bytes_per_sample;
      if (job.channels >= 3) {
        out[x] = (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2];
      } else if (bytes_per_sample == 2) {
        out[x] = (std::uint32_t{p[0]} << 8) | p[1];  // PNG samples are big-endian
      } else {
        out[x] = p[0];
      }
    }
  }
  width = w;
  height = h;
  return ids;
}

RgbImage encode_ids_rgb(int width, int height, std::span<const CellId> ids) {
  if (width <= 0 || height <= 0 ||
      ids.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument(
        fmt::format("encode_ids_rgb: {} ids for a {}x{} lattice", ids.size(), width, height));
  }
  RgbImage image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const CellId id = ids[static_cast<std::size_t>(y) * width + x];
      if (id > 0xFFFFFFu) {
        throw std::invalid_argument(
            fmt::format("encode_ids_rgb: cell id {} does not fit in 24 bits", id));
      }
      image.set(x, height - 1 - y, static_cast<std::uint8_t>(id >> 16),
                static_cast<std::uint8_t>(id >> 8), static_cast<std::uint8_t>(id));
    }
  }
  return image;
}

}  // namespace cellmatrix
