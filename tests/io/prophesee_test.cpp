// EVT 2.0, EVT 3.0 and DAT: the real samples against their reference counts and decodings, and
// hand-built word streams for the corners of each encoding (wraps, vectors, vendor words).

#include <cstring>

#include <gtest/gtest.h>

#include "corruption.hpp"
#include "io/dat_format.hpp"
#include "io/event_files.hpp"
#include "io/evt2_format.hpp"
#include "io/evt3_format.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

template <typename Word>
std::string words_to_bytes(std::initializer_list<Word> words) {
  std::string out;
  for (Word w : words) out.append(reinterpret_cast<const char*>(&w), sizeof w);
  return out;
}

std::string header(const std::string& evt, const std::string& extra = "% geometry 640x480\n") {
  return "% Date 2020-01-01 00:00:00\n% evt " + evt + "\n" + extra;
}

EventBuffer read_file(const std::string& path) {
  auto r = open_event_reader(path);
  return test::read_all(*r);
}

std::uint32_t cd(std::uint32_t p, std::uint32_t low, std::uint32_t x, std::uint32_t y) {
  return (p << 28) | (low << 22) | (x << 11) | y;
}

TEST(Evt2, ExpelliarmusSampleHasTheAssertedCount) {
  IMD_REQUIRE_DATA();
  const std::string path = test::data_file("prophesee_raw/expelliarmus_evt2_sample.raw");
  EXPECT_EQ(detect_format(path), EventFormat::evt2);
  Evt2Reader reader(path, std::nullopt);
  EXPECT_EQ(reader.info().geometry, (SensorGeometry{640, 480})) << "Gen3 plugin implies 640x480";
  const EventBuffer events = test::read_all(reader);
  EXPECT_EQ(events.size(), 539481u);
}

TEST(Evt2, FaerySampleDecodesAndRoundTripsThroughTheWriter) {
  IMD_REQUIRE_DATA();
  const EventBuffer events = read_file(test::data_file("prophesee_raw/faery_evt2.raw"));
  EXPECT_GT(events.size(), 500000u);
  test::TempDir dir;
  const std::string path = dir.file("back.raw");
  {
    Evt2Writer w(path, {640, 480});
    w.write(events);
    w.commit();
  }
  EXPECT_EQ(read_file(path), events);
}

TEST(Evt2, HandBuiltWordsDecodeTimeHighLowAndWrap) {
  test::TempDir dir;
  const std::string path = dir.file("w.raw");
  test::write_bytes(path, header("2.0") + words_to_bytes<std::uint32_t>({
                                              0x80000002u,           // time-high 2 → 128 µs
                                              cd(1, 5, 639, 479),    // 133
                                              0xA0000000u,           // trigger: skipped
                                              cd(0, 63, 0, 0),       // 191
                                              0xE0001234u,           // vendor: skipped
                                              0x8FFFFFFFu,           // time-high 2^28 - 1
                                              cd(1, 0, 7, 8),        // (2^28-1) << 6
                                              0x80000000u,           // wraps: + 2^34
                                              cd(0, 1, 9, 10),       // 2^34 + 1
                                          }));
  const EventBuffer got = read_file(path);
  const std::int64_t high = (std::int64_t{1} << 28) - 1;
  EXPECT_EQ(got, (EventBuffer{make_event(133, 639, 479, 1), make_event(191, 0, 0, 0), make_event(high << 6, 7, 8, 1),
                              make_event((std::int64_t{1} << 34) + 1, 9, 10, 0)}));
}

TEST(Evt2, DamageIsNamedByByte) {
  test::TempDir dir;
  const std::string path = dir.file("d.raw");
  const std::string h = header("2.0");
  const std::pair<std::string, std::string> cases[] = {
      {h + words_to_bytes<std::uint32_t>({0x80000001u, 0x50000000u}), ": byte " + std::to_string(h.size() + 4) + ": unknown EVT 2.0 word type 0x5"},
      {h + words_to_bytes<std::uint32_t>({0x80000010u, 0x80000001u}), ": byte " + std::to_string(h.size() + 4) + ": time-high steps back"},
      {h + words_to_bytes<std::uint32_t>({0x80000001u}) + "ab", ": byte " + std::to_string(h.size() + 4) + ": file ends inside a 32-bit word"},
      {h + words_to_bytes<std::uint32_t>({0x80000001u, cd(1, 0, 700, 5)}), ": byte " + std::to_string(h.size() + 4) + ": event at (700, 5) is outside the 640x480 sensor"},
      {"% evt 2.0\n" + words_to_bytes<std::uint32_t>({0x80000001u}), ": the header gives no sensor size"},
  };
  for (const auto& [bytes, message] : cases) {
    test::write_bytes(path, bytes);
    test::expect_format_error([&] { read_file(path); }, path + message);
  }
}

