// The VTI reader against the writer: round trips in both encodings, and malformed files.
#include "cellmatrix/io/vti_reader.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "cellmatrix/io/vti_writer.hpp"

namespace cellmatrix {
namespace {

constexpr int kWidth = 4;
constexpr int kHeight = 3;

struct Sample {
  std::vector<std::uint32_t> ids{0, 1, 1, 2, 0, 4294967295u, 7, 7, 3, 0, 0, 1};
  std::vector<double> field{0.0,  -1.5, 1e-300, 3.0,  0.1, 2.0 / 3.0,
                            1e20, 5.0,  -0.0,   42.0, 1.0, 7.25};
  std::vector<double> vectors = std::vector<double>(2 * kWidth * kHeight, 0.5);

  std::vector<VtiField> fields() const {
    return {VtiField{"cell_id", std::span<const std::uint32_t>(ids)},
            VtiField{"c<&>\"", std::span<const double>(field)},
            VtiField{"v", std::span<const double>(vectors), 2}};
  }
};

std::string document(VtiEncoding encoding) {
  const Sample sample;
  return vti_document(kWidth, kHeight, 2.5, sample.fields(), encoding);
}

std::string error_of(const std::string& text) {
  try {
    parse_vti(text, "frame.vti");
  } catch (const VtiReadError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

void expect_sample(const VtiImage& image) {
  const Sample sample;
  EXPECT_EQ(image.width, kWidth);
  EXPECT_EQ(image.height, kHeight);
  EXPECT_EQ(image.spacing_um, 2.5);
  ASSERT_EQ(image.arrays.size(), 3u);
  ASSERT_NE(image.find("cell_id"), nullptr);
  EXPECT_EQ(std::get<std::vector<std::uint32_t>>(image.find("cell_id")->values), sample.ids);
  const VtiArray* field = image.find("c<&>\"");
  ASSERT_NE(field, nullptr);
  const auto& values = std::get<std::vector<double>>(field->values);
  ASSERT_EQ(values.size(), sample.field.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(values[i]),
              std::bit_cast<std::uint64_t>(sample.field[i]))
        << i;
  }
  EXPECT_EQ(image.find("v")->components, 2);
  EXPECT_EQ(std::get<std::vector<double>>(image.find("v")->values), sample.vectors);
  EXPECT_EQ(image.find("missing"), nullptr);
}

TEST(VtiReader, ReadsBackAsciiExactly) {
  expect_sample(parse_vti(document(VtiEncoding::kAscii), "a.vti"));
}

TEST(VtiReader, ReadsBackBase64Exactly) {
  expect_sample(parse_vti(document(VtiEncoding::kBase64), "b.vti"));
}

TEST(VtiReader, ReadsBackZlibExactly) {
  const std::string text = document(VtiEncoding::kZlib);
  EXPECT_NE(text.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  expect_sample(parse_vti(text, "z.vti"));
}

// Arrays of several 32 KiB blocks (a full and a partial last one), point data beside cell
// data, bit for bit; and a compressed file a fraction of the uncompressed one's size.
TEST(VtiReader, ZlibBlocksAndPointDataRoundTrip) {
  constexpr int kW = 120, kH = 80;
  std::vector<double> smooth(static_cast<std::size_t>(kW) * kH * 3);
  for (std::size_t i = 0; i < smooth.size(); ++i) smooth[i] = std::sin(0.001 * i);
  std::vector<double> nodal(static_cast<std::size_t>(kW + 1) * (kH + 1) * 3, 0.0);
  for (std::size_t i = 0; i < nodal.size(); i += 3) nodal[i] = 1e-3 * i;
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(kW) * kH, 7u);
  const std::vector<VtiField> fields = {
      VtiField{"strain", std::span<const double>(smooth), 3},  // 230400 bytes: 8 blocks
      VtiField{"displacement", std::span<const double>(nodal), 3, true},
      VtiField{"cell_id", std::span<const std::uint32_t>(ids)}};  // exactly 38400 bytes
  const std::string zlib = vti_document(kW, kH, 2.5, fields, VtiEncoding::kZlib);
  const std::string base64 = vti_document(kW, kH, 2.5, fields, VtiEncoding::kBase64);
  // Smooth doubles compress little, repeated ids (a lattice of cells) a lot.
  EXPECT_LT(zlib.size(), base64.size()) << zlib.size() << " vs " << base64.size();
  const std::vector<VtiField> id_only = {fields[2]};
  EXPECT_LT(20 * vti_document(kW, kH, 2.5, id_only, VtiEncoding::kZlib).size(),
            vti_document(kW, kH, 2.5, id_only, VtiEncoding::kBase64).size());
  EXPECT_NE(zlib.find("<PointData>"), std::string::npos);
  for (const std::string& text : {zlib, base64}) {
    const VtiImage image = parse_vti(text, "big.vti");
    ASSERT_EQ(image.arrays.size(), 3u);
    EXPECT_EQ(std::get<std::vector<double>>(image.find("strain")->values), smooth);
    EXPECT_EQ(std::get<std::vector<double>>(image.find("displacement")->values), nodal);
    EXPECT_TRUE(image.find("displacement")->point_data);
    EXPECT_FALSE(image.find("strain")->point_data);
    EXPECT_EQ(std::get<std::vector<std::uint32_t>>(image.find("cell_id")->values), ids);
  }
  // A corrupted compressed block is an error naming the array, not garbage values.
  std::string corrupt = zlib;
  const std::size_t at = corrupt.find("Name=\"strain\"");
  const std::size_t data = corrupt.find('>', at) + 200;
  corrupt[data] = corrupt[data] == 'A' ? 'B' : 'A';
  EXPECT_NE(error_of(corrupt).find("DataArray 'strain'"), std::string::npos);
}

TEST(VtiReader, NonFiniteValuesSurviveTheirBase64Encoding) {
  const std::vector<double> field{std::numeric_limits<double>::quiet_NaN(), 1.0,
                                  std::numeric_limits<double>::infinity(), -2.0};
  const std::string text =
      vti_document(2, 2, 1.0, {VtiField{"f", std::span<const double>(field)}}, VtiEncoding::kAscii);
  EXPECT_NE(text.find("format=\"binary\""), std::string::npos);
  const VtiImage image = parse_vti(text, "n.vti");
  const auto& values = std::get<std::vector<double>>(image.arrays[0].values);
  EXPECT_TRUE(std::isnan(values[0]));
  EXPECT_EQ(values[2], std::numeric_limits<double>::infinity());
  EXPECT_EQ(values[3], -2.0);
}

TEST(VtiReader, ReadsAFileAndNamesItWhenMissing) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) /
                                     ("vti_reader_" + std::to_string(::getpid()) + ".vti");
  const Sample sample;
  write_vti_atomically(path, kWidth, kHeight, 2.5, sample.fields(), VtiEncoding::kBase64);
  expect_sample(read_vti(path));
  std::filesystem::remove(path);
  try {
    read_vti(path);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const VtiReadError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": cannot open");
  }
}

