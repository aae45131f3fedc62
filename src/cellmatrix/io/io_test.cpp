#include <fmt/format.h>
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cellmatrix/core/error.hpp"
#include "cellmatrix/core/ids.hpp"
#include "cellmatrix/io/atomic_file.hpp"
#include "cellmatrix/io/base64.hpp"
#include "cellmatrix/io/csv_grid.hpp"
#include "cellmatrix/io/csv_reader.hpp"
#include "cellmatrix/io/csv_writer.hpp"
#include "cellmatrix/io/frame_renderer.hpp"
#include "cellmatrix/io/png_writer.hpp"
#include "cellmatrix/io/vti_writer.hpp"

namespace cellmatrix {
namespace {

namespace fs = std::filesystem;

// Each test gets its own empty folder, so "no stray files" checks are meaningful.
class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / fmt::format("cellmatrix_io_test_{}_{}_{}", ::getpid(),
                                                   info->test_suite_name(), info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> files_in_dir() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// ---- atomic files ----

TEST_F(IoTest, WriteFileAtomicallyReplacesContentAndLeavesNoTemp) {
  const fs::path path = dir_ / "summary.json";
  write_file_atomically(path, "old");
  write_file_atomically(path, "new contents");
  EXPECT_EQ(read_text(path), "new contents");
  EXPECT_EQ(files_in_dir(), std::vector<std::string>{"summary.json"});
}

TEST_F(IoTest, WriteBinaryAtomically) {
  const fs::path path = dir_ / "blob.bin";
  const std::vector<std::uint8_t> bytes = {0, 1, 2, 255, 0, 10};
  write_binary_atomically(path, bytes);
  const std::string text = read_text(path);
  ASSERT_EQ(text.size(), bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    EXPECT_EQ(static_cast<std::uint8_t>(text[i]), bytes[i]);
  }
  EXPECT_EQ(files_in_dir(), std::vector<std::string>{"blob.bin"});
}

TEST_F(IoTest, WriteFileAtomicallyNamesThePathOnError) {
  const fs::path path = dir_ / "missing_folder" / "x.txt";
  try {
    write_file_atomically(path, "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("missing_folder"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("No such file"), std::string::npos) << error.what();
  }
}

// A link planted at the temp name (a run folder's checks found none, then one appeared) is not
// written through: the write fails naming the temp file, and the link's target is untouched.
TEST_F(IoTest, AtomicWriteDoesNotFollowALinkAtTheTempName) {
  const fs::path target = dir_ / "elsewhere.txt";
  write_file_atomically(target, "precious");
  const fs::path path = dir_ / "a.txt";
  fs::create_symlink(target, fmt::format("{}.tmp.{}", path.string(), ::getpid()));
  try {
    write_file_atomically(path, "new");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("a.txt.tmp."), std::string::npos) << error.what();
  }
  EXPECT_EQ(read_text(target), "precious");
  EXPECT_FALSE(fs::exists(path));
}

// ---- CSV ----

TEST_F(IoTest, CsvWriterDoesNotFollowALinkAtThePartialFile) {
  const fs::path target = dir_ / "elsewhere.txt";
  write_file_atomically(target, "precious");
  fs::create_symlink(target, dir_ / "cells.csv.partial");
  EXPECT_THROW(CsvWriter(dir_ / "cells.csv", {"a"}), std::runtime_error);
  EXPECT_EQ(read_text(target), "precious");
}

TEST_F(IoTest, CsvWriterWritesHeaderAndRowsOnFinalize) {
  const fs::path path = dir_ / "cells.csv";
  CsvWriter csv(path, {"mcs", "cell", "kind", "area", "ratio", "flag", "small"});
  EXPECT_EQ(csv.column_count(), 7u);
  csv.row({0, 1u, "epi", 50.0, 0.1, true, 0.1f});
  csv.row({-5, std::numeric_limits<std::uint64_t>::max(), std::string("with,comma"), 1.0 / 3.0,
           1e-300, false, 2.5f});
  csv.row({std::int64_t{7}, std::uint16_t{3}, "say \"hi\"", -0.0,
           std::numeric_limits<double>::infinity(), true, 1.0f});
  EXPECT_EQ(csv.rows_written(), 3u);
  csv.flush();
  EXPECT_TRUE(fs::exists(csv.partial_path()));
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(csv.partial_path().filename().string(), "cells.csv.partial");
  csv.finalize();
  EXPECT_TRUE(csv.finalized());
  EXPECT_EQ(files_in_dir(), std::vector<std::string>{"cells.csv"});
  const std::string expected =
      "mcs,cell,kind,area,ratio,flag,small\n"
      "0,1,epi,50,0.1,1,0.1\n"
      "-5,18446744073709551615,\"with,comma\",0.3333333333333333,1e-300,0,2.5\n"
      "7,3,\"say \"\"hi\"\"\",-0,inf,1,1\n";
  EXPECT_EQ(read_text(path), expected);
  csv.finalize();  // a no-op
  EXPECT_THROW(csv.row({1, 2, "x", 1.0, 2.0, true, 1.0f}), std::logic_error);
}

// What CsvWriter writes, read_csv_table reads back field for field (quotes, commas, empty
// fields), and a row of the wrong width is named by file and line.
TEST_F(IoTest, CsvReaderReadsBackWhatCsvWriterWrites) {
  const fs::path path = dir_ / "t.csv";
  {
    CsvWriter csv(path, {"mcs", "kind", "note"});
    csv.row({0, "epi", "plain"});
    csv.row({5, std::string("with,comma"), "say \"hi\""});
    csv.row({10, "", ""});
    csv.finalize();
  }
  const std::optional<CsvTable> table = read_csv_table(path);
  ASSERT_TRUE(table);
  EXPECT_EQ(table->header, (std::vector<std::string>{"mcs", "kind", "note"}));
  ASSERT_EQ(table->rows.size(), 3u);
  EXPECT_EQ(table->rows[1], (std::vector<std::string>{"5", "with,comma", "say \"hi\""}));
  EXPECT_EQ(table->rows[2], (std::vector<std::string>{"10", "", ""}));
  EXPECT_EQ(table->column("note"), 2u);
  EXPECT_FALSE(table->column("area"));
  EXPECT_FALSE(read_csv_table(dir_ / "missing.csv"));

  std::ofstream(dir_ / "bad.csv") << "a,b\n1,2\n\n3\n";
  try {
    read_csv_table(dir_ / "bad.csv");
    ADD_FAILURE() << "a short row was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(e.located_message().find("bad.csv:4: row has 1 fields, the header 2"),
              std::string::npos)
        << e.located_message();
  }
  EXPECT_EQ(split_csv_line(""), std::vector<std::string>{""});
  EXPECT_EQ(split_csv_line("\"a\"\"b\",c,"), (std::vector<std::string>{"a\"b", "c", ""}));
}

// A grid file's first line is the top row; a trailing comma is an empty, non-numeric field
// (it was dropped, reading "1,2," as two values); the check's complaint names file and line.
TEST_F(IoTest, CsvGridReadsTopRowFirstAndRefusesEmptyFields) {
  std::ofstream(dir_ / "grid.csv") << "1,2,3\r\n\n4, 5 ,6\n";
  const CsvGrid grid = read_csv_grid(dir_ / "grid.csv");
  EXPECT_EQ(grid.width, 3);
  EXPECT_EQ(grid.height, 2);
  EXPECT_EQ(grid.values, (std::vector<double>{4, 5, 6, 1, 2, 3}));
  const auto error_of = [&](const std::string& text, const auto& check) {
    std::ofstream(dir_ / "bad.csv") << text;
    try {
      read_csv_grid(dir_ / "bad.csv", check);
    } catch (const InputError& e) {
      return e.located_message();
    }
    return std::string("no error");
  };
  const std::function<std::string(double)> any;
  EXPECT_NE(error_of("1,2,3\n4,5,\n", any).find("bad.csv:2: not a number: ''"), std::string::npos);
  EXPECT_NE(error_of("1,2\n4,5,6\n", any).find("bad.csv:2: row has 3 values, the first row 2"),
            std::string::npos);
  const std::function<std::string(double)> positive = [](double v) {
    return v > 0 ? std::string() : std::string("not positive");
  };
  EXPECT_NE(error_of("1,2\n4,-5\n", positive).find("bad.csv:2: not positive: '-5'"),
            std::string::npos);
}

TEST_F(IoTest, CsvDoublesRoundTrip) {
  const fs::path path = dir_ / "t.csv";
  const std::vector<double> values = {
      0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e17, 6.02214076e23, -1.2345678901234567e-8, 5e-324};
  {
    CsvWriter csv(path, {"v"});
    for (const double v : values) csv.row({v});
    csv.finalize();
  }
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "v");
  for (const double v : values) {
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(std::strtod(line.c_str(), nullptr), v) << line;
  }
}

TEST_F(IoTest, CsvWriterChecksColumnCount) {
  CsvWriter csv(dir_ / "t.csv", {"a", "b"});
  EXPECT_THROW(csv.row({1}), std::logic_error);
  EXPECT_THROW(csv.row({1, 2, 3}), std::logic_error);
  csv.row({1, 2});
  EXPECT_EQ(csv.rows_written(), 1u);
}

TEST_F(IoTest, CsvWriterRejectsBadHeaders) {
  EXPECT_THROW(CsvWriter(dir_ / "t.csv", {}), std::logic_error);
  EXPECT_THROW(CsvWriter(dir_ / "t.csv", {"a", "b", "a"}), std::logic_error);
  EXPECT_THROW(CsvWriter(dir_ / "no" / "t.csv", {"a"}), std::runtime_error);
}

TEST_F(IoTest, CsvWriterWithoutFinalizeLeavesOnlyThePartialFile) {
  const fs::path path = dir_ / "cells.csv";
  {
    CsvWriter csv(path, {"a", "b"});
    csv.row({1, 2.5});
    csv.row({3, 4.5});
  }
  EXPECT_EQ(files_in_dir(), std::vector<std::string>{"cells.csv.partial"});
  EXPECT_EQ(read_text(dir_ / "cells.csv.partial"), "a,b\n1,2.5\n3,4.5\n");
}

TEST_F(IoTest, CsvWriterSpanRowsAndMove) {
  const fs::path path = dir_ / "t.csv";
  CsvWriter first(path, {"x", "name"});
  const std::vector<CsvValue> values = {12, "n"};
  first.row(values);
  CsvWriter second(std::move(first));
  second.row({13, "m"});
  second.finalize();
  EXPECT_EQ(read_text(path), "x,name\n12,n\n13,m\n");
}

TEST_F(IoTest, CsvWriterManyRows) {
  const fs::path path = dir_ / "big.csv";
  CsvWriter csv(path, {"i", "x"});
  constexpr int kRows = 100000;
  for (int i = 0; i < kRows; ++i) csv.row({i, i * 0.5});
  csv.finalize();
  const std::string text = read_text(path);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), kRows + 1);
  EXPECT_NE(text.find("\n99999,49999.5\n"), std::string::npos);
}

