// imd eval on a hand-made recording and run: the dense labels, track ids and tracks found beside
// LABELLED or given by option, a baseline's folder holding only event_labels.imdarr, the
// corner-labels-only fallback, and the refusals (one line naming the file, exit 1, no output).

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "io/object_tracks_file.hpp"
#include "io/recording.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

namespace fs = std::filesystem;

template <typename T>
void write_eval_array(const std::string& path, const std::vector<T>& v) {
  EventArrayWriter<T> w(path);
  w.write(v);
  w.commit();
}

// A recording of 7 events over 40 ms on a 64 x 64 sensor (object 1 in the first 20 ms) and a run
// of it: dense labels (TP 3, FP 1, FN 1, TN 2), track ids, two flow events, and tracks: track 3
// on the object in both its periods, a confirmed track 8 elsewhere (false).
class EvalDenseCli : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(rec_);
    fs::create_directories(run_);
    struct E {
      std::int64_t t;
      int x, y, truth, label, track;
    };
    const E hand[] = {{1000, 10, 10, 1, 1, 3},  {2000, 12, 14, 1, 1, 3},  {3000, 40, 40, 0, 0, 0}, {11000, 10, 10, 1, 1, 3},
                      {12000, 19, 19, 1, 0, 0}, {21000, 30, 30, 0, 1, 3}, {31000, 31, 31, 0, 0, 0}};
    EventBuffer events;
    std::vector<EventLabel> truth, labels;
    std::vector<ObjectId> ids, tracks;
    for (const E& h : hand) {
      events.push_back(make_event(h.t, static_cast<std::uint16_t>(h.x), static_cast<std::uint16_t>(h.y), 0));
      truth.push_back(static_cast<EventLabel>(h.truth));
      labels.push_back(static_cast<EventLabel>(h.label));
      ids.push_back(static_cast<ObjectId>(h.truth));
      tracks.push_back(static_cast<ObjectId>(h.track));
    }
    auto writer = open_event_writer(rec_ + "/events.imdev", SensorGeometry{64, 64});
    writer->write(events);
    writer->commit();
    write_eval_array(rec_ + "/labels.imdarr", truth);
    write_eval_array(rec_ + "/object_ids.imdarr", ids);
    write_object_boxes(rec_ + "/objects.txt", {{1, {0, 10, 10, 12, 14}}, {1, {10000, 10, 10, 19, 19}}});
    write_eval_array(run_ + "/event_labels.imdarr", labels);
    write_eval_array(run_ + "/event_objects.imdarr", tracks);
    // Flow events at events 0 (independent) and 5 (not), with finite distances.
    std::vector<LabelledEvent> flow(2);
    flow[0].flow.event = events[0], flow[0].distance = 9, flow[0].independent = 1;
    flow[1].flow.event = events[5], flow[1].distance = 1, flow[1].independent = 0;
    write_eval_array(run_ + "/labelled.imdlab", flow);
    ObjectTrack a;
    a.t = 10000, a.id = 3, a.state = TrackState::confirmed, a.x_min = 10, a.y_min = 10, a.x_max = 12, a.y_max = 14, a.confidence = 1;
    ObjectTrack b = a, c = a;
    b.t = 20000, b.x_max = 19, b.y_max = 19;
    c.t = 20000, c.id = 8, c.x_min = 50, c.y_min = 50, c.x_max = 60, c.y_max = 60;
    ObjectTracksWriter w(run_ + "/objects.csv");
    w.write(std::vector<ObjectTrack>{a, b, c});
    w.commit();
  }
  test::CommandResult eval(const std::string& args) const { return test::run_command(test::imd_binary() + " eval " + args); }
  nlohmann::json eval_json(const std::string& out) const { return nlohmann::json::parse(std::ifstream(out + "/eval.json")); }

  test::TempDir dir_;
  std::string rec_ = dir_.file("rec"), run_ = dir_.file("run");
};

