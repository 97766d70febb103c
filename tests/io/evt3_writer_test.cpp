// The EVT 3.0 writer: the words it writes for hand-picked events, read back by imd's reader and
// by a decoder of OpenEB's rules written here, round trips of Prophesee's own Gen4 EVT 3.0 and
// Gen3 EVT 2.0 recordings, and what it refuses.

#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "io/event_files.hpp"
#include "io/evt2_format.hpp"
#include "io/evt3_format.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

// The 16-bit words after the '%' header of an EVT 3.0 file.
std::vector<std::uint16_t> evt3_words_of(const std::string& path) {
  const std::string bytes = test::read_bytes(path);
  const std::size_t end = bytes.find("% end\n");
  EXPECT_NE(end, std::string::npos) << path;
  const std::size_t start = end + 6;
  std::vector<std::uint16_t> words((bytes.size() - start) / 2);
  std::memcpy(words.data(), bytes.data() + start, words.size() * 2);
  return words;
}

ReadOptions in_strict_order() {
  ReadOptions o;
  o.reorder_window_us = 0;  // the events exactly as the file holds them
  return o;
}

EventBuffer written_and_read_back(const std::string& path, SensorGeometry g, const EventBuffer& events, std::size_t block) {
  {
    Evt3Writer w(path, g);
    for (std::size_t i = 0; i < events.size(); i += block) w.write(EventSpan(events).subspan(i, std::min(block, events.size() - i)));
    w.commit();
  }
  auto r = open_event_reader(path, in_strict_order());
  EXPECT_EQ(r->info().format, "evt3");
  EXPECT_EQ(r->info().geometry, g) << "the header states the geometry";
  return test::read_all(*r);
}

// EVT 3.0 as OpenEB's decoder reads it, independently of imd's: time-high sets the time's upper
// 12 bits and clears the lower (until a time-low), any decrease of time-high is a wrap.
EventBuffer openeb_rules_decoding(const std::vector<std::uint16_t>& words) {
  EventBuffer out;
  std::int64_t wraps = 0, high = -1, t = 0;
  std::uint32_t y = 0, base = 0, polarity = 0;
  for (const std::uint16_t w : words) {
    const std::uint32_t v = w & 0xFFF;
    switch (w >> 12) {
      case 0x8:
        if (high >= 0 && v < high) ++wraps;
        high = v;
        t = (wraps << 24) | (high << 12);
        break;
      case 0x6: t = (wraps << 24) | (high << 12) | v; break;
      case 0x0: y = w & 0x7FF; break;
      case 0x2: out.push_back(make_event(t, static_cast<std::uint16_t>(w & 0x7FF), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>((w >> 11) & 1))); break;
      case 0x3:
        base = w & 0x7FF;
        polarity = (w >> 11) & 1;
        break;
      case 0x4:
        for (unsigned bit = 0; bit < 12; ++bit)
          if (v & (1u << bit))
            out.push_back(make_event(t, static_cast<std::uint16_t>(base + bit), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(polarity)));
        base += 12;
        break;
      default: ADD_FAILURE() << "word type " << (w >> 12) << " the writer does not write";
    }
  }
  return out;
}