// ---- PNG ----

// Decodes a PNG with libpng's simplified API into 8-bit RGB, top row first.
RgbImage decode_png_rgb(const fs::path& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    ADD_FAILURE() << "libpng: " << image.message;
    return {};
  }
  image.format = PNG_FORMAT_RGB;
  RgbImage out(static_cast<int>(image.width), static_cast<int>(image.height));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) {
    ADD_FAILURE() << "libpng: " << image.message;
  }
  return out;
}

// Writes a PNG with libpng's simplified API; `format` is a PNG_FORMAT_* value.
void write_test_png(const fs::path& path, int width, int height, png_uint_32 format,
                    const void* pixels, const void* colormap = nullptr, int colormap_entries = 0) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = format;
  image.colormap_entries = static_cast<png_uint_32>(colormap_entries);
  ASSERT_TRUE(png_image_write_to_file(&image, path.c_str(), 0, pixels, 0, colormap))
      << image.message;
}

TEST_F(IoTest, WritePngProducesReadableImageOfTheRightSize) {
  RgbImage image(7, 4, {10, 20, 30});
  image.set(0, 0, 255, 0, 0);
  image.set(6, 3, {0, 0, 255});
  const fs::path path = dir_ / "frame.png";
  write_png_atomically(path, image);
  EXPECT_EQ(files_in_dir(), std::vector<std::string>{"frame.png"});
  const RgbImage back = decode_png_rgb(path);
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 4);
  EXPECT_EQ(back.rgb, image.rgb);
  // Deterministic bytes: the same image gives the same file.
  EXPECT_EQ(encode_png(image), encode_png(image));
}

