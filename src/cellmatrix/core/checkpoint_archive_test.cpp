#include "cellmatrix/core/checkpoint_archive.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

namespace cellmatrix {
namespace {

CheckpointHeader sample_header() {
  CheckpointHeader h;
  h.cellmatrix_version = "0.1.0";
  h.git_hash = "abc123";
  h.scenario_hash = content_hash("scenario");
  h.lattice_width = 40;
  h.lattice_height = 30;
  h.mcs = 17;
  h.seed = 5;
  return h;
}

std::vector<std::uint8_t> sample_body() {
  CheckpointWriter w;
  w.begin_section("first");
  w.write(std::int64_t{-3});
  w.write_array(std::vector<double>{1.5, 2.5, 3.5});
  w.write_string("text");
  w.end_section();
  w.begin_section("second");
  w.write(std::uint8_t{7});
  w.end_section();
  return w.body();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  const std::string text = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}), 0xCBF43926u);
}

TEST(ContentHash, IsSixteenHexDigitsAndDependsOnTheText) {
  EXPECT_EQ(content_hash("a").size(), 16u);
  EXPECT_EQ(content_hash("a"), content_hash("a"));
  EXPECT_NE(content_hash("a"), content_hash("b"));
}

TEST(CheckpointArchive, RoundTripsHeaderAndSections) {
  const auto file = encode_checkpoint(sample_header(), sample_body());
  DecodedCheckpoint decoded = decode_checkpoint(file, "t.ckpt");
  EXPECT_EQ(decoded.header.scenario_hash, sample_header().scenario_hash);
  EXPECT_EQ(decoded.header.mcs, 17);
  EXPECT_EQ(decoded.header.lattice_height, 30);
  CheckpointReader r(std::move(decoded.body), "t.ckpt");
  EXPECT_EQ(r.peek_section(), "first");
  r.begin_section("first");
  EXPECT_EQ(r.read<std::int64_t>(), -3);
  std::vector<double> values;
  r.read_array(values);
  EXPECT_EQ(values, (std::vector<double>{1.5, 2.5, 3.5}));
  EXPECT_EQ(r.read_string(), "text");
  r.end_section();
  r.begin_section("second");
  EXPECT_EQ(r.read<std::uint8_t>(), 7);
  r.end_section();
  EXPECT_TRUE(r.at_end());
}

TEST(CheckpointArchive, EveryFlippedByteIsDetected) {
  const auto file = encode_checkpoint(sample_header(), sample_body());
  for (std::size_t i = 0; i < file.size(); ++i) {
    auto corrupt = file;
    corrupt[i] ^= 0x10;
    EXPECT_THROW(decode_checkpoint(corrupt, "t.ckpt"), std::runtime_error) << "byte " << i;
  }
}

TEST(CheckpointArchive, TruncatedFileIsAnErrorNamingTheFile) {
  const auto file = encode_checkpoint(sample_header(), sample_body());
  for (std::size_t size : {std::size_t{0}, std::size_t{5}, file.size() / 2, file.size() - 1}) {
    const std::vector<std::uint8_t> cut(file.begin(),
                                        file.begin() + static_cast<std::ptrdiff_t>(size));
    const std::string message = error_of([&] { decode_checkpoint(cut, "run/c.ckpt"); });
    EXPECT_NE(message.find("run/c.ckpt"), std::string::npos) << message;
    EXPECT_NE(message, "no error");
  }
  auto cut = file;
  cut.resize(file.size() - 10);
  EXPECT_NE(error_of([&] { decode_checkpoint(cut, "c"); }).find("checksum"), std::string::npos);
}

TEST(CheckpointArchive, OtherFormatVersionIsRejected) {
  CheckpointHeader h = sample_header();
  h.format_version = kCheckpointFormatVersion + 1;
  const std::string message =
      error_of([&] { decode_checkpoint(encode_checkpoint(h, sample_body()), "c"); });
  EXPECT_NE(message.find("format version"), std::string::npos) << message;
}

TEST(CheckpointArchive, ReadsThatDoNotMatchTheWritesFail) {
  auto reader = [] { return CheckpointReader(sample_body(), "c.ckpt"); };
  {
    CheckpointReader r = reader();
    EXPECT_NE(error_of([&] { r.begin_section("second"); }).find("expected section 'second'"),
              std::string::npos);
  }
  {
    CheckpointReader r = reader();
    r.begin_section("first");
    r.read<std::int64_t>();
    std::vector<float> wrong_type;
    EXPECT_NE(error_of([&] { r.read_array(wrong_type); }).find("8-byte"), std::string::npos);
  }
  {
    CheckpointReader r = reader();
    r.begin_section("first");
    r.read<std::int64_t>();
    std::vector<double> fixed(4);
    EXPECT_NE(error_of([&] { r.read_array_into(std::span<double>(fixed)); }).find("4 were"),
              std::string::npos);
  }
  {
    CheckpointReader r = reader();
    r.begin_section("first");
    r.read<std::int64_t>();
    EXPECT_NE(error_of([&] { r.end_section(); }).find("left unread"), std::string::npos);
  }
  {
    CheckpointReader r = reader();
    r.begin_section("first");
    r.read<std::int64_t>();
    std::vector<double> values;
    r.read_array(values);
    r.read_string();
    r.end_section();
    r.begin_section("second");
    const std::string message = error_of([&] { r.read<std::int64_t>(); });
    EXPECT_NE(message.find("read past the end"), std::string::npos) << message;
    EXPECT_NE(message.find("section 'second'"), std::string::npos) << message;
    EXPECT_NE(message.find("c.ckpt"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace cellmatrix
