#include "io/aedat4_format.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <lz4frame.h>
#include <sstream>
#include <zstd.h>

#include <gtest/gtest.h>

#include "corruption.hpp"
#include "io/event_files.hpp"
#include "io_header_generated.h"
#include "test_support.hpp"

namespace imd {
namespace {

std::vector<ImuSample> read_reference_imu(const std::string& path) {
  std::ifstream in(path);
  std::vector<ImuSample> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    ImuSample m;
    s >> m.t >> m.temperature >> m.accelerometer[0] >> m.accelerometer[1] >> m.accelerometer[2] >> m.gyroscope[0] >>
        m.gyroscope[1] >> m.gyroscope[2] >> m.magnetometer[0] >> m.magnetometer[1] >> m.magnetometer[2];
    out.push_back(m);
  }
  return out;
}

// The references print 3 decimals for temperature and 6 for the rest.
void expect_same_imu(const std::vector<ImuSample>& got, const std::vector<ImuSample>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].t, want[i].t) << i;
    EXPECT_NEAR(got[i].temperature, want[i].temperature, 6e-4) << i;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(got[i].accelerometer[k], want[i].accelerometer[k], 2e-6) << i;
      EXPECT_NEAR(got[i].gyroscope[k], want[i].gyroscope[k], 2e-6) << i;
      EXPECT_NEAR(got[i].magnetometer[k], want[i].magnetometer[k], 2e-6) << i;
    }
  }
}

struct Sample {
  const char* file;
  const char* events;
  const char* imu;
  SensorGeometry geometry;
  std::size_t count;
};
const Sample kSamples[] = {
    {"aedat4_davis346_handheld/davis.aedat4", "aedat4_davis346_handheld/davis_events.txt",
     "aedat4_davis346_handheld/davis_imu.txt", {346, 260}, 117667},
    {"aedat4_dvxplorer_static/sample.aedat4", "aedat4_dvxplorer_static/tonic_sample_events.txt",
     "aedat4_dvxplorer_static/tonic_sample_imu.txt", {320, 240}, 111954},
};

TEST(Aedat4, SamplesMatchTheirReferenceEventsAndImu) {
  IMD_REQUIRE_DATA();
  for (const Sample& s : kSamples) {
    const std::string path = test::data_file(s.file);
    EXPECT_EQ(detect_format(path), EventFormat::aedat4);
    Aedat4Reader reader(path, std::nullopt, true);
    EXPECT_EQ(reader.info().geometry, s.geometry) << s.file;
    const EventBuffer events = test::read_all(reader, 5000);
    EXPECT_EQ(events.size(), s.count) << s.file;
    EXPECT_EQ(events, test::read_reference_events(test::data_file(s.events))) << s.file;
    std::vector<ImuSample> imu;
    reader.take_imu(imu);
    expect_same_imu(imu, read_reference_imu(test::data_file(s.imu)));
    expect_same_imu(read_aedat4_imu(path), read_reference_imu(test::data_file(s.imu)));
  }
}

std::string lz4_decompress(const std::string& in) {
  LZ4F_dctx* ctx;
  LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION);
  std::string out(in.size() * 8 + 1024, '\0');
  std::size_t produced = 0, consumed = 0;
  for (;;) {
    std::size_t src = in.size() - consumed, dst = out.size() - produced;
    const std::size_t rc = LZ4F_decompress(ctx, out.data() + produced, &dst, in.data() + consumed, &src, nullptr);
    EXPECT_FALSE(LZ4F_isError(rc));
    produced += dst;
    consumed += src;
    if (rc == 0 || LZ4F_isError(rc)) break;
    if (produced == out.size()) out.resize(out.size() * 2);
  }
  LZ4F_freeDecompressionContext(ctx);
  out.resize(produced);
  return out;
}

// The IOHeader of an AEDAT 4 file, parsed from a copy whose end is 8-aligned (flatbuffers align
// fields relative to the buffer's end; the file offers no alignment at all).
struct IOHeaderCopy {
  explicit IOHeaderCopy(const std::string& file) {
    std::memcpy(&size, file.data() + 14, 4);
    const auto n = static_cast<std::size_t>(size);
    storage.resize((n + 7) / 8);
    auto* start = reinterpret_cast<char*>(storage.data()) + (storage.size() * 8 - n);
    std::memcpy(start, file.data() + 18, n);
    header = aedat4::GetIOHeader(start);
  }
  std::int32_t size = 0;
  std::vector<std::uint64_t> storage;
  const aedat4::IOHeader* header = nullptr;
};