TEST_F(IoTest, EncodePngRejectsBadImages) {
  EXPECT_THROW(encode_png(RgbImage()), std::invalid_argument);
  RgbImage bad(2, 2);
  bad.rgb.pop_back();
  EXPECT_THROW(encode_png(bad), std::invalid_argument);
  EXPECT_THROW(write_png_atomically(dir_ / "x.png", bad), std::runtime_error);
}

TEST_F(IoTest, PngIdsRoundTripInLatticeOrder) {
  const int w = 3;
  const int h = 2;
  // Lattice order: row y = 0 (bottom) first.
  const std::vector<CellId> ids = {0, 1, 70000, 0xABCDEF, 255, 65536};
  const RgbImage image = encode_ids_rgb(w, h, ids);
  // The bottom lattice row is the bottom image row.
  EXPECT_EQ(image.get(1, 1), (Rgb{0, 0, 1}));
  EXPECT_EQ(image.get(0, 0), (Rgb{0xAB, 0xCD, 0xEF}));
  const fs::path path = dir_ / "ids.png";
  write_png_atomically(path, image);
  int width = 0;
  int height = 0;
  EXPECT_EQ(read_png_ids(path, width, height), ids);
  EXPECT_EQ(width, w);
  EXPECT_EQ(height, h);

  const std::vector<CellId> too_big = {0x1000000u};
  EXPECT_THROW(encode_ids_rgb(1, 1, too_big), std::invalid_argument);
  EXPECT_THROW(encode_ids_rgb(2, 1, too_big), std::invalid_argument);
}

TEST_F(IoTest, ReadPngIdsFromGreyImages) {
  // Image rows top first: the top row becomes lattice row 1.
  const std::vector<std::uint8_t> grey8 = {1, 2, 3, 4, 5, 250};
  write_test_png(dir_ / "g8.png", 3, 2, PNG_FORMAT_GRAY, grey8.data());
  int width = 0;
  int height = 0;
  EXPECT_EQ(read_png_ids(dir_ / "g8.png", width, height),
            (std::vector<std::uint32_t>{4, 5, 250, 1, 2, 3}));
  EXPECT_EQ(width, 3);
  EXPECT_EQ(height, 2);

  const std::vector<std::uint16_t> grey16 = {0, 300, 65535, 1000};
  write_test_png(dir_ / "g16.png", 2, 2, PNG_FORMAT_LINEAR_Y, grey16.data());
  EXPECT_EQ(read_png_ids(dir_ / "g16.png", width, height),
            (std::vector<std::uint32_t>{65535, 1000, 0, 300}));

  // Alpha is ignored.
  const std::vector<std::uint8_t> rgba = {0, 0, 7, 0, 1, 0, 0, 255};
  write_test_png(dir_ / "rgba.png", 2, 1, PNG_FORMAT_RGBA, rgba.data());
  EXPECT_EQ(read_png_ids(dir_ / "rgba.png", width, height),
            (std::vector<std::uint32_t>{7, 0x10000}));
}

TEST_F(IoTest, ReadPngIdsFromPaletteImage) {
  const std::vector<std::uint8_t> palette = {0, 0, 0, 0, 0, 5, 1, 2, 3};
  const std::vector<std::uint8_t> indices = {0, 1, 2, 1};
  write_test_png(dir_ / "pal.png", 4, 1, PNG_FORMAT_RGB_COLORMAP, indices.data(), palette.data(),
                 3);
  int width = 0;
  int height = 0;
  EXPECT_EQ(read_png_ids(dir_ / "pal.png", width, height),
            (std::vector<std::uint32_t>{0, 5, 0x010203, 5}));
}