TEST(Evt2, WriterRoundTripsAndRefusesWhatItCannotHold) {
  test::TempDir dir;
  const SensorGeometry g{1280, 720};
  EventBuffer events = test::synthetic_events(50000, g, 11, 5000);
  events.push_back(make_event(events.back().t + 100000000, 3, 4, 1));  // a long gap: many time-highs skipped
  const std::string path = dir.file("rt.raw");
  {
    auto w = open_event_writer(path, g);  // .raw → EVT 2.0
    w->write(events);
    w->commit();
  }
  EXPECT_EQ(detect_format(path), EventFormat::evt2);
  auto r = open_event_reader(path);
  EXPECT_EQ(r->info().geometry, g) << "the writer states the geometry in its header";
  EXPECT_EQ(test::read_all(*r), events);
  Evt2Writer w(dir.file("neg.raw"), g);
  EXPECT_THROW(w.write(std::vector<Event>{make_event(-1, 0, 0, 0)}), FormatError);
  EXPECT_THROW(Evt2Writer(dir.file("big.raw"), {4096, 100}), FormatError);
}

// A RAW sample cut down to `words` words after its `header`-byte header, then truncated at many
// offsets (inside a word: always an error; at a word boundary: an exact prefix or an error) and
// with bytes flipped (an error or valid events, never a crash).
template <typename Reader>
void damage_raw_sample(const std::string& sample, std::size_t header, std::size_t word, std::size_t words, std::size_t cut_step,
                       std::size_t flip_step, char flip) {
  const std::string full = test::read_bytes(test::data_file(sample)).substr(0, header + word * words);
  test::TempDir dir;
  const std::string base = dir.file("base.raw");
  test::write_bytes(base, full);
  const EventBuffer reference = read_file(base);
  const test::ReaderFactory open = [](const std::string& p) { return std::make_unique<Reader>(p, std::nullopt); };
  for (std::size_t cut = header - 14; cut < full.size(); cut += cut_step) {
    const std::string path = dir.file("cut.raw");
    test::write_bytes(path, full.substr(0, cut));
    EventBuffer got;
    const auto outcome = test::read_damaged(open, path, &got);
    if (cut >= header && (cut - header) % word != 0) {
      EXPECT_EQ(outcome, test::Outcome::error) << cut;
    }
    if (outcome == test::Outcome::events) {
      EXPECT_TRUE(test::is_prefix(got, reference)) << cut;
    }
  }
  for (std::size_t i = header; i < full.size(); i += flip_step) {
    std::string damaged = full;
    damaged[i] = static_cast<char>(damaged[i] ^ flip);
    const std::string path = dir.file("flip.raw");
    test::write_bytes(path, damaged);
    test::read_damaged(open, path);
  }
}

TEST(Evt2, TruncationAndFlipsOfTheRealSampleNeverCrash) {
  IMD_REQUIRE_DATA();
  damage_raw_sample<Evt2Reader>("prophesee_raw/expelliarmus_evt2_sample.raw", 164, 4, 4000, 37, 53, 0x5A);
}