TEST(Evt3Writer, WritesTheWordsOfTheFormatForHandPickedEvents) {
  test::TempDir dir;
  const std::string path = dir.file("hand.raw");
  const std::int64_t t1 = (std::int64_t{5} << 12) | 7;  // time-high 5, time-low 7
  const EventBuffer events = {
      make_event(t1, 3, 9, 1),                                                 // alone: an x word
      make_event(t1, 100, 9, 0), make_event(t1, 101, 9, 0), make_event(t1, 111, 9, 0),  // a vector: base 100, bits 0, 1, 11
      make_event(t1, 112, 9, 0), make_event(t1, 130, 9, 0),                    // the next windows: 112..123, 124..135
      make_event(t1, 131, 9, 1),                                               // another polarity: alone
      make_event(t1 + 1, 131, 10, 1),                                          // time-low, row
      make_event((std::int64_t{6} << 12) | 8, 5, 10, 0),                       // time-high, time-low
  };
  EXPECT_EQ(written_and_read_back(path, {1280, 720}, events, events.size()), events);
  EXPECT_EQ(evt3_words_of(path), (std::vector<std::uint16_t>{0x8005, 0x6007, 0x0009, 0x2800 | 3, 0x3000 | 100, 0x4000 | 0x803, 0x4001,
                                                             0x4000 | 0x040, 0x2800 | 131, 0x6008, 0x000A, 0x2800 | 131, 0x8006, 0x6008,
                                                             0x2000 | 5}));
  const std::string bytes = test::read_bytes(path);
  const std::string text_header = bytes.substr(0, bytes.find("% end\n"));
  EXPECT_NE(text_header.find("% evt 3.0\n"), std::string::npos);
  EXPECT_NE(text_header.find("% format EVT3;height=720;width=1280\n"), std::string::npos);
}

TEST(Evt3Writer, RoundTripsDenseRowsGapsAndTheClockWrapForImdAndOpenEbRules) {
  test::TempDir dir;
  const SensorGeometry g{1280, 720};
  EventBuffer events;
  // Whole rows at one time (vectors across many windows, both polarities), then random events.
  for (std::uint16_t y = 0; y < 4; ++y)
    for (std::uint16_t x = 0; x < g.width; x = static_cast<std::uint16_t>(x + 1 + (x % 5 == 0))) events.push_back(make_event(100, x, y, static_cast<std::uint8_t>(y & 1)));
  const EventBuffer random = test::synthetic_events(60000, g, 5, 200);
  events.insert(events.end(), random.begin(), random.end());
  // Gaps past the 24-bit clock's wrap (16.8 s), of many wraps, and the largest time.
  for (const std::int64_t t : {std::int64_t{1} << 24, (std::int64_t{1} << 24) + 4096, std::int64_t{3} << 26, std::int64_t{1} << 33,
                               (std::int64_t{1} << 34) - 1})
    events.push_back(make_event(t, 1279, 719, 1));
  for (const std::size_t block : {events.size(), std::size_t{777}}) {
    const std::string path = dir.file("dense-" + std::to_string(block) + ".raw");
    EXPECT_TRUE(written_and_read_back(path, g, events, block) == events) << block;
    EXPECT_TRUE(openeb_rules_decoding(evt3_words_of(path)) == events) << block;
  }
  // An event far from 0 first: the time-high words climb to it.
  const EventBuffer late = {make_event(std::int64_t{1} << 30, 1, 2, 0), make_event((std::int64_t{1} << 30) + 1, 1, 2, 1)};
  const std::string path = dir.file("late.raw");
  EXPECT_EQ(written_and_read_back(path, g, late, 2), late);
  EXPECT_EQ(openeb_rules_decoding(evt3_words_of(path)), late);
}

