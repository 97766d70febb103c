#include "io/yarp_log_format.hpp"

#include <gtest/gtest.h>

#include "io/event_files.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

// Words built from the layouts in DESIGN §3.2, printed as YARP prints them (signed int32).
std::string ts2017(std::uint32_t ticks) { return std::to_string(static_cast<std::int32_t>(0x80000000u | (ticks & 0xFFFFFF))); }
std::string addr2017(std::uint32_t ch, std::uint32_t x, std::uint32_t y, std::uint32_t raw_p) {
  return std::to_string((ch << 20) | (y << 10) | (x << 1) | raw_p);
}
std::string addr24(std::uint32_t ch, std::uint32_t x, std::uint32_t y, std::uint32_t raw_p, bool skin = false) {
  return std::to_string((skin ? 1u << 24 : 0u) | (ch << 22) | (y << 12) | (x << 1) | raw_p);
}

TEST(YarpLog, Codec2017TicksWrapChannelAndPolarity) {
  test::TempDir dir;
  const std::string path = dir.file("data.log");
  test::write_bytes(path, "1 1505.000100 AE (" + ts2017(1000) + " " + addr2017(0, 303, 239, 0) + " " + ts2017(1250) + " " +
                              addr2017(1, 5, 5, 0) + ")\n" +
                              "2 1505.000200 AE (" + ts2017(0xFFFFFF) + " " + addr2017(0, 7, 8, 1) + " " + ts2017(3) + " " +
                              addr2017(0, 9, 10, 0) + ")\n");
  EXPECT_EQ(detect_format(path), EventFormat::yarp);
  YarpLogReader reader(path, std::nullopt);
  EXPECT_EQ(reader.info().geometry, (SensorGeometry{304, 240}));
  // 80 ns ticks → µs: 1000 ticks = 80 µs. Raw p 0 is ON (imd p 1). Channel 1 dropped.
  const std::int64_t wrapped = ((std::int64_t{1} << 24) + 3) * 80 / 1000;
  EXPECT_EQ(test::read_all(reader), (EventBuffer{make_event(80, 303, 239, 1), make_event(0xFFFFFF * 80ll / 1000, 7, 8, 0),
                                                 make_event(wrapped, 9, 10, 1)}));
  YarpOptions right;
  right.channel = 1;
  YarpLogReader right_reader(path, std::nullopt, right);
  EXPECT_EQ(test::read_all(right_reader), (EventBuffer{make_event(100, 5, 5, 1)}));
}

TEST(YarpLog, Layout24BitsSkipsSkinEventsAndUsesItsWrap) {
  test::TempDir dir;
  const std::string path = dir.file("data.log");
  const std::uint32_t near_wrap = (1u << 30) - 10;
  test::write_bytes(path, "7 10.5 AE (100 " + addr24(0, 600, 400, 1) + " 200 " + addr24(0, 1, 2, 0, true) + " " +
                              std::to_string(near_wrap) + " " + addr24(1, 3, 4, 0) + " 5 " + addr24(0, 11, 12, 0) + ")\n");
  YarpOptions o;
  o.layout = YarpLayout::bits24;
  o.timestamp_bits = 30;
  o.tick_ns = 128;  // a DVS
  YarpLogReader reader(path, SensorGeometry{640, 480}, o);
  const std::int64_t wrapped = ((std::int64_t{1} << 30) + 5) * 128 / 1000;
  EXPECT_EQ(test::read_all(reader), (EventBuffer{make_event(12, 600, 400, 0), make_event(wrapped, 11, 12, 1)}));
}

TEST(YarpLog, MalformedLinesAreNamed) {
  test::TempDir dir;
  const std::string path = dir.file("data.log");
  const std::pair<std::string, std::string> cases[] = {
      {"1 2.0 AE (1 2)\n2 3.0 XX (1 2)\n", ": line 2: expected `bottle_number yarp_time AE (ts addr ...)`"},
      {"1 2.0 AE (1 2 3)\n", ": line 1: odd number of words"},
      {"1 2.0 AE (1 zz)\n", ": line 1: expected an integer, got \"zz\""},
      {"1 2.0 AE (1 " + addr2017(0, 400, 1, 0) + ")\n", ": line 1: event at (400, 1) is outside the 304x240 sensor"},
  };
  for (const auto& [text, message] : cases) {
    test::write_bytes(path, text);
    test::expect_format_error([&] { test::read_through<YarpLogReader>(path, std::nullopt); }, path + message);
  }
  EXPECT_THROW(YarpLogReader(path, std::nullopt, YarpOptions{YarpLayout::codec2017, 2, 80, 24}), FormatError);
}

}  // namespace
}  // namespace imd