// The reference decoding shipped with expelliarmus adds 4096 µs to time-high whenever a
// time-low word is smaller than the one before it. In this file that happens only where the
// camera wrote two time-low words back to back (e.g. 0x32B then 0x320, about once a millisecond)
// with no event between them; the vendor's format description, which imd follows, takes the
// second word as the time, so the reference has 11 spurious 4.1 ms gaps in a stream of ~25
// events/µs and lasts 53.9 ms instead of the 8.8 ms the data README states. The expectation is
// the reference with those gaps closed: every field of every event, in order, otherwise exact.
EventBuffer close_spurious_time_high_steps(EventBuffer reference, int& closed) {
  std::int64_t shift = 0;
  closed = 0;
  for (std::size_t i = 1, previous = 0; i < reference.size(); previous = i++) {
    const std::int64_t gap = reference[i].t - (reference[previous].t + shift);  // in the original times
    if (gap >= 4096) {
      shift += 4096;
      ++closed;
    }
    reference[i].t -= shift;
  }
  return reference;
}

TEST(Evt3, ExpelliarmusSampleMatchesItsReferenceDecoding) {
  IMD_REQUIRE_DATA();
  const std::string path = test::data_file("prophesee_raw/expelliarmus_evt3_sample.raw");
  EXPECT_EQ(detect_format(path), EventFormat::evt3);
  Evt3Reader reader(path, std::nullopt);
  EXPECT_EQ(reader.info().geometry, (SensorGeometry{1280, 720}));
  const EventBuffer events = test::read_all(reader, 1000);
  const EventBuffer reference = test::read_reference_events(test::data_file("prophesee_raw/expelliarmus_evt3_sample_reference.txt"));
  ASSERT_EQ(reference.size(), 219596u);
  int closed = 0;
  const EventBuffer expected = close_spurious_time_high_steps(reference, closed);
  EXPECT_EQ(closed, 11);
  EXPECT_NEAR(static_cast<double>(expected.back().t - expected.front().t), 8800.0, 50.0) << "the README's 8.8 ms";
  ASSERT_EQ(events.size(), expected.size());
  for (std::size_t i = 0; i < events.size(); ++i)
    ASSERT_EQ(events[i], expected[i]) << "event " << i;
}

TEST(Evt3, VectorWordsPaddingAndTimeWrap) {
  test::TempDir dir;
  const std::string path = dir.file("v.raw");
  test::write_bytes(path, header("3.0") + words_to_bytes<std::uint16_t>({
                                              0x8FFE,           // time-high 0xFFE
                                              0x6005,           // time-low 5
                                              0x0064,           // y 100
                                              0x3800 | 10,      // vector base x 10, p 1
                                              0x4000 | 0x805,   // 12-bit mask: bits 0, 2, 11 → x 10, 12, 21
                                              0x5000 | 0x81,    // 8-bit mask from x 22: bits 0, 7 → 22, 29
                                              0xF123,           // continued: skipped
                                              0xE000,           // other: skipped
                                              0x2000 | 7,       // single event x 7, p 0
                                              0x8FFF,           // time-high 0xFFF
                                              0x8000,           // time-high wraps to 0: + 2^24
                                              0x6003,           // time-low 3
                                              0x2800 | 1,       // x 1, p 1
                                          }));
  const std::int64_t t1 = (0xFFE << 12) | 5;
  const std::int64_t t2 = (std::int64_t{1} << 24) | 3;
  EXPECT_EQ(read_file(path), (EventBuffer{make_event(t1, 10, 100, 1), make_event(t1, 12, 100, 1), make_event(t1, 21, 100, 1),
                                          make_event(t1, 22, 100, 1), make_event(t1, 29, 100, 1), make_event(t1, 7, 100, 0),
                                          make_event(t2, 1, 100, 1)}));
}

TEST(Evt3, DamageIsNamedByByte) {
  test::TempDir dir;
  const std::string path = dir.file("d.raw");
  const std::string h = header("3.0");
  const std::pair<std::string, std::string> cases[] = {
      {h + words_to_bytes<std::uint16_t>({0x8001, 0x7000}), ": byte " + std::to_string(h.size() + 2) + ": unknown EVT 3.0 word type 0x7"},
      {h + words_to_bytes<std::uint16_t>({0x8100, 0x8001}), ": byte " + std::to_string(h.size() + 2) + ": time-high steps back"},
      {h + words_to_bytes<std::uint16_t>({0x8001}) + "a", ": byte " + std::to_string(h.size() + 2) + ": file ends inside a 16-bit word"},
      {h + words_to_bytes<std::uint16_t>({0x8001, 0x0010, 0x3000 | 636, 0x4000 | 0x800}), ": byte " + std::to_string(h.size() + 6) + ": event at (647, 16) is outside the 640x480 sensor"},
      {header("2.0"), ": header says EVT2, not EVT 3.0"},
  };
  for (const auto& [bytes, message] : cases) {
    test::write_bytes(path, bytes);
    test::expect_format_error([&] { test::read_through<Evt3Reader>(path, std::nullopt); }, path + message);
  }
}