TEST_F(EvalDenseCli, ScoresWhatLiesBesideTheLabelledFile) {
  const std::string out = dir_.file("e");
  const auto r = eval(run_ + "/labelled.imdlab --truth " + rec_ + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("all 7 events (event_labels.imdarr): precision 0.750, recall 0.750, F1 0.750, IoU 0.600"), std::string::npos)
      << r.output;
  const nlohmann::json j = eval_json(out);
  EXPECT_EQ(j["flow_events"], 2) << "today's corner-level figures stay";
  EXPECT_EQ(j["events"]["source"], "event_labels");
  EXPECT_EQ(j["events"]["labels"], run_ + "/event_labels.imdarr");
  EXPECT_EQ(j["events"]["iou"], 0.6);
  EXPECT_EQ(j["event_windows"]["10ms"]["success_rate"], 0.5);
  EXPECT_EQ(j["event_windows"]["10ms"]["false_alarm_windows"], 1);
  EXPECT_EQ(j["event_windows"]["30ms"]["background_windows"], 1);
  EXPECT_EQ(j["objects"]["truth"], rec_ + "/objects.txt");
  EXPECT_EQ(j["objects"]["success_rate"], 1.0);
  EXPECT_EQ(j["objects"]["false_tracks"], 1);
  EXPECT_EQ(j["objects"]["false_track_ids"], nlohmann::json::array({8}));
  EXPECT_EQ(j["objects"]["identity_switches"], 0);
  EXPECT_EQ(j["objects"]["windows"]["10ms"]["success_rate"], 0.5);
  for (const char* f : {"event_windows.csv", "object_periods.csv", "precision_recall.csv", "detection_windows.csv"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_NE(test::read_bytes(out + "/object_periods.csv").find("\n10000,1,3,1.0000,0\n"), std::string::npos);
}

TEST_F(EvalDenseCli, ScoresABaselineFolderOfDenseLabelsOnly) {
  const std::string base = dir_.file("baseline"), out = dir_.file("e");
  fs::create_directories(base);
  fs::copy(run_ + "/event_labels.imdarr", base + "/event_labels.imdarr");
  const auto r = eval("--event-labels " + base + "/event_labels.imdarr --truth " + rec_ + " --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = eval_json(out);
  EXPECT_TRUE(j["labelled"].is_null());
  EXPECT_FALSE(j.contains("flow_events"));
  EXPECT_FALSE(j.contains("objects")) << "no objects.csv beside it";
  EXPECT_EQ(j["events"]["precision"], 0.75);
  EXPECT_EQ(j["event_windows"]["10ms"]["object_windows"], 2);
  EXPECT_FALSE(fs::exists(out + "/precision_recall.csv"));
  EXPECT_TRUE(fs::exists(out + "/event_windows.csv"));
}

TEST_F(EvalDenseCli, FlowLabelsAloneAreCornerLabelsOnly) {
  fs::remove(run_ + "/event_labels.imdarr");
  const std::string out = dir_.file("e");
  const auto r = eval(run_ + "/labelled.imdlab --truth " + rec_ + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("all 7 events (corner labels only): precision 1.000, recall 0.250"), std::string::npos) << r.output;
  EXPECT_EQ(eval_json(out)["events"]["source"], "flow_labels");
}

TEST_F(EvalDenseCli, RefusesWhatDoesNotFit) {
  const std::string out = dir_.file("e");
  write_eval_array(dir_.file("six.imdarr"), std::vector<EventLabel>(6));
  const std::pair<std::string, std::string> cases[] = {
      {"--event-labels " + dir_.file("six.imdarr"), dir_.file("six.imdarr") + ": 6 labels for the 7 events of " + rec_ + "/events.imdev"},
      {"--event-labels " + run_ + "/event_objects.imdarr", run_ + "/event_objects.imdarr: byte 12: element kind 8, expected 1 (labels)"},
      {run_ + "/labelled.imdlab --event-objects " + dir_.file("six.imdarr"), dir_.file("six.imdarr") + ": byte 12: element kind 1, expected 8"},
      {run_ + "/labelled.imdlab --objects " + rec_ + "/objects.txt", rec_ + "/objects.txt: line 1: expected the header"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = eval(args + " --truth " + rec_ + " --out " + out);
    EXPECT_EQ(r.exit_code, 1) << args << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(out)) << args << ": nothing written";
  }
  const auto r = eval("--truth " + rec_ + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("give LABELLED (labelled.imdlab), --event-labels FILE, or both"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace imd