TEST(Evt3Writer, RewritesProphesees1280x720RecordingToItsEventsAndItsReference) {
  IMD_REQUIRE_DATA();
  const std::string sample = test::data_file("prophesee_raw/expelliarmus_evt3_sample.raw");
  auto original = open_event_reader(sample, in_strict_order());
  const SensorGeometry g = original->info().geometry;
  ASSERT_EQ(g, (SensorGeometry{1280, 720}));
  const EventBuffer events = test::read_all(*original, 65536);
  test::TempDir dir;
  const std::string path = dir.file("gen4.raw");
  const EventBuffer back = written_and_read_back(path, g, events, 65536);
  ASSERT_TRUE(back == events);
  EXPECT_TRUE(openeb_rules_decoding(evt3_words_of(path)) == events);
  // The reference decoding shipped with the file holds for every address and polarity; its times
  // run ahead by whole 4096 us steps where it counted a time-high wrap that is not one (Evt3 in
  // prophesee_test.cpp): 11 of them.
  const EventBuffer reference = test::read_reference_events(test::data_file("prophesee_raw/expelliarmus_evt3_sample_reference.txt"));
  ASSERT_EQ(reference.size(), back.size());
  std::size_t differ = 0;
  std::int64_t ahead = 0;
  for (std::size_t i = 0; i < back.size(); ++i) {
    differ += back[i].x != reference[i].x || back[i].y != reference[i].y || back[i].p != reference[i].p;
    const std::int64_t d = reference[i].t - back[i].t;
    differ += d % 4096 != 0 || d < ahead;
    ahead = d;
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(ahead, 11 * 4096);
  // Vector words where the camera used them: no larger than the camera's file.
  EXPECT_LE(std::filesystem::file_size(path), std::filesystem::file_size(sample));
}

TEST(Evt3Writer, RewritesAGen3Evt2RecordingAt640x480) {
  IMD_REQUIRE_DATA();
  auto original = open_event_reader(test::data_file("prophesee_raw/expelliarmus_evt2_sample.raw"), in_strict_order());
  ASSERT_EQ(original->info().geometry, (SensorGeometry{640, 480}));
  const EventBuffer events = test::read_all(*original, 65536);
  ASSERT_EQ(events.size(), 539481u);  // the count the expelliarmus tests assert
  test::TempDir dir;
  const std::string path = dir.file("gen3.raw");
  EXPECT_TRUE(written_and_read_back(path, {640, 480}, events, 100000) == events);
  EXPECT_TRUE(openeb_rules_decoding(evt3_words_of(path)) == events);
}

TEST(Evt3Writer, ChosenByNameRefusesWhatItCannotHoldAndLeavesNoFile) {
  test::TempDir dir;
  const SensorGeometry g{640, 480};
  {
    auto by_name = open_event_writer(dir.file("n.raw"), g, EventFormat::evt3);
    by_name->write(EventBuffer{make_event(1, 2, 3, 1)});
    by_name->commit();
    auto by_extension = open_event_writer(dir.file("e.raw"), g);  // .raw alone stays EVT 2.0
    by_extension->write(EventBuffer{make_event(1, 2, 3, 1)});
    by_extension->commit();
  }
  EXPECT_EQ(detect_format(dir.file("n.raw")), EventFormat::evt3);
  EXPECT_EQ(detect_format(dir.file("e.raw")), EventFormat::evt2);
  const std::string path = dir.file("refused.raw");
  test::expect_format_error([&] { Evt3Writer(path, {4096, 100}); }, path + ": EVT 3.0 holds sensors up to 2048x2048 (11-bit addresses), not 4096x100");
  const std::pair<EventBuffer, std::string> cases[] = {
      {{make_event(-1, 0, 0, 0)}, ": event 0: time -1 us is outside the 0 to 2^34 - 1 us that imd writes as EVT 3.0"},
      {{make_event(5, 0, 0, 0), make_event(std::int64_t{1} << 34, 0, 0, 0)}, ": event 1: time 17179869184 us is outside"},
      {{make_event(5, 640, 0, 0)}, ": event 0: event at (640, 0) is outside the 640x480 sensor"},
      {{make_event(5, 0, 0, 0), make_event(4, 0, 0, 0)}, ": event 1: time goes back from 5 us to 4 us"},
  };
  for (const auto& [events, message] : cases) {
    {
      Evt3Writer w(path, g);
      test::expect_format_error([&] { w.write(events); }, path + message);
    }
    EXPECT_FALSE(std::filesystem::exists(path)) << message;
  }
  std::size_t left = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) left += entry.path().filename().string().find("partial") != std::string::npos;
  EXPECT_EQ(left, 0u) << "no temporary file left beside it";
}

}  // namespace
}  // namespace imd