TEST(Evt3, TruncationAndFlipsOfTheRealSampleNeverCrash) {
  IMD_REQUIRE_DATA();
  damage_raw_sample<Evt3Reader>("prophesee_raw/expelliarmus_evt3_sample.raw", 166, 2, 6000, 29, 41, static_cast<char>(0xA5));
}

std::string dat_record(std::uint32_t t, std::uint32_t x, std::uint32_t y, std::uint32_t p) {
  const std::uint32_t w = x | (y << 14) | (p << 28);
  return words_to_bytes<std::uint32_t>({t, w});
}

TEST(Dat, HandBuiltFileDecodesFieldsAndTheClockWrap) {
  test::TempDir dir;
  const std::string path = dir.file("x.dat");
  test::write_bytes(path, std::string("% Data file containing CD events.\n% Version 2\n% Width 640\n% Height 480\n") +
                              std::string("\x00\x08", 2) + dat_record(10, 639, 479, 1) + dat_record(4294967295u, 0, 0, 0) +
                              dat_record(5, 3, 4, 1));
  EXPECT_EQ(detect_format(path), EventFormat::dat);
  auto r = open_event_reader(path);
  EXPECT_EQ(r->info().geometry, (SensorGeometry{640, 480}));
  EXPECT_EQ(test::read_all(*r), (EventBuffer{make_event(10, 639, 479, 1), make_event(4294967295ll, 0, 0, 0),
                                             make_event((std::int64_t{1} << 32) + 5, 3, 4, 1)}));
}

TEST(Dat, NCarsSampleIsAnAtisRecordingOfWholeRecords) {
  IMD_REQUIRE_DATA();
  const std::string path = test::data_file("aedat4_dvxplorer_static/sample_ncars.dat");
  const std::string bytes = test::read_bytes(path);
  DatReader r(path, std::nullopt);
  EXPECT_EQ(r.info().geometry, (SensorGeometry{304, 240}));
  const EventBuffer events = test::read_all(r);
  // Header of 91 bytes, type and size bytes, then 8-byte records.
  EXPECT_EQ(events.size(), (bytes.size() - 91 - 2) / 8);
  // Independent decoding of the first and last record from the documented layout.
  for (const std::size_t i : {std::size_t{0}, events.size() - 1}) {
    std::uint32_t t, w;
    std::memcpy(&t, bytes.data() + 93 + 8 * i, 4);
    std::memcpy(&w, bytes.data() + 97 + 8 * i, 4);
    EXPECT_EQ(events[i], make_event(t, w & 0x3FFF, (w >> 14) & 0x3FFF, static_cast<std::uint8_t>(w >> 28))) << i;
  }
}

TEST(Dat, DamageIsNamedByByte) {
  test::TempDir dir;
  const std::string path = dir.file("d.dat");
  const std::string h = "% Version 2\n";
  const std::pair<std::string, std::string> cases[] = {
      {h + std::string("\x00\x07", 2), ": byte 13: event size 7 (expected 8)"},
      {h + std::string("\x00\x08", 2) + dat_record(1, 1, 1, 1) + "abc", ": byte 22: file ends inside an 8-byte event"},
      {h + std::string("\x00\x08", 2) + dat_record(1, 1, 1, 3), ": byte 18: polarity 3 (expected 0 or 1)"},
      {h + std::string("\x00\x08", 2) + dat_record(100, 1, 1, 1) + dat_record(50, 1, 1, 1), ": byte 22: timestamp steps back"},
      {h, ": byte 12: file ends inside the event type and size bytes"},
  };
  for (const auto& [bytes, message] : cases) {
    test::write_bytes(path, bytes);
    test::expect_format_error([&] { test::read_through<DatReader>(path, std::nullopt); }, path + message);
  }
}

}  // namespace
}  // namespace imd
