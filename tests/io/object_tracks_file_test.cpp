#include "io/object_tracks_file.hpp"

#include <filesystem>
#include <stdexcept>

#include <gtest/gtest.h>

#include "io/format_error.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

const std::string kTracksHeaderLine = "t_us,id,state,x_min,y_min,x_max,y_max,cx,cy,vx,vy,events,confidence\n";

std::vector<ObjectTrack> sample_object_tracks() {
  return {{10000, 1, TrackState::tentative, 3, 4, 10, 12, 6.5f, 8.25f, -120.125f, 33.3f, 17, 0.1f},
          {10000, 2, TrackState::confirmed, 0, 0, 0, 0, 0.f, 0.f, 0.f, 0.f, 1, 1.f},
          {20000, 1, TrackState::lost, 100, 200, 303, 239, 1e-7f, 301.99997f, 1.0e6f, -0.0001f, 0, 0.f}};
}

TEST(ObjectTracksFile, RoundTripsEveryFieldExactly) {
  test::TempDir dir;
  const std::string path = dir.file("objects.csv");
  const auto tracks = sample_object_tracks();
  ObjectTracksWriter writer(path);
  writer.write(std::span(tracks).first(2));
  EXPECT_FALSE(std::filesystem::exists(path)) << "nothing under the final name before commit()";
  writer.write(std::span(tracks).subspan(2));
  EXPECT_EQ(writer.count(), 3u);
  writer.commit();
  EXPECT_EQ(read_object_tracks(path), tracks);
  const std::string text = test::read_bytes(path);
  EXPECT_EQ(text.substr(0, kTracksHeaderLine.size()), kTracksHeaderLine);
  EXPECT_NE(text.find("\n10000,2,confirmed,0,0,0,0,0,0,0,0,1,1\n"), std::string::npos) << text;
}

TEST(ObjectTracksFile, HeaderOnlyIsNoTracksAndUncommittedLeavesNothing) {
  test::TempDir dir;
  const std::string path = dir.file("objects.csv");
  {
    ObjectTracksWriter writer(path);
    writer.write(sample_object_tracks());
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "an uncommitted writer removes its partial file";
  ObjectTracksWriter writer(path);
  writer.commit();
  EXPECT_TRUE(read_object_tracks(path).empty());
}

TEST(ObjectTracksFile, WriterRefusesWhatTheReaderWould) {
  test::TempDir dir;
  ObjectTracksWriter writer(dir.file("objects.csv"));
  auto bad = sample_object_tracks();
  bad[0].id = 0;
  EXPECT_THROW(writer.write(std::span(bad).first(1)), std::invalid_argument);
  bad = sample_object_tracks();
  bad[0].x_min = 11;
  EXPECT_THROW(writer.write(std::span(bad).first(1)), std::invalid_argument);
  bad = sample_object_tracks();
  bad[0].confidence = 1.5f;
  EXPECT_THROW(writer.write(std::span(bad).first(1)), std::invalid_argument);
  bad = sample_object_tracks();
  writer.write(std::span(bad).subspan(2));
  EXPECT_THROW(writer.write(std::span(bad).first(1)), std::invalid_argument) << "time going back";
}

TEST(ObjectTracksFile, RefusalsNameTheFileAndLine) {
  test::TempDir dir;
  const std::string path = dir.file("objects.csv");
  const std::string good = "10000,1,confirmed,1,2,3,4,2,3,0,0,5,0.5\n";
  const std::pair<std::string, std::string> cases[] = {
      {"", ": empty: expected the header"},
      {"t_us,id,state\n" + good, ": line 1: expected the header"},
      {kTracksHeaderLine + good + "20000,1,confirmed,1,2,3,4,2,3,0,0,5\n", ": line 3: 12 fields, expected 13"},
      {kTracksHeaderLine + "20000,1,confirmed,1,2,3,4,2,3,0,0,5,0.5,9\n", ": line 2: more than 13 fields"},
      {kTracksHeaderLine + "20000,1,confirmed,1,,3,4,2,3,0,0,5,0.5\n", ": line 2: y_min \"\" is not an integer"},
      {kTracksHeaderLine + "2e4,1,confirmed,1,2,3,4,2,3,0,0,5,0.5\n", ": line 2: t_us \"2e4\" is not an integer"},
      {kTracksHeaderLine + "20000,0,confirmed,1,2,3,4,2,3,0,0,5,0.5\n", ": line 2: id \"0\" is not an integer from 1"},
      {kTracksHeaderLine + "20000,1,confirmed,1,2,3,4,2,x,0,0,5,0.5\n", ": line 2: cy \"x\" is not a finite number"},
      {kTracksHeaderLine + "20000,1,confirmed,1,2,3,4,2,3,nan,0,5,0.5\n", ": line 2: vx \"nan\" is not a finite number"},
      {kTracksHeaderLine + "20000,1,confirmed,1,2,3,4,2,3,0,0,-5,0.5\n", ": line 2: events \"-5\" is not an integer from 0"},
      {kTracksHeaderLine + "20000,1,Confirmed,1,2,3,4,2,3,0,0,5,0.5\n", ": line 2: state \"Confirmed\" is not tentative, confirmed or lost"},
      {kTracksHeaderLine + "20000,1,confirmed,4,2,3,4,2,3,0,0,5,0.5\n", ": line 2: box with min > max"},
      {kTracksHeaderLine + "20000,1,confirmed,1,5,3,4,2,3,0,0,5,0.5\n", ": line 2: box with min > max"},
      {kTracksHeaderLine + "20000,1,confirmed,1,2,3,4,2,3,0,0,5,1.01\n", ": line 2: confidence"},
      {kTracksHeaderLine + "20000,1,confirmed,1,2,3,4,2,3,0,0,5,0.5\n" + good, ": line 3: time goes back from 20000 to 10000"},
  };
  for (const auto& [text, message] : cases) {
    test::write_bytes(path, text);
    test::expect_format_error([&] { read_object_tracks(path); }, path + message);
  }
}

}  // namespace
}  // namespace imd
