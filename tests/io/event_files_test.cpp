#include "io/event_files.hpp"

#include <gtest/gtest.h>

#include "io/format_error.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

TEST(EventFiles, DetectsEverySampleByContent) {
  IMD_REQUIRE_DATA();
  const std::pair<const char*, EventFormat> cases[] = {
      {"prophesee_raw/expelliarmus_evt2_sample.raw", EventFormat::evt2},
      {"prophesee_raw/faery_evt2.raw", EventFormat::evt2},
      {"prophesee_raw/expelliarmus_evt3_sample.raw", EventFormat::evt3},
      {"aedat4_dvxplorer_static/sample_ncars.dat", EventFormat::dat},
      {"aedat4_davis346_handheld/davis.aedat4", EventFormat::aedat4},
      {"aedat4_dvxplorer_static/sample.aedat4", EventFormat::aedat4},
      {"uzh_event_camera_dataset/poster_rotation/events.txt", EventFormat::text},
      {"jstr_davis346_rotation_ball/events.txt", EventFormat::text},
  };
  for (const auto& [file, format] : cases) EXPECT_EQ(detect_format(test::data_file(file)), format) << file;
}

TEST(EventFiles, ContentBeatsTheExtensionAndTheOverrideBeatsBoth) {
  test::TempDir dir;
  const std::string misnamed = dir.file("events.raw");  // text despite the extension
  test::write_bytes(misnamed, "# geometry 8x8\n1 2 3 1\n");
  EXPECT_EQ(detect_format(misnamed), EventFormat::text);
  ReadOptions forced;
  forced.format = EventFormat::evt3;
  EXPECT_THROW(open_event_reader(misnamed, forced), FormatError) << "a text file read as EVT 3.0 has no geometry";
}

TEST(EventFiles, FormatNamesAndGeometryParse) {
  for (const char* name : {"native", "text", "evt2", "evt3", "dat", "aedat4", "hdf5", "yarp"})
    EXPECT_EQ(format_name(parse_format_name(name)), name);
  EXPECT_THROW(parse_format_name("evt4"), std::invalid_argument);
  EXPECT_EQ(parse_geometry("304x240"), (SensorGeometry{304, 240}));
  EXPECT_THROW(parse_geometry("304 x 240"), std::invalid_argument);
  EXPECT_THROW(parse_geometry("0x240"), std::invalid_argument);
  EXPECT_THROW(parse_geometry("99999x2"), std::invalid_argument);
}

TEST(EventFiles, WriterFollowsNameThenExtension) {
  test::TempDir dir;
  const EventBuffer events = test::synthetic_events(100, {64, 64});
  for (const auto& [name, format] : std::vector<std::pair<std::string, EventFormat>>{
           {"a.txt", EventFormat::text}, {"a.raw", EventFormat::evt2}, {"a.imdev", EventFormat::native}, {"a.bin", EventFormat::native}}) {
    const std::string path = dir.file(name);
    auto w = open_event_writer(path, {64, 64});
    w->write(events);
    w->commit();
    EXPECT_EQ(detect_format(path), format) << name;
    auto r = open_event_reader(path);
    EXPECT_EQ(test::read_all(*r), events) << name;
  }
  EXPECT_THROW(open_event_writer(dir.file("x.aedat4"), {64, 64}, EventFormat::aedat4), std::invalid_argument);
}

}  // namespace
}  // namespace imd