TEST_F(IoTest, ReadPngIdsErrorsNameTheFile) {
  auto expect_error_naming = [](const fs::path& path, const std::string& text) {
    int width = 0;
    int height = 0;
    try {
      read_png_ids(path, width, height);
      ADD_FAILURE() << "expected an error for " << path;
    } catch (const std::runtime_error& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(path.filename().string()), std::string::npos) << message;
      EXPECT_NE(message.find(text), std::string::npos) << message;
    }
  };
  expect_error_naming(dir_ / "missing.png", "No such file");
  write_file_atomically(dir_ / "text.png", "this is not a png");
  expect_error_naming(dir_ / "text.png", "not a PNG");
  const std::vector<std::uint16_t> rgb16(3 * 4, 1);
  write_test_png(dir_ / "rgb16.png", 2, 2, PNG_FORMAT_LINEAR_RGB, rgb16.data());
  expect_error_naming(dir_ / "rgb16.png", "16-bit colour");
  // A truncated file.
  const std::vector<std::uint8_t> png = encode_png(RgbImage(20, 20, {1, 2, 3}));
  write_binary_atomically(dir_ / "cut.png", std::span(png).first(png.size() / 2));
  expect_error_naming(dir_ / "cut.png", "cannot read PNG");
}

// ---- frames ----

int brightness(Rgb c) {
  return c.r + c.g + c.b;
}

// A 4 × 3 lattice (y = 0 first):
//   y = 2:  0 0 0 0
//   y = 1:  1 1 2 0
//   y = 0:  1 1 2 2
struct SmallLattice {
  int width = 4;
  int height = 3;
  std::vector<CellId> cells = {1, 1, 2, 2, 1, 1, 2, 0, 0, 0, 0, 0};
  std::vector<KindId> kinds = {0, 1, 2};
  FrameInput input() const {
    FrameInput in;
    in.width = width;
    in.height = height;
    in.cells = cells;
    in.kind_of_cell = kinds;
    in.spacing_um = 2.0;
    return in;
  }
};

// The centre pixel of a site's block for pixels_per_site = 3.
Rgb site_centre(const RgbImage& image, int x, int y, int lattice_height) {
  return image.get(3 * x + 1, 3 * (lattice_height - 1 - y) + 1);
}

TEST(FrameRendererTest, SizeColoursAndOrientation) {
  const SmallLattice lattice;
  FrameStyle style;
  style.draw_scale_bar = false;
  const RgbImage image = render_frame(lattice.input(), style);
  EXPECT_EQ(image.width, 12);
  EXPECT_EQ(image.height, 9);
  EXPECT_EQ(image.rgb.size(), 12u * 9u * 3u);

  EXPECT_EQ(site_centre(image, 0, 2, 3), kMediumColour);
  EXPECT_EQ(site_centre(image, 3, 1, 3), kMediumColour);
  const Rgb cell1 = site_centre(image, 0, 0, 3);
  const Rgb cell2 = site_centre(image, 2, 0, 3);
  EXPECT_EQ(cell1, cell_colour(1, 1));
  EXPECT_EQ(cell2, cell_colour(2, 2));
  EXPECT_NE(cell1, kMediumColour);
  EXPECT_NE(cell2, kMediumColour);
  EXPECT_NE(cell1, cell2);
  // Kind 1 is reddish, kind 2 bluish.
  EXPECT_GT(cell1.r, cell1.b);
  EXPECT_GT(cell2.b, cell2.r);

  // Lattice row 0 is drawn at the bottom: the bottom-left image pixel block is cell 1, the top
  // row of the image is medium.
  EXPECT_EQ(image.get(1, 7), cell1);
  EXPECT_EQ(image.get(1, 1), kMediumColour);
  EXPECT_EQ(image.get(10, 7), cell2);  // site (3, 0)
}

TEST(FrameRendererTest, BoundariesAreDark) {
  const SmallLattice lattice;
  FrameStyle style;
  style.draw_scale_bar = false;
  const RgbImage image = render_frame(lattice.input(), style);
  // Site (1, 0) of cell 1 borders cell 2 on its right: its right pixel column is a boundary.
  const Rgb boundary = image.get(3 * 1 + 2, 3 * 2 + 1);
  EXPECT_EQ(boundary, kBoundaryColour);
  EXPECT_LT(brightness(boundary), brightness(site_centre(image, 1, 0, 3)));
  // ...and its left column borders cell 1 itself: no boundary there.
  EXPECT_EQ(image.get(3 * 1, 3 * 2 + 1), cell_colour(1, 1));
  // Site (0, 1) has medium above it: its top pixel row is a boundary, and so is the bottom
  // pixel row of the medium site (0, 2) above.
  EXPECT_EQ(image.get(1, 3), kBoundaryColour);
  EXPECT_EQ(image.get(1, 2), kBoundaryColour);
  // The lattice border gets no boundary.
  EXPECT_EQ(image.get(0, 7), cell_colour(1, 1));

  style.draw_boundaries = false;
  const RgbImage plain = render_frame(lattice.input(), style);
  EXPECT_EQ(plain.get(3 * 1 + 2, 3 * 2 + 1), cell_colour(1, 1));
}

TEST(FrameRendererTest, OnePixelPerSiteDarkensOutlineSites) {
  const SmallLattice lattice;
  FrameStyle style;
  style.pixels_per_site = 1;
  style.draw_scale_bar = false;
  const RgbImage image = render_frame(lattice.input(), style);
  EXPECT_EQ(image.width, 4);
  EXPECT_EQ(image.height, 3);
  // Site (1, 0) touches cell 2: darker than its cell's colour. Medium stays clean.
  EXPECT_LT(brightness(image.get(1, 2)), brightness(cell_colour(1, 1)));
  EXPECT_EQ(image.get(0, 0), kMediumColour);
}