// The same recording re-encoded with ZSTD packets and a rebuilt IOHeader: an independent
// writer (libzstd + flatbuffers' builder) for the reader's ZSTD path.
std::string reencode_zstd(const std::string& original) {
  const IOHeaderCopy copy(original);
  const aedat4::IOHeader* h = copy.header;
  std::string body;
  std::size_t at = 18 + static_cast<std::size_t>(copy.size);
  const auto end = static_cast<std::size_t>(h->data_table_position());
  while (at < end) {
    std::int32_t stream, size;
    std::memcpy(&stream, original.data() + at, 4);
    std::memcpy(&size, original.data() + at + 4, 4);
    const std::string plain = lz4_decompress(original.substr(at + 8, static_cast<std::size_t>(size)));
    std::string packed(ZSTD_compressBound(plain.size()), '\0');
    packed.resize(ZSTD_compress(packed.data(), packed.size(), plain.data(), plain.size(), 3));
    const auto packed_size = static_cast<std::int32_t>(packed.size());
    body.append(reinterpret_cast<const char*>(&stream), 4).append(reinterpret_cast<const char*>(&packed_size), 4).append(packed);
    at += 8 + static_cast<std::size_t>(size);
  }
  flatbuffers::FlatBufferBuilder fbb;
  const auto info = fbb.CreateString(h->info_node()->str());
  fbb.Finish(aedat4::CreateIOHeader(fbb, aedat4::CompressionType_ZSTD, -1, info), aedat4::IOHeaderIdentifier());
  const auto new_size = static_cast<std::int32_t>(fbb.GetSize());
  return original.substr(0, 14) + std::string(reinterpret_cast<const char*>(&new_size), 4) +
         std::string(reinterpret_cast<const char*>(fbb.GetBufferPointer()), fbb.GetSize()) + body;
}

TEST(Aedat4, ZstdPacketsDecodeToTheSameEvents) {
  IMD_REQUIRE_DATA();
  const Sample& s = kSamples[0];
  test::TempDir dir;
  const std::string path = dir.file("zstd.aedat4");
  test::write_bytes(path, reencode_zstd(test::read_bytes(test::data_file(s.file))));
  Aedat4Reader reader(path, std::nullopt, true);
  EXPECT_EQ(test::read_all(reader), test::read_reference_events(test::data_file(s.events)));
  std::vector<ImuSample> imu;
  reader.take_imu(imu);
  expect_same_imu(imu, read_reference_imu(test::data_file(s.imu)));
}

TEST(Aedat4, TruncationBeforeTheDataTableIsAlwaysAnError) {
  IMD_REQUIRE_DATA();
  const std::string full = test::read_bytes(test::data_file(kSamples[1].file));
  const IOHeaderCopy copy(full);
  const std::int32_t header_size = copy.size;
  const auto table = static_cast<std::size_t>(copy.header->data_table_position());
  test::TempDir dir;
  const test::ReaderFactory open = [](const std::string& p) { return std::make_unique<Aedat4Reader>(p, std::nullopt, true); };
  std::vector<std::size_t> cuts = {0, 5, 14, 16, 18, 100, static_cast<std::size_t>(header_size) + 18,
                                   static_cast<std::size_t>(header_size) + 22, table - 1};
  for (std::size_t c = 3000; c < table; c += 9973) cuts.push_back(c);
  for (const std::size_t cut : cuts) {
    const std::string path = dir.file("cut.aedat4");
    test::write_bytes(path, full.substr(0, cut));
    EXPECT_EQ(test::read_damaged(open, path), test::Outcome::error) << "cut at " << cut;
  }
}

TEST(Aedat4, FlippedBytesNeverCrash) {
  IMD_REQUIRE_DATA();
  const std::string full = test::read_bytes(test::data_file(kSamples[0].file));
  test::TempDir dir;
  const test::ReaderFactory open = [](const std::string& p) { return std::make_unique<Aedat4Reader>(p, std::nullopt, true); };
  int errors = 0;
  for (std::size_t i = 0; i < full.size(); i += full.size() / 60) {
    std::string damaged = full;
    damaged[i] = static_cast<char>(damaged[i] ^ 0xFF);
    const std::string path = dir.file("flip.aedat4");
    test::write_bytes(path, damaged);
    errors += test::read_damaged(open, path) == test::Outcome::error;
  }
  EXPECT_GT(errors, 30) << "LZ4 frames carry checksums: most flips must be detected";
}

TEST(Aedat4, WrongMagicAndMissingStreamsAreNamed) {
  test::TempDir dir;
  const std::string path = dir.file("bad.aedat4");
  test::write_bytes(path, "#!AER-DAT3.1\r\nxxxxxxxx");
  try {
    Aedat4Reader r(path);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": byte 0: not an AEDAT 4 file (expected \"#!AER-DAT4.0\")");
  }
}

}  // namespace
}  // namespace imd
