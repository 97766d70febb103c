// Dense (every-event) labels scored against a hand-made recording: per-event scores, window
// success and false alarms at 10 and 30 ms, the flow-label fallback, per-object windows through
// the matched tracks, and the refusals of arrays that do not fit the recording.

#include "eval/dense_label_evaluation.hpp"

#include <gtest/gtest.h>

#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "io/object_tracks_file.hpp"
#include "io/recording.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

struct HandEvent {
  std::int64_t t;
  int x, y;
  int truth;  // the true object, 0 background
  int label;  // the run's label
  std::uint32_t track;  // the run's track id
};

// Window 0 (0-10 ms): object events (10,10), (12,14) both labelled, background (40,40) not: the
//   boxes agree, IoU 1.
// Window 1 (10-20 ms): object (10,10) labelled, (19,19) not: a 1-px box against 10x10, IoU 0.01.
// Window 2 (20-30 ms): background (30,30) labelled: a false alarm.
// Window 3 (30-40 ms): background (31,31), nothing labelled.
// Per event: TP 3, FP 1, FN 1, TN 2.
const HandEvent kHandEvents[] = {{1000, 10, 10, 1, 1, 3},  {2000, 12, 14, 1, 1, 3},  {3000, 40, 40, 0, 0, 0}, {11000, 10, 10, 1, 1, 3},
                                 {12000, 19, 19, 1, 0, 0}, {21000, 30, 30, 0, 1, 3}, {31000, 31, 31, 0, 0, 0}};

class DenseLabelEvaluation : public ::testing::Test {
 protected:
  std::string rec() const { return dir_.file("rec"); }
  std::string run(const std::string& name) const { return dir_.file("run/" + name); }
  void SetUp() override {
    std::filesystem::create_directories(rec());
    std::filesystem::create_directories(dir_.file("run"));
    EventBuffer events;
    std::vector<EventLabel> truth, labels;
    std::vector<ObjectId> truth_ids, tracks;
    for (const HandEvent& h : kHandEvents) {
      events.push_back(make_event(h.t, static_cast<std::uint16_t>(h.x), static_cast<std::uint16_t>(h.y), 1));
      truth.push_back(h.truth ? EventLabel::object : EventLabel::background);
      truth_ids.push_back(static_cast<ObjectId>(h.truth));
      labels.push_back(h.label ? EventLabel::object : EventLabel::background);
      tracks.push_back(static_cast<ObjectId>(h.track));
    }
    auto writer = open_event_writer(rec() + "/events.imdev", SensorGeometry{64, 64});
    writer->write(events);
    writer->commit();
    write_array(rec() + "/labels.imdarr", truth);
    write_array(rec() + "/object_ids.imdarr", truth_ids);
    write_array(run("event_labels.imdarr"), labels);
    write_array(run("event_objects.imdarr"), tracks);
    events_ = events;
  }
  template <typename T>
  static void write_array(const std::string& path, const std::vector<T>& v) {
    EventArrayWriter<T> w(path);
    w.write(v);
    w.commit();
  }
  DenseEvaluationInputs inputs() const {
    DenseEvaluationInputs in;
    in.recording = rec();
    in.event_labels = run("event_labels.imdarr");
    return in;
  }
  test::TempDir dir_;
  EventBuffer events_;
};