TEST(FrameRendererTest, ScaleBarIsBlackAndLabelled) {
  const int w = 100;
  const int h = 60;
  std::vector<CellId> cells(w * h, kMediumCell);
  const std::vector<KindId> kinds = {0};
  FrameInput input;
  input.width = w;
  input.height = h;
  input.cells = cells;
  input.kind_of_cell = kinds;
  input.spacing_um = 2.0;
  const RgbImage image = render_frame(input);  // 300 × 180 pixels, text scale 1
  // Lattice 200 µm wide: a 20 µm bar = 10 sites = 30 pixels, 3 pixels thick, 4 pixels from the
  // left and bottom edges.
  EXPECT_DOUBLE_EQ(auto_scale_bar_um(200.0), 20.0);
  for (int x = 4; x < 34; ++x) {
    for (int y = 173; y < 176; ++y) EXPECT_EQ(image.get(x, y), kTextColour) << x << "," << y;
  }
  EXPECT_NE(image.get(34, 174), kTextColour);
  EXPECT_NE(image.get(4, 176), kTextColour);
  EXPECT_NE(image.get(4, 172), kTextColour);
  // The label "20 um" sits above the bar.
  int label_pixels = 0;
  for (int y = 150; y < 171; ++y) {
    for (int x = 0; x < 60; ++x) label_pixels += image.get(x, y) == kTextColour;
  }
  EXPECT_GT(label_pixels, 20);

  FrameStyle fixed;
  fixed.scale_bar_um = 50;  // 25 sites = 75 pixels
  const RgbImage image50 = render_frame(input, fixed);
  EXPECT_EQ(image50.get(78, 174), kTextColour);
  EXPECT_NE(image50.get(79, 174), kTextColour);
}

TEST(FrameRendererTest, McsLabel) {
  const SmallLattice lattice;
  std::vector<CellId> cells(80 * 40, kMediumCell);
  FrameInput input = lattice.input();
  input.width = 80;
  input.height = 40;
  input.cells = cells;
  auto black_pixels_top_left = [](const RgbImage& image) {
    int count = 0;
    for (int y = 0; y < 15; ++y) {
      for (int x = 0; x < 60; ++x) count += image.get(x, y) == kTextColour;
    }
    return count;
  };
  EXPECT_EQ(black_pixels_top_left(render_frame(input)), 0);
  input.mcs = 1200;
  EXPECT_GT(black_pixels_top_left(render_frame(input)), 30);
}

TEST(FrameRendererTest, AutoScaleBarLengths) {
  EXPECT_DOUBLE_EQ(auto_scale_bar_um(1000.0), 200.0);
  EXPECT_DOUBLE_EQ(auto_scale_bar_um(37.0), 5.0);
  EXPECT_DOUBLE_EQ(auto_scale_bar_um(250.0), 50.0);
  EXPECT_DOUBLE_EQ(auto_scale_bar_um(0.3), 0.05);
  EXPECT_EQ(fmt::format("{}", auto_scale_bar_um(0.3)), "0.05");
  EXPECT_EQ(auto_scale_bar_um(0.0), 0.0);
}

TEST(FrameRendererTest, PaletteAndJitter) {
  EXPECT_EQ(kind_colour(kMediumKind), kMediumColour);
  EXPECT_EQ(kind_colour(9), kind_colour(1));
  EXPECT_EQ(cell_colour(kMediumCell, 3), kMediumColour);
  EXPECT_EQ(cell_colour(17, 1), cell_colour(17, 1));
  int distinct = 0;
  for (CellId id = 2; id < 12; ++id) distinct += !(cell_colour(id, 1) == cell_colour(1, 1));
  EXPECT_GE(distinct, 8);
}

TEST(FrameRendererTest, RejectsBadInput) {
  const SmallLattice lattice;
  FrameInput input = lattice.input();
  const std::vector<KindId> too_few = {0, 1};
  input.kind_of_cell = too_few;
  EXPECT_THROW(render_frame(input), std::invalid_argument);
  input = lattice.input();
  input.width = 5;
  EXPECT_THROW(render_frame(input), std::invalid_argument);
  input = lattice.input();
  FrameStyle style;
  style.pixels_per_site = 0;
  EXPECT_THROW(render_frame(input, style), std::invalid_argument);
}

// ---- chemical field maps ----

TEST(FieldColourMapTest, EndsAndMidpoints) {
  EXPECT_EQ(field_colour(0.0, FieldColourMap::kGrey), (Rgb{255, 255, 255}));
  EXPECT_EQ(field_colour(1.0, FieldColourMap::kGrey), (Rgb{0, 0, 0}));
  EXPECT_EQ(field_colour(0.5, FieldColourMap::kGrey), (Rgb{128, 128, 128}));  // 127.5 rounds up
  EXPECT_EQ(field_colour(0.0, FieldColourMap::kColour), (Rgb{68, 1, 84}));
  EXPECT_EQ(field_colour(0.5, FieldColourMap::kColour), (Rgb{33, 145, 140}));
  EXPECT_EQ(field_colour(1.0, FieldColourMap::kColour), (Rgb{253, 231, 37}));
  // Half-way between the anchors at 0 and 1/8.
  EXPECT_EQ(field_colour(1.0 / 16, FieldColourMap::kColour), (Rgb{70, 23, 104}));
  for (const FieldColourMap map : {FieldColourMap::kGrey, FieldColourMap::kColour}) {
    EXPECT_EQ(field_colour(-3.0, map), field_colour(0.0, map));
    EXPECT_EQ(field_colour(std::nan(""), map), field_colour(0.0, map));
    EXPECT_EQ(field_colour(7.0, map), field_colour(1.0, map));
  }
}

