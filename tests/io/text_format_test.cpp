#include "io/text_format.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "corruption.hpp"
#include "io/event_files.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

const char* const kUzhSlices[] = {"boxes_rotation", "boxes_translation", "dynamic_rotation", "dynamic_translation",
                                  "poster_rotation", "poster_translation", "shapes_rotation", "shapes_translation"};

TEST(TextFormat, UzhSlicesInSecondsMatchAnIndependentDecoding) {
  IMD_REQUIRE_DATA();
  for (const char* slice : kUzhSlices) {
    const std::string path = test::data_file(std::string("uzh_event_camera_dataset/") + slice + "/events.txt");
    auto reader = open_event_reader(path);
    EXPECT_EQ(reader->info().format, "text (t in s)");
    EXPECT_EQ(reader->info().geometry, (SensorGeometry{240, 180})) << slice << ": the DAVIS240C";
    const EventBuffer events = test::read_all(*reader);
    EXPECT_EQ(events.size(), 30000u) << slice;
    EXPECT_EQ(events, test::read_reference_events(path, true)) << slice;
  }
  const std::string slider = test::data_file("uzh_event_camera_dataset/slider_depth_events.txt");
  TextReader reader(slider, std::nullopt);
  EXPECT_EQ(test::read_all(reader), test::read_reference_events(slider, true));
}

TEST(TextFormat, MicrosecondTextWithSizeInCommentMatchesIndependentDecoding) {
  IMD_REQUIRE_DATA();
  const std::string path = test::data_file("jstr_davis346_rotation_ball/events.txt");
  TextReader reader(path, std::nullopt);
  EXPECT_EQ(reader.info().geometry, (SensorGeometry{346, 260}));
  const EventBuffer events = test::read_all(reader);
  EXPECT_EQ(events.size(), 370995u);
  EXPECT_EQ(events, test::read_reference_events(path));
}

TEST(TextFormat, SecondsAreConvertedExactlyWithRoundingBelowAMicrosecond) {
  test::TempDir dir;
  const std::string path = dir.file("s.txt");
  test::write_bytes(path, "# geometry 10x10\n0.000001 1 1 1\n1.0000004 1 1 1\n1.0000005 1 1 0\n2 1 1 0\n"
                          "12345.678901999 1 1 0\n");
  TextReader reader(path, std::nullopt, TextTimeUnit::seconds);
  std::vector<std::int64_t> ts;
  for (const Event& e : test::read_all(reader)) ts.push_back(e.t);
  EXPECT_EQ(ts, (std::vector<std::int64_t>{1, 1000000, 1000001, 2000000, 12345678902}));
}

TEST(TextFormat, RoundTripIsLosslessAndKeepsGeometry) {
  test::TempDir dir;
  const SensorGeometry g{1280, 720};
  const EventBuffer events = test::synthetic_events(20000, g, 7, 1600000000000000);
  const std::string path = dir.file("rt.txt");
  {
    TextWriter w(path, g);
    w.write(events);
    w.commit();
  }
  auto reader = open_event_reader(path);
  EXPECT_EQ(reader->info().geometry, g);
  EXPECT_EQ(test::read_all(*reader), events);
}

TEST(TextFormat, GeometryComesFromOptionThenCommentThenAScan) {
  test::TempDir dir;
  const std::string path = dir.file("g.txt");
  test::write_bytes(path, "5 3 7 1\n6 9 2 0\n");
  EXPECT_EQ(TextReader(path, std::nullopt).info().geometry, (SensorGeometry{10, 8}));
  EXPECT_EQ(TextReader(path, SensorGeometry{640, 480}).info().geometry, (SensorGeometry{640, 480}));
  test::write_bytes(path, "# camera 346x260\n5 3 7 1\n");
  EXPECT_EQ(TextReader(path, std::nullopt).info().geometry, (SensorGeometry{346, 260}));
}

TEST(TextFormat, BadLinesNameTheLine) {
  test::TempDir dir;
  const std::string path = dir.file("bad.txt");
  const std::pair<const char*, const char*> cases[] = {
      {"# geometry 10x10\n1 2 3 1\n2 2 3\n", ": line 3: expected `t x y p`"},
      {"# geometry 10x10\n1 2 3 1\n2 2 x 1\n", ": line 3: expected `t x y p`"},
      {"# geometry 10x10\n1 2 3 1\n2 2 3 1 9\n", ": line 3: expected `t x y p`"},
      {"# geometry 10x10\n5 2 3 1\n4 2 3 1\n", ": line 3: time goes back from 5 us to 4 us"},
      {"# geometry 10x10\n5 2 3 1\n6 12 3 1\n", ": line 3: event at (12, 3) is outside the 10x10 sensor"},
      {"# geometry 10x10\n5 2 3 2\n", ": line 2: polarity 2 (expected 0 or 1)"},
      {"# geometry 10x10\n5 2 3 1\n99999999999999999999 2 3 1\n", ": line 3: expected `t x y p`"},
  };
  for (const auto& [text, message] : cases) {
    test::write_bytes(path, text);
    test::expect_format_error([&] { test::read_through<TextReader>(path, std::nullopt); }, path + message);
  }
}

TEST(TextFormat, TruncationAnywhereGivesAnErrorOrAnExactPrefix) {
  test::TempDir dir;
  const SensorGeometry g{346, 260};
  const EventBuffer events = test::synthetic_events(40, g, 3, 4479009);
  const std::string path = dir.file("full.txt");
  {
    TextWriter w(path, g);
    w.write(events);
    w.commit();
  }
  const std::string full = test::read_bytes(path);
  const test::ReaderFactory open = [](const std::string& p) { return std::make_unique<TextReader>(p, std::nullopt); };
  for (std::size_t cut = 0; cut < full.size(); ++cut) {
    const std::string cut_path = dir.file("cut.txt");
    test::write_bytes(cut_path, full.substr(0, cut));
    EventBuffer got;
    if (test::read_damaged(open, cut_path, &got) == test::Outcome::events) {
      EXPECT_TRUE(test::is_prefix(got, events)) << "cut at " << cut;
      // A cut inside a line is never taken for an event: only whole lines survive.
      const std::string kept = full.substr(0, cut);
      const bool at_line_end = cut == full.size() || full[cut] == '\n';
      if (!at_line_end && kept.find('\n') != std::string::npos && kept.back() != '\n')
        ADD_FAILURE() << "cut at " << cut << " inside a line was accepted";
    }
  }
}

}  // namespace
}  // namespace imd