TEST_F(DenseLabelEvaluation, PerEventAndWindowScoresByHand) {
  const DenseEvaluation d = evaluate_dense_labels(inputs());
  EXPECT_EQ(d.source, "event_labels");
  EXPECT_EQ(d.scores.events, 7u);
  EXPECT_EQ(d.scores.true_positives, 3u);
  EXPECT_EQ(d.scores.false_positives(), 1u);
  EXPECT_EQ(d.scores.false_negatives(), 1u);
  EXPECT_DOUBLE_EQ(d.scores.precision(), 0.75);
  EXPECT_DOUBLE_EQ(d.scores.recall(), 0.75);
  EXPECT_DOUBLE_EQ(d.scores.f1(), 0.75);
  EXPECT_DOUBLE_EQ(d.scores.iou(), 0.6);
  ASSERT_EQ(d.windows.size(), 2u);
  const DenseWindowScores& w10 = d.windows[0];
  EXPECT_EQ(w10.window_us, 10000);
  EXPECT_EQ(w10.summary.windows, 4u);
  EXPECT_EQ(w10.summary.object_windows, 2u);
  EXPECT_EQ(w10.summary.detected_windows, 1u);
  EXPECT_DOUBLE_EQ(w10.success_rate, 0.5);
  EXPECT_DOUBLE_EQ(w10.summary.mean_iou, (1.0 + 0.01) / 2);
  EXPECT_EQ(w10.background_windows, 2u);
  EXPECT_EQ(w10.summary.false_alarm_windows, 1u);
  EXPECT_DOUBLE_EQ(w10.false_alarm_rate, 0.5);
  // 30 ms: window 0-30 ms holds the object (10..19)² against labels spanning (10..30)²: IoU
  // 100 / 441, no success; window 30-60 ms, background only and unlabelled: no false alarm.
  const DenseWindowScores& w30 = d.windows[1];
  EXPECT_EQ(w30.summary.windows, 2u);
  EXPECT_EQ(w30.summary.object_windows, 1u);
  EXPECT_EQ(w30.summary.detected_windows, 0u);
  EXPECT_DOUBLE_EQ(w30.summary.mean_iou, 100.0 / 441.0);
  EXPECT_EQ(w30.background_windows, 1u);
  EXPECT_EQ(w30.summary.false_alarm_windows, 0u);
  EXPECT_FALSE(d.objects);
  const nlohmann::json j = d.summary();
  EXPECT_EQ(j["events"]["f1"], 0.75);
  EXPECT_EQ(j["event_windows"]["10ms"]["false_alarm_rate"], 0.5);
  EXPECT_EQ(j["event_windows"]["30ms"]["object_windows"], 1);
  EXPECT_FALSE(j.contains("objects"));
}

TEST_F(DenseLabelEvaluation, FlowLabelsStandInForDenseLabels) {
  // Flow events at events 0 (independent), 3 (not) and 5 (independent): dense labels 1 0 0 0 0 1 0.
  std::vector<LabelledEvent> flow(3);
  flow[0].flow.event = events_[0], flow[0].independent = 1;
  flow[1].flow.event = events_[3], flow[1].independent = 0;
  flow[2].flow.event = events_[5], flow[2].independent = 1;
  write_array(run("labelled.imdlab"), flow);
  DenseEvaluationInputs in = inputs();
  in.event_labels.clear();
  in.labelled = run("labelled.imdlab");
  const DenseEvaluation d = evaluate_dense_labels(in);
  EXPECT_EQ(d.source, "flow_labels");
  EXPECT_EQ(d.scores.true_positives, 1u);
  EXPECT_EQ(d.scores.false_positives(), 1u);
  EXPECT_EQ(d.scores.false_negatives(), 3u);
  EXPECT_DOUBLE_EQ(d.scores.precision(), 0.5);
  EXPECT_DOUBLE_EQ(d.scores.recall(), 0.25);
  // A labelled event the recording does not have is refused.
  flow[2].flow.event.x = 63;
  write_array(run("labelled.imdlab"), flow);
  try {
    evaluate_dense_labels(in);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("labelled event 2 (t 21000 µs) is not in"), std::string::npos) << e.what();
  }
}

TEST_F(DenseLabelEvaluation, TracksAgainstObjectsAndPerObjectWindows) {
  // Object 1's box per 10 ms period; the tracker's track 3 on it in the first two periods, and a
  // confirmed track 8 elsewhere (false).
  write_object_boxes(rec() + "/objects.txt", {{1, {0, 10, 10, 12, 14}}, {1, {10000, 10, 10, 19, 19}}});
  ObjectTracksWriter tracks(run("objects.csv"));
  ObjectTrack a, b, c;
  a.t = 10000, a.id = 3, a.state = TrackState::confirmed, a.x_min = 10, a.y_min = 10, a.x_max = 12, a.y_max = 14;
  b = a, b.t = 20000, b.x_max = 19, b.y_max = 19;
  c = a, c.t = 20000, c.id = 8, c.x_min = 50, c.y_min = 50, c.x_max = 60, c.y_max = 60;
  tracks.write(std::vector<ObjectTrack>{a, b, c});
  tracks.commit();
  DenseEvaluationInputs in = inputs();
  in.tracks = run("objects.csv");
  in.event_objects = run("event_objects.imdarr");
  const DenseEvaluation d = evaluate_dense_labels(in);
  ASSERT_TRUE(d.objects);
  const ObjectMatching& m = d.objects->matching;
  EXPECT_EQ(m.present_periods, 2u);
  EXPECT_EQ(m.matched_periods, 2u);
  EXPECT_EQ(m.identity_switches, 0u);
  EXPECT_EQ(m.false_tracks, std::vector<std::uint32_t>{8});
  // Per-object 10 ms windows: window 0, object (10..12, 10..14) against track 3's events, the
  // same: success; window 1, object (10..19)² against track 3's one event (10,10): IoU 0.01.
  ASSERT_EQ(d.objects->windows.size(), 2u);
  EXPECT_EQ(d.objects->windows[0].object_windows, 2u);
  EXPECT_EQ(d.objects->windows[0].detected_windows, 1u);
  EXPECT_DOUBLE_EQ(d.objects->windows[0].mean_iou, (1.0 + 0.01) / 2);
  const nlohmann::json j = d.summary()["objects"];
  EXPECT_EQ(j["false_tracks"], 1);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 0.030);
  EXPECT_DOUBLE_EQ(j["false_tracks_per_10s"].get<double>(), 10.0 / 0.030);
  EXPECT_EQ(j["windows"]["10ms"]["success_rate"], 0.5);
}