TEST(FieldColourMapTest, LightnessIsMonotonic) {
  // Grey gets darker with concentration; the colour map lighter (readable when printed grey).
  for (int i = 1; i <= 64; ++i) {
    const double t0 = (i - 1) / 64.0, t1 = i / 64.0;
    EXPECT_LT(brightness(field_colour(t1, FieldColourMap::kGrey)),
              brightness(field_colour(t0, FieldColourMap::kGrey)))
        << t1;
    EXPECT_GT(brightness(field_colour(t1, FieldColourMap::kColour)),
              brightness(field_colour(t0, FieldColourMap::kColour)))
        << t1;
  }
}

TEST(FieldColourMapTest, AutoAndFixedScale) {
  const std::vector<double> values = {
      0.0, 1.0, 2.0, 4.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()};
  EXPECT_EQ(field_scale_max(values), 4.0);  // non-finite values are not the maximum
  const std::vector<Rgb> automatic = field_colours(values, FieldColourMap::kGrey, 0.0);
  ASSERT_EQ(automatic.size(), values.size());
  EXPECT_EQ(automatic[0], (Rgb{255, 255, 255}));
  EXPECT_EQ(automatic[2], (Rgb{128, 128, 128}));
  EXPECT_EQ(automatic[3], (Rgb{0, 0, 0}));
  EXPECT_EQ(automatic[4], (Rgb{255, 255, 255}));  // negative: the colour of 0
  EXPECT_EQ(automatic[5], (Rgb{255, 255, 255}));  // NaN: the colour of 0
  EXPECT_EQ(automatic[6], (Rgb{0, 0, 0}));        // +inf saturates
  const std::vector<Rgb> fixed = field_colours(values, FieldColourMap::kGrey, 8.0);
  EXPECT_EQ(fixed[3], (Rgb{128, 128, 128}));
  EXPECT_EQ(fixed[1], field_colour(1.0 / 8, FieldColourMap::kGrey));
  const std::vector<Rgb> saturated = field_colours(values, FieldColourMap::kColour, 2.0);
  EXPECT_EQ(saturated[2], field_colour(1.0, FieldColourMap::kColour));
  EXPECT_EQ(saturated[3], field_colour(1.0, FieldColourMap::kColour));
  // A field that is zero everywhere takes the colour of 0, not a division by zero.
  const std::vector<double> zeros(5, 0.0);
  for (const Rgb& c : field_colours(zeros, FieldColourMap::kColour, 0.0)) {
    EXPECT_EQ(c, field_colour(0.0, FieldColourMap::kColour));
  }
}

Rgb blend(Rgb under, Rgb over, double opacity) {
  auto channel = [&](int u, int o) {
    return static_cast<std::uint8_t>(std::lround(u + (o - u) * opacity));
  };
  return {channel(under.r, over.r), channel(under.g, over.g), channel(under.b, over.b)};
}

TEST(FrameRendererTest, UnderlayUnderMediumAndThroughCells) {
  const SmallLattice lattice;
  std::vector<Rgb> underlay;
  for (int i = 0; i < lattice.width * lattice.height; ++i) {
    underlay.push_back(field_colour(i / 11.0, FieldColourMap::kColour));
  }
  FrameInput input = lattice.input();
  input.underlay = underlay;
  FrameStyle style;
  style.draw_scale_bar = false;
  style.cell_opacity = 0.4;
  const RgbImage image = render_frame(input, style);
  // Medium sites show the map as it is; site (3, 1) is index 7, (2, 2) index 10.
  EXPECT_EQ(site_centre(image, 3, 1, 3), underlay[7]);
  EXPECT_EQ(site_centre(image, 2, 2, 3), underlay[10]);
  // Cell sites blend their colour over it: site (0, 0) of cell 1, site (2, 1) of cell 2.
  EXPECT_EQ(site_centre(image, 0, 0, 3), blend(underlay[0], cell_colour(1, 1), 0.4));
  EXPECT_EQ(site_centre(image, 2, 1, 3), blend(underlay[6], cell_colour(2, 2), 0.4));
  // Boundaries stay on top.
  EXPECT_EQ(image.get(3 * 1 + 2, 3 * 2 + 1), kBoundaryColour);

  style.cell_opacity = 1.0;
  EXPECT_EQ(site_centre(render_frame(input, style), 0, 0, 3), cell_colour(1, 1));
  style.cell_opacity = 0.0;
  EXPECT_EQ(site_centre(render_frame(input, style), 0, 0, 3), underlay[0]);

  input.medium_colour = underlay;
  EXPECT_THROW(render_frame(input, style), std::invalid_argument);
  input.medium_colour = {};
  input.underlay = std::span<const Rgb>(underlay).first(5);
  EXPECT_THROW(render_frame(input, style), std::invalid_argument);
}

TEST(FrameRendererTest, ColourBarAtTopRight) {
  const int w = 100, h = 60;
  const std::vector<CellId> cells(w * h, kMediumCell);
  const std::vector<KindId> kinds = {0};
  const std::vector<Rgb> underlay(cells.size(), Rgb{10, 200, 10});
  FrameInput input;
  input.width = w;
  input.height = h;
  input.cells = cells;
  input.kind_of_cell = kinds;
  input.underlay = underlay;
  input.colour_bar = ColourBar{FieldColourMap::kGrey, 0.25};
  FrameStyle style;
  style.draw_scale_bar = false;
  style.text_scale = 1;
  const RgbImage image = render_frame(input, style);
  // 300 px wide: the bar is 40 px, its right end 4 px from the edge, rows 4..7.
  EXPECT_EQ(image.get(300 - 4 - 40, 5), field_colour(0.0, FieldColourMap::kGrey));
  EXPECT_EQ(image.get(300 - 4 - 1, 5), field_colour(1.0, FieldColourMap::kGrey));
  EXPECT_EQ(image.get(300 - 4, 5), kTextColour);  // its frame
  // The labels "0" and "0.25" sit under the bar on the medium-coloured box; the rest of the
  // image keeps the underlay.
  int text_pixels = 0;
  for (int y = 10; y < 17; ++y)
    for (int x = 300 - 4 - 40; x < 300 - 4; ++x) text_pixels += image.get(x, y) == kTextColour;
  EXPECT_GT(text_pixels, 10);
  EXPECT_EQ(image.get(150, 30), (Rgb{10, 200, 10}));
  EXPECT_EQ(image.get(300 - 4 - 40 - 5, 5), (Rgb{10, 200, 10}));

  // No colour bar: the corner keeps the underlay.
  input.colour_bar.reset();
  EXPECT_EQ(render_frame(input, style).get(300 - 4 - 1, 5), (Rgb{10, 200, 10}));
}

