// A Prophesee Gen4 user's session at 1280x720, on short simulated recordings: simulate, convert
// the events to EVT 3.0 (a folder of events.raw and joints.txt, what the camera and the robot
// give), train, run with the object stage; every event's label and the objects against the
// simulator's truth, which the EVT 3.0 folders do not carry.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "events/object_track.hpp"
#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "io/object_tracks_file.hpp"
#include "io/recording.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

// The simulated recording's events as EVT 3.0 in a folder of their own, with its joints.txt.
void write_gen4_folder(const std::string& simulated, const std::string& folder) {
  std::filesystem::create_directories(folder);
  const auto c = test::run_command(test::imd_binary() + " convert --quiet --to evt3 " + simulated + "/events.imdev " + folder + "/events.raw");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  std::filesystem::copy_file(simulated + "/joints.txt", folder + "/joints.txt");
}

std::vector<EventLabel> labels_of(const std::string& path) {
  EventArrayReader<EventLabel> r(path);
  std::vector<EventLabel> out(r.count());
  r.read(out);
  return out;
}

double box_iou(const ObjectTrack& a, const ObjectBox& b) {
  const auto& r = b.box;
  const double w = std::min(a.x_max, r.x_max) - std::max(a.x_min, r.x_min) + 1, h = std::min(a.y_max, r.y_max) - std::max(a.y_min, r.y_min) + 1;
  if (w <= 0 || h <= 0) return 0;
  const double area_a = double(a.x_max - a.x_min + 1) * (a.y_max - a.y_min + 1), area_b = double(r.x_max - r.x_min + 1) * (r.y_max - r.y_min + 1);
  return w * h / (area_a + area_b - w * h);
}

TEST(HdSensorCli, SimulatedGen4RecordingThroughEvt3TrainAndRunLabelsTheMovingBox) {
  test::TempDir dir;
  const std::string imd = test::imd_binary();
  const std::string train_sim = dir.file("train-sim"), test_sim = dir.file("test-sim"), train = dir.file("train"), test_rec = dir.file("test"),
                    model = dir.file("model"), run = dir.file("run");
  // One sample per pixel instead of 2x2, a quarter of the rendering (the same scene and motions;
  // the samples only smooth the edges' crossing times), and the box turning from the start:
  // test-hd-1280's first pause (0.3-1 s) cut to 50-100 ms.
  test::write_bytes(dir.file("fast.json"), R"({"render": {"supersampling": 1}})");
  test::write_bytes(dir.file("turning.json"), R"({"render": {"supersampling": 1}, "hand": {"pause_min_s": 0.05, "pause_max_s": 0.1}})");
  for (const std::string& command :
       {" simulate --quiet --preset train-hd-1280 --duration 0.5 --config " + dir.file("fast.json") + " --out " + train_sim,
        " simulate --quiet --preset test-hd-1280 --duration 0.3 --config " + dir.file("turning.json") + " --out " + test_sim}) {
    const auto r = test::run_command(imd + command);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  write_gen4_folder(train_sim, train);
  write_gen4_folder(test_sim, test_rec);
  const auto info = nlohmann::json::parse(test::run_command(imd + " info --json " + test_rec + "/events.raw").output);
  EXPECT_EQ(info["format"], "evt3");
  EXPECT_EQ(info["width"], 1280);
  EXPECT_EQ(info["height"], 720);
  const std::vector<EventLabel> truth = labels_of(test_sim + "/labels.imdarr");
  EXPECT_EQ(info["events"].get<std::size_t>(), truth.size());

  const auto t = test::run_command(imd + " train --json " + train + " --out " + model);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const auto trained = nlohmann::json::parse(t.output);
  EXPECT_EQ(trained["sensor"]["width"], 1280);
  EXPECT_GT(trained["training"]["samples"].get<int>(), 10);
  const auto r = test::run_command(imd + " run --json " + test_rec + " --model " + model + " --out " + run);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto ran = nlohmann::json::parse(r.output);
  EXPECT_TRUE(ran["objects"].get<bool>());
  // The simulator's own folder (native events, its truth beside them) gives the same labels.
  const auto native = test::run_command(imd + " run --quiet " + test_sim + " --model " + model + " --out " + dir.file("run-native"));
  ASSERT_EQ(native.exit_code, 0) << native.output;
  for (const char* file : {"/event_labels.imdarr", "/event_objects.imdarr", "/labelled.imdlab", "/objects.csv"})
    EXPECT_EQ(test::read_bytes(run + file), test::read_bytes(dir.file("run-native") + file)) << file;

  // Every event's label against the simulator's, index by index (the EVT 3.0 file keeps the
  // order), from 50 ms on: a model trained on 0.5 s labels the first frames of motion poorly.
  const std::vector<EventLabel> labels = labels_of(run + "/event_labels.imdarr");
  ASSERT_EQ(labels.size(), truth.size());
  const EventBuffer events = test::read_all(*open_event_reader(test_sim + "/events.imdev"));
  ASSERT_EQ(events.size(), truth.size());
  std::size_t both = 0, labelled = 0, moving = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (events[i].t - events.front().t < 50000) continue;
    const bool l = labels[i] == EventLabel::object, m = truth[i] == EventLabel::object;
    both += l && m;
    labelled += l;
    moving += m;
  }
  ASSERT_GT(moving, truth.size() / 20) << "the box moves in the recording";
  const double precision = double(both) / double(std::max<std::size_t>(labelled, 1)), recall = double(both) / double(moving);
  // 0.66 and 0.77 here (the box's cells are 32 px: its labelled blobs reach past its edges).
  EXPECT_GT(precision, 0.55) << both << " of " << labelled << " labelled, " << moving << " moving";
  EXPECT_GT(recall, 0.6) << both << " of " << labelled << " labelled, " << moving << " moving";

  // The object stage's grid is in pixels, its sizes set for the 304-pixel ATIS and scaled with
  // the sensor's width (4 times at 1280): confirmed tracks hold the box, their boxes overlapping
  // the truth's in the same 10 ms.
  const std::vector<ObjectTrack> tracks = read_object_tracks(run + "/objects.csv");
  const std::vector<ObjectBox> boxes = read_object_boxes(test_sim + "/objects.txt");
  std::size_t confirmed = 0, on_the_box = 0;
  for (const ObjectTrack& track : tracks) {
    if (track.state != TrackState::confirmed) continue;
    ++confirmed;
    EXPECT_LE(track.x_max, 1279);
    EXPECT_LE(track.y_max, 719);
    // The truth box whose 10 ms period ends where the row's does.
    const auto box = std::find_if(boxes.begin(), boxes.end(), [&](const ObjectBox& b) { return b.box.t + 10000 == track.t; });
    on_the_box += box != boxes.end() && box_iou(track, *box) >= 0.3;
  }
  EXPECT_GT(confirmed, 5u);
  // 18 of 33 here.
  EXPECT_GT(double(on_the_box), 0.4 * double(confirmed)) << on_the_box << " of " << confirmed << " confirmed rows on the box";
}

}  // namespace
}  // namespace imd
