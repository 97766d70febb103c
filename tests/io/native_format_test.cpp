#include "io/native_format.hpp"

#include <cstring>
#include <filesystem>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include "corruption.hpp"
#include "io/event_files.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

constexpr SensorGeometry kGeometry{304, 240};

std::string write_native(const test::TempDir& dir, const EventBuffer& events, const std::string& name = "e.imdev") {
  const std::string path = dir.file(name);
  NativeWriter w(path, kGeometry);
  w.write(EventSpan(events).first(events.size() / 2));
  w.write(EventSpan(events).subspan(events.size() / 2));
  w.commit();
  return path;
}

test::ReaderFactory native_factory() {
  return [](const std::string& p) { return std::make_unique<NativeReader>(p); };
}

TEST(NativeFormat, RoundTripIsLosslessAndDetected) {
  test::TempDir dir;
  const EventBuffer events = test::synthetic_events(100000, kGeometry);
  const std::string path = write_native(dir, events);
  EXPECT_EQ(std::filesystem::file_size(path), kNativeHeaderSize + 16 * events.size());
  EXPECT_EQ(detect_format(path), EventFormat::native);
  auto reader = open_event_reader(path);
  EXPECT_EQ(reader->info().geometry, kGeometry);
  EXPECT_EQ(test::read_all(*reader, 999), events);
}

TEST(NativeFormat, HeaderLayoutIsAsDocumented) {
  test::TempDir dir;
  const std::string bytes = test::read_bytes(write_native(dir, test::synthetic_events(3, kGeometry)));
  ASSERT_EQ(bytes.size(), 32u + 48u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89IMDEVT\n", 8));
  std::uint32_t version, record, width, height;
  std::uint64_t count;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&record, bytes.data() + 12, 4);
  std::memcpy(&width, bytes.data() + 16, 4);
  std::memcpy(&height, bytes.data() + 20, 4);
  std::memcpy(&count, bytes.data() + 24, 8);
  EXPECT_EQ(version, 1u);
  EXPECT_EQ(record, 16u);
  EXPECT_EQ(width, 304u);
  EXPECT_EQ(height, 240u);
  EXPECT_EQ(count, 3u);
}

TEST(NativeFormat, EveryTruncationIsAnErrorNamingTheFile) {
  test::TempDir dir;
  const std::string full = test::read_bytes(write_native(dir, test::synthetic_events(20, kGeometry)));
  for (std::size_t cut = 0; cut < full.size(); ++cut) {
    const std::string path = dir.file("cut" + std::to_string(cut));
    test::write_bytes(path, full.substr(0, cut));
    EXPECT_EQ(test::read_damaged(native_factory(), path), test::Outcome::error) << "cut at " << cut;
  }
}

TEST(NativeFormat, FlippedBytesNeverCrashAndHeaderOrFieldDamageIsCaught) {
  test::TempDir dir;
  const std::string full = test::read_bytes(write_native(dir, test::synthetic_events(20, kGeometry)));
  for (std::size_t i = 0; i < full.size(); ++i) {
    std::string damaged = full;
    damaged[i] = static_cast<char>(damaged[i] ^ 0xFF);
    const std::string path = dir.file("flip" + std::to_string(i));
    test::write_bytes(path, damaged);
    const test::Outcome outcome = test::read_damaged(native_factory(), path);
    // Damage that no valid file can contain: magic, version, record size, count; in a record
    // the high byte of x or y (off the sensor), p (0/1 becomes 255/254), the reserved bytes.
    // A flipped t, low x/y byte or sensor size can still describe valid events.
    const std::size_t field = (i - 32) % 16;
    const bool invalid = i < 16 || (i >= 24 && i < 32) ||
                         (i >= 32 && (field == 9 || field == 11 || field >= 12));
    if (invalid) {
      EXPECT_EQ(outcome, test::Outcome::error) << "flip at " << i;
    }
  }
}

TEST(NativeFormat, AbsurdHeaderCountIsRejectedBeforeReading) {
  test::TempDir dir;
  std::string bytes = test::read_bytes(write_native(dir, test::synthetic_events(4, kGeometry)));
  const std::uint64_t absurd = std::uint64_t{1} << 62;
  std::memcpy(bytes.data() + 24, &absurd, 8);
  const std::string path = dir.file("absurd.imdev");
  test::write_bytes(path, bytes);
  try {
    NativeReader r(path);
    FAIL() << "accepted a header count of 2^62";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("byte 24: header says 4611686018427387904 events"), std::string::npos) << e.what();
  }
}

TEST(NativeFormat, NonMonotonicTimeNamesTheRecord) {
  test::TempDir dir;
  EventBuffer events = {make_event(10, 1, 1, 1), make_event(20, 2, 2, 0), make_event(15, 3, 3, 1)};
  const std::string path = dir.file("back.imdev");
  std::string bytes(32, '\0');
  {
    NativeWriter w(path, kGeometry);
    w.write(EventSpan(events).first(2));
    w.commit();
  }
  bytes = test::read_bytes(path);
  bytes.append(reinterpret_cast<const char*>(&events[2]), 16);
  const std::uint64_t three = 3;
  std::memcpy(bytes.data() + 24, &three, 8);
  test::write_bytes(path, bytes);
  NativeReader r(path);
  try {
    test::read_all(r);
    FAIL() << "time going back was accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": byte 64: time goes back from 20 us to 15 us"), std::string::npos) << e.what();
  }
}

TEST(NativeFormat, WriterLeavesNothingBehindWithoutCommit) {
  test::TempDir dir;
  const std::string path = dir.file("never.imdev");
  {
    NativeWriter w(path, kGeometry);
    w.write(test::synthetic_events(10, kGeometry));
    EXPECT_THROW(w.write(std::vector<Event>{make_event(0, 400, 1, 1)}), FormatError);  // off the sensor
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "a partial file was left behind";
}

TEST(NativeFormat, WrittenFilesGetOrdinaryPermissions) {
  test::TempDir dir;
  const std::string path = write_native(dir, test::synthetic_events(3, kGeometry));
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(static_cast<unsigned>(std::filesystem::status(path).permissions()), 0666u & ~mask);
}

TEST(NativeFormat, MissingFileIsAClearError) {
  try {
    NativeReader r("/nonexistent/dir/x.imdev");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/dir/x.imdev: cannot open: No such file or directory");
  }
}

}  // namespace
}  // namespace imd