TEST(FrameRendererTest, SiteToPixelAndDrawLine) {
  const PixelPoint corner = site_to_pixel(0, 0, 10, 3);
  EXPECT_DOUBLE_EQ(corner.x, 0);
  EXPECT_DOUBLE_EQ(corner.y, 30);
  const PixelPoint centre = site_to_pixel(2.5, 9.5, 10, 3);
  EXPECT_DOUBLE_EQ(centre.x, 7.5);
  EXPECT_DOUBLE_EQ(centre.y, 1.5);

  RgbImage image(10, 10, kMediumColour);
  const Rgb red{255, 0, 0};
  draw_line(image, 0.5, 2.5, 9.5, 2.5, red);
  for (int x = 0; x < 10; ++x) EXPECT_EQ(image.get(x, 2), red);
  EXPECT_EQ(image.get(0, 3), kMediumColour);
  draw_line(image, 0.5, 0.5, 9.5, 9.5, red);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(image.get(i, i), red);
  // Far outside or partly outside: clipped, no crash.
  draw_line(image, -1e12, -5, 1e12, -5, red);
  draw_line(image, -100, 5.5, 100, 5.5, red, 3);
  for (int x = 0; x < 10; ++x) EXPECT_EQ(image.get(x, 4), red);
  draw_line(image, std::nan(""), 0, 1, 1, red);
}

TEST_F(IoTest, SampleFrameRendersAndWrites) {
  // A 60 × 40 lattice with a few rectangular cells of three kinds.
  const int w = 60;
  const int h = 40;
  std::vector<CellId> cells(w * h, kMediumCell);
  std::vector<KindId> kinds = {0};
  CellId next = 1;
  for (int by = 0; by < 3; ++by) {
    for (int bx = 0; bx < 5; ++bx) {
      const CellId id = next++;
      kinds.push_back(static_cast<KindId>(1 + (bx + by) % 3));
      for (int y = 4 + by * 11; y < 4 + by * 11 + 10; ++y) {
        for (int x = 5 + bx * 10; x < 5 + bx * 10 + 9 + (bx % 2); ++x) cells[y * w + x] = id;
      }
    }
  }
  FrameInput input;
  input.width = w;
  input.height = h;
  input.cells = cells;
  input.kind_of_cell = kinds;
  input.spacing_um = 2.5;
  input.mcs = 1500;
  RgbImage image = render_frame(input);
  const PixelPoint a = site_to_pixel(5, 4, h, 3);
  const PixelPoint b = site_to_pixel(55, 36, h, 3);
  draw_line(image, a.x, a.y, b.x, b.y, {20, 20, 20});
  const fs::path path = dir_ / "frame.png";
  write_png_atomically(path, image);
  EXPECT_EQ(decode_png_rgb(path).rgb, image.rgb);
  // Keep a copy for a human look when asked to (CELLMATRIX_IO_SAMPLE=/tmp/io_sample.png).
  if (const char* sample = std::getenv("CELLMATRIX_IO_SAMPLE")) write_png_atomically(sample, image);
}

// ---- VTI ----