TEST(VtiReader, TruncatedFilesNameTheFileAndLine) {
  const std::string text = document(VtiEncoding::kAscii);
  const std::string error = error_of(text.substr(0, text.size() / 2));
  EXPECT_EQ(error.rfind("frame.vti:", 0), 0u) << error;
  const std::string base64 = document(VtiEncoding::kBase64);
  EXPECT_NE(error_of(base64.substr(0, base64.find("</CellData>"))).find("frame.vti:"),
            std::string::npos);
  EXPECT_NE(error_of("").find("truncated"), std::string::npos);
}

TEST(VtiReader, WrongValueCountsAreErrors) {
  const std::string ascii = document(VtiEncoding::kAscii);
  // The first data line (row y = 0 of cell_id) loses its last value.
  EXPECT_NE(error_of(replaced(ascii, "0 1 1 2\n", "0 1 1\n")).find("has 11 values, expected 12"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(ascii, "0 1 1 2\n", "0 1 x 2\n")).find("'x' is not"),
            std::string::npos);
  // 2^32 does not fit a UInt32.
  EXPECT_NE(error_of(replaced(ascii, "4294967295", "4294967296")).find("is not"),
            std::string::npos);
}

TEST(VtiReader, MalformedBase64IsAnError) {
  const std::string text = document(VtiEncoding::kBase64);
  const std::size_t at = text.find("format=\"binary\">\n") + 17;
  const std::size_t data = text.find_first_not_of(' ', at);
  std::string bad = text;
  bad[data + 5] = '*';
  EXPECT_NE(error_of(bad).find("malformed base64"), std::string::npos);
  // A changed first character changes the byte-count header.
  std::string header = text;
  header[data] = header[data] == 'A' ? 'B' : 'A';
  EXPECT_NE(error_of(header).find("the header says"), std::string::npos);
}

TEST(VtiReader, OtherLayoutsAreRefused) {
  const std::string text = document(VtiEncoding::kAscii);
  EXPECT_NE(error_of(replaced(text, "ImageData\" version", "PolyData\" version")).find("type"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(text, "LittleEndian", "BigEndian")).find("byte_order"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(text, "WholeExtent=\"0 4 0 3 0 0\"", "WholeExtent=\"0 4 0 3 0 1\""))
                .find("WholeExtent"),
            std::string::npos);
  EXPECT_NE(
      error_of(replaced(text, "<Piece Extent=\"0 4 0 3 0 0\"", "<Piece Extent=\"0 2 0 3 0 0\""))
          .find("one piece"),
      std::string::npos);
  EXPECT_NE(error_of(replaced(text, "type=\"UInt32\"", "type=\"Int8\"")).find("Int8"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(text, "format=\"ascii\"", "format=\"appended\"")).find("appended"),
            std::string::npos);
  EXPECT_NE(
      error_of(replaced(replaced(text, "<CellData>", "<PointData>"), "</CellData>", "</PointData>"))
          .find("expected <CellData>"),
      std::string::npos);
  // Not well-formed XML: the parser's own diagnosis, at the line of the unmatched </CellData>
  // (the last line but three).
  const std::string mismatched = error_of(replaced(text, "<CellData>", "<PointData>"));
  const auto lines = std::count(text.begin(), text.end(), '\n');
  EXPECT_EQ(mismatched.rfind(fmt::format("frame.vti:{}: malformed XML", lines - 3), 0), 0u)
      << mismatched;
  EXPECT_NE(error_of(replaced(text, "Name=\"v\"", "Name=\"cell_id\"")).find("given twice"),
            std::string::npos);
  EXPECT_NE(error_of(text + "<extra/>").find("after </VTKFile>"), std::string::npos);
}

TEST(VtiReader, ErrorsGiveTheLineOfTheProblem) {
  // Line 6 is the first DataArray tag (declaration, VTKFile, ImageData, Piece, CellData).
  const std::string text = replaced(document(VtiEncoding::kAscii), "type=\"UInt32\"", "type=\"X\"");
  EXPECT_EQ(error_of(text).rfind("frame.vti:6: ", 0), 0u) << error_of(text);
}

}  // namespace
}  // namespace cellmatrix