TEST_F(DenseLabelEvaluation, RoiTxtIsObjectOneOfAnOlderRecording) {
  // No objects.txt or object_ids.imdarr: roi.txt's boxes are object 1's, labels.imdarr its events.
  std::filesystem::remove(rec() + "/object_ids.imdarr");
  write_roi_log(rec() + "/roi.txt", {{0, 10, 10, 12, 14}, {10000, 10, 10, 19, 19}});
  ObjectTrack a;
  a.t = 10000, a.id = 3, a.state = TrackState::confirmed, a.x_min = 10, a.y_min = 10, a.x_max = 12, a.y_max = 14;
  ObjectTrack b = a;
  b.t = 20000, b.x_max = 19, b.y_max = 19;
  ObjectTracksWriter tracks(run("objects.csv"));
  tracks.write(std::vector<ObjectTrack>{a, b});
  tracks.commit();
  DenseEvaluationInputs in = inputs();
  in.tracks = run("objects.csv");
  in.event_objects = run("event_objects.imdarr");
  DenseEvaluation d = evaluate_dense_labels(in);
  ASSERT_TRUE(d.objects);
  EXPECT_EQ(d.objects->truth_file, rec() + "/roi.txt");
  EXPECT_EQ(d.objects->matching.matched_periods, 2u);
  EXPECT_TRUE(d.objects->matching.false_tracks.empty());
  EXPECT_DOUBLE_EQ(d.objects->windows[0].success_rate, 0.5);
  // With --roi the truth is the events inside the box of their period: here the same events.
  in.roi = true;
  std::filesystem::remove(rec() + "/labels.imdarr");
  d = evaluate_dense_labels(in);
  EXPECT_EQ(d.scores.true_positives, 3u);
  EXPECT_EQ(d.scores.false_positives(), 1u);
  EXPECT_EQ(d.scores.false_negatives(), 1u);
  // Tracks with no truth of objects to match them to are refused.
  std::filesystem::remove(rec() + "/roi.txt");
  in.roi = false;
  write_array(rec() + "/labels.imdarr", std::vector<EventLabel>(7));
  try {
    evaluate_dense_labels(in);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("neither objects.txt nor roi.txt"), std::string::npos) << e.what();
  }
}

TEST_F(DenseLabelEvaluation, RefusesArraysThatDoNotFitTheRecording) {
  DenseEvaluationInputs in = inputs();
  write_array(run("short.imdarr"), std::vector<EventLabel>(6));
  in.event_labels = run("short.imdarr");
  test::expect_format_error([&] { evaluate_dense_labels(in); }, run("short.imdarr") + ": 6 labels for the 7 events of " + rec());
  write_array(run("long.imdarr"), std::vector<EventLabel>(8));
  in.event_labels = run("long.imdarr");
  test::expect_format_error([&] { evaluate_dense_labels(in); }, run("long.imdarr") + ": 8 labels for the 7 events of");
  std::vector<EventLabel> bad(7);
  bad[4] = static_cast<EventLabel>(2);
  write_array(run("bad.imdarr"), bad);
  in.event_labels = run("bad.imdarr");
  test::expect_format_error([&] { evaluate_dense_labels(in); }, run("bad.imdarr") + ": event 4: label 2, expected 0 or 1");
  in.event_labels = run("event_objects.imdarr");
  test::expect_format_error([&] { evaluate_dense_labels(in); }, run("event_objects.imdarr") + ": byte 12: element kind 8, expected 1 (labels)");
  in = inputs();
  in.event_objects = run("short.imdarr");
  test::expect_format_error([&] { evaluate_dense_labels(in); }, run("short.imdarr") + ": byte 12: element kind 1, expected 8");
  test::write_bytes(run("objects.csv"), "t_us,id\n");
  in = inputs();
  in.tracks = run("objects.csv");
  test::expect_format_error([&] { evaluate_dense_labels(in); }, run("objects.csv") + ": line 1: expected the header");
}

}  // namespace
}  // namespace imd