// RFC 4648 §10's test vectors, both ways, and malformed input refused.
TEST(Base64Test, Rfc4648VectorsBothWays) {
  const std::vector<std::pair<std::string, std::string>> vectors = {{"", ""},
                                                                    {"f", "Zg=="},
                                                                    {"fo", "Zm8="},
                                                                    {"foo", "Zm9v"},
                                                                    {"foob", "Zm9vYg=="},
                                                                    {"fooba", "Zm9vYmE="},
                                                                    {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors) {
    std::string out;
    Base64Encoder<std::string> encoder(out);
    for (const char c : plain) encoder.add(static_cast<std::uint8_t>(c));
    encoder.finish();
    EXPECT_EQ(out, encoded) << plain;
    const std::optional<std::vector<std::uint8_t>> bytes = decode_base64(encoded);
    ASSERT_TRUE(bytes) << encoded;
    EXPECT_EQ(std::string(bytes->begin(), bytes->end()), plain);
  }
  for (const char* bad : {"Zg=", "Zm9", "Z===", "Zm=v", "Zm9v*A=="}) {
    EXPECT_FALSE(decode_base64(bad)) << bad;
  }
  const std::optional<std::vector<std::uint8_t>> block = decode_base64_block("\n  Zm9v \n");
  ASSERT_TRUE(block);
  EXPECT_EQ(std::string(block->begin(), block->end()), "foo");
  EXPECT_TRUE(decode_base64_block(" \n")->empty());
  EXPECT_FALSE(decode_base64_block("Zm 9v"));
}

// The bytes of a base64 block between whitespace (the library's decoder, checked above).
std::vector<std::uint8_t> base64_bytes(std::string_view text) {
  const std::optional<std::vector<std::uint8_t>> bytes = decode_base64_block(text);
  EXPECT_TRUE(bytes) << "malformed base64";
  return bytes.value_or(std::vector<std::uint8_t>{});
}

// The text between the opening tag of the DataArray named `name` and its closing tag.
std::string data_array_body(const std::string& document, const std::string& name) {
  const std::size_t tag = document.find("Name=\"" + name + "\"");
  if (tag == std::string::npos) return {};
  const std::size_t begin = document.find('>', tag) + 1;
  const std::size_t end = document.find("</DataArray>", begin);
  return document.substr(begin, end - begin);
}

TEST_F(IoTest, VtiFileHasExtentsAndValues) {
  const std::vector<std::uint32_t> ids = {0, 1, 2, 3, 4, 4294967295u};
  const std::vector<double> pressure = {0.1, 1.0 / 3.0, -2.5e-12, 0, 1e300, 42};
  const std::vector<double> displacement = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const fs::path path = dir_ / "lattice.vti";
  write_vti_atomically(path, 3, 2, 2.5,
                       {{"cell_id", std::span<const std::uint32_t>(ids)},
                        {"pressure", std::span<const double>(pressure)},
                        {"displacement", std::span<const double>(displacement), 2}},
                       VtiEncoding::kAscii);
  EXPECT_EQ(files_in_dir(), std::vector<std::string>{"lattice.vti"});
  const std::string doc = read_text(path);
  EXPECT_NE(doc.find("<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
                     "header_type=\"UInt64\">"),
            std::string::npos);
  EXPECT_NE(doc.find("WholeExtent=\"0 3 0 2 0 0\""), std::string::npos);
  EXPECT_NE(doc.find("<Piece Extent=\"0 3 0 2 0 0\">"), std::string::npos);
  EXPECT_NE(doc.find("Spacing=\"2.5 2.5 2.5\""), std::string::npos);
  EXPECT_NE(doc.find("<CellData>"), std::string::npos);
  EXPECT_NE(doc.find("type=\"UInt32\" Name=\"cell_id\" NumberOfComponents=\"1\" format=\"ascii\""),
            std::string::npos);
  EXPECT_NE(doc.find("type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"2\""),
            std::string::npos);

  std::istringstream id_values(data_array_body(doc, "cell_id"));
  for (const std::uint32_t id : ids) {
    std::uint32_t v = 0;
    ASSERT_TRUE(id_values >> v);
    EXPECT_EQ(v, id);
  }
  std::istringstream p_values(data_array_body(doc, "pressure"));
  for (const double p : pressure) {
    std::string token;
    ASSERT_TRUE(p_values >> token);
    EXPECT_EQ(std::strtod(token.c_str(), nullptr), p) << token;
  }
  std::istringstream d_values(data_array_body(doc, "displacement"));
  for (const double d : displacement) {
    double v = 0;
    ASSERT_TRUE(d_values >> v);
    EXPECT_EQ(v, d);
  }
}

TEST(VtiTest, NonFiniteValuesGoBase64) {
  const std::vector<double> values = {1.5, std::nan(""), -std::numeric_limits<double>::infinity()};
  const std::string doc =
      vti_document(3, 1, 1.0, {{"f", std::span<const double>(values)}}, VtiEncoding::kAscii);
  EXPECT_NE(doc.find("Name=\"f\" NumberOfComponents=\"1\" format=\"binary\""), std::string::npos);
  const std::vector<std::uint8_t> bytes = base64_bytes(data_array_body(doc, "f"));
  ASSERT_EQ(bytes.size(), 8u + 3u * 8u);
  auto u64_at = [&](std::size_t offset) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | bytes[offset + i];
    return v;
  };
  EXPECT_EQ(u64_at(0), 24u);
  EXPECT_EQ(std::bit_cast<double>(u64_at(8)), 1.5);
  EXPECT_TRUE(std::isnan(std::bit_cast<double>(u64_at(16))));
  EXPECT_EQ(std::bit_cast<double>(u64_at(24)), -std::numeric_limits<double>::infinity());

  const std::vector<std::uint32_t> ids = {1, 2, 3, 0xFFFFFFFFu};
  const std::string b64 =
      vti_document(2, 2, 1.0, {{"id", std::span<const std::uint32_t>(ids)}}, VtiEncoding::kBase64);
  const std::vector<std::uint8_t> id_bytes = base64_bytes(data_array_body(b64, "id"));
  ASSERT_EQ(id_bytes.size(), 8u + 16u);
  EXPECT_EQ(id_bytes[0], 16);
  EXPECT_EQ(id_bytes[8], 1);
  EXPECT_EQ(id_bytes[12], 2);
  EXPECT_EQ(id_bytes[23], 0xFF);
}

TEST(VtiTest, RejectsBadFields) {
  const std::vector<double> values(6, 1.0);
  const std::span<const double> data(values);
  EXPECT_THROW(vti_document(2, 2, 1.0, {{"a", data}}), std::invalid_argument);
  EXPECT_THROW(vti_document(3, 2, 1.0, {{"", data}}), std::invalid_argument);
  EXPECT_THROW(vti_document(3, 2, 1.0, {{"a", data}, {"a", data}}), std::invalid_argument);
  EXPECT_THROW(vti_document(3, 2, 0.0, {{"a", data}}), std::invalid_argument);
  EXPECT_THROW(vti_document(3, 2, 1.0, {{"a", data, 0}}), std::invalid_argument);
  EXPECT_NO_THROW(vti_document(3, 2, 1.0, {{"a<b", data}}));
  EXPECT_NE(vti_document(3, 2, 1.0, {{"a<b", data}}).find("Name=\"a&lt;b\""), std::string::npos);
}

}  // namespace
}  // namespace cellmatrix
