// The live labeller against imd run itself: a short simulated recording labelled by the imd
// command line, then fed to a LiveLabeller in packets of random sizes with each encoder sample
// arriving after the events it covers (up to 20 ms late), gives imd run's independent events
// (time, pixel, flow distance, object id) and objects.csv's rows exactly; with the object stage
// off (and --time-offset), labelled.imdlab's independent flow events. Refusals and the bounded
// wait for motion.

#include "live/live_labeller.hpp"

#include <bit>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "io/object_tracks_file.hpp"
#include "io/proprioception_logs.hpp"
#include "live/live_test_recordings.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

// The live recordings, and imd run on them for reference.
class LiveLabellerTest : public test::LiveTestRecordings {
 protected:
  static std::string file(const std::string& name) { return dir_->file(name); }
  // imd run on the test recording with these options; its output folder.
  static std::string imd_run(const std::string& options, const std::string& out) {
    const std::string c = test::imd_binary() + " run --quiet " + recording() + " --model " + file("model") + " --out " + file(out) + " " + options;
    const auto r = test::run_command(c);
    EXPECT_EQ(r.exit_code, 0) << c << "\n" << r.output;
    return file(out);
  }
};

template <typename T>
std::vector<T> read_array(const std::string& path) {
  EventArrayReader<T> r(path);
  std::vector<T> all(r.count());
  EXPECT_EQ(r.read(all), all.size()) << path;
  return all;
}

struct LiveRun {
  std::vector<IndependentEvent> independent;
  std::vector<ObjectTrack> objects;
  LiveStatus status;
};

// The test recording through a LiveLabeller: packets of 1..4000 events; each encoder sample
// handed in once the events have reached up to 20 ms past its time, so that events keep
// arriving before the motion that covers them.
LiveRun run_live(const std::vector<std::string>& options, const std::string& rec, std::uint32_t seed) {
  LiveLabeller live(parse_live_settings(options));
  auto reader = open_event_reader(rec + "/events.imdev");
  const SensorGeometry g = reader->info().geometry;
  const EventBuffer events = test::read_all(*reader);
  const std::vector<JointSample> joints = read_joint_log(rec + "/joints.txt");
  std::mt19937 random(seed);
  std::uniform_int_distribution<std::size_t> packet(1, 4000);
  std::uniform_int_distribution<std::int64_t> lag(0, 20000);
  LiveRun run;
  LiveOutput out;
  const auto keep = [&] {
    run.independent.insert(run.independent.end(), out.independent.begin(), out.independent.end());
    run.objects.insert(run.objects.end(), out.objects.begin(), out.objects.end());
    out.clear();
  };
  std::size_t next_joint = 0;
  std::int64_t joint_lag = lag(random);
  for (std::size_t i = 0; i < events.size();) {
    const std::size_t n = std::min(packet(random), events.size() - i);
    live.add_events(EventSpan(events).subspan(i, n), g, out);
    keep();
    i += n;
    while (next_joint < joints.size() && joints[next_joint].t + joint_lag <= events[i - 1].t) {
      live.add_joints(joints[next_joint++], out);
      keep();
      joint_lag = lag(random);
    }
  }
  for (; next_joint < joints.size(); ++next_joint) live.add_joints(joints[next_joint], out);
  keep();
  live.finish(out);
  keep();
  EXPECT_FALSE(live.pending());
  run.status = live.status();
  EXPECT_EQ(run.status.events_received, events.size());
  EXPECT_EQ(run.status.events_labelled, events.size());
  EXPECT_EQ(run.status.events_ahead_of_motion, 0u);  // every event waited for its motion
  EXPECT_EQ(run.status.motion_samples, joints.size());
  return run;
}

void expect_same_event(const IndependentEvent& live, const IndependentEvent& run, std::size_t i) {
  ASSERT_EQ(live.t, run.t) << i;
  ASSERT_EQ(live.x, run.x) << i;
  ASSERT_EQ(live.y, run.y) << i;
  ASSERT_EQ(live.p, run.p) << i;
  ASSERT_EQ(live.object, run.object) << i;
  ASSERT_EQ(std::bit_cast<std::uint32_t>(live.distance), std::bit_cast<std::uint32_t>(run.distance)) << i << ": " << live.distance << " " << run.distance;
}

TEST_F(LiveLabellerTest, GivesImdRunsEventsAndObjectsWithMotionArrivingLate) {
  const std::string out = imd_run("", "run");
  // imd run's independent events: event_labels.imdarr's ones, with event_objects.imdarr's ids
  // and, where the event is a flow event, labelled.imdlab's distance.
  auto reader = open_event_reader(recording() + "/events.imdev");
  const EventBuffer events = test::read_all(*reader);
  const auto labels = read_array<EventLabel>(out + "/event_labels.imdarr");
  const auto objects = read_array<ObjectId>(out + "/event_objects.imdarr");
  const auto flow = read_array<LabelledEvent>(out + "/labelled.imdlab");
  ASSERT_EQ(labels.size(), events.size());
  std::vector<IndependentEvent> expected;
  std::size_t f = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    float distance = std::nanf("");
    if (f < flow.size() && flow[f].flow.event == events[i]) distance = flow[f++].distance;
    if (labels[i] == EventLabel::object)
      expected.push_back({events[i].t, events[i].x, events[i].y, events[i].p, distance, static_cast<std::uint32_t>(objects[i])});
  }
  ASSERT_EQ(f, flow.size());  // every flow event found among the events
  ASSERT_GT(expected.size(), 1000u);
  std::size_t with_distance = 0;
  for (const IndependentEvent& e : expected) with_distance += !std::isnan(e.distance);
  ASSERT_GT(with_distance, 10u);
  const std::vector<ObjectTrack> tracks = read_object_tracks(out + "/objects.csv");
  ASSERT_FALSE(tracks.empty());
  for (const std::uint32_t seed : {1u, 2u}) {
    const LiveRun live = run_live({"--model", file("model")}, recording(), seed);
    ASSERT_EQ(live.independent.size(), expected.size()) << "seed " << seed;
    for (std::size_t i = 0; i < expected.size(); ++i) expect_same_event(live.independent[i], expected[i], i);
    EXPECT_EQ(live.objects, tracks) << "seed " << seed;
    EXPECT_EQ(live.status.independent_events, expected.size());
    EXPECT_EQ(live.status.streams, 1u);
  }
}

TEST_F(LiveLabellerTest, GivesImdRunsIndependentFlowEventsWithTheObjectStageOff) {
  // With the motion log's clock 3 ms off the events' too.
  const std::string out = imd_run("--objects off --threshold 3 --time-offset 3ms", "run-off");
  std::vector<IndependentEvent> expected;
  for (const LabelledEvent& l : read_array<LabelledEvent>(out + "/labelled.imdlab"))
    if (l.independent) expected.push_back({l.flow.event.t, l.flow.event.x, l.flow.event.y, l.flow.event.p, l.distance, 0});
  ASSERT_GT(expected.size(), 50u);
  const LiveRun live = run_live({"--model", file("model"), "--objects", "off", "--threshold", "3", "--time-offset", "3ms"}, recording(), 3);
  ASSERT_EQ(live.independent.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) expect_same_event(live.independent[i], expected[i], i);
  EXPECT_TRUE(live.objects.empty());
}

TEST_F(LiveLabellerTest, HoldsEventsForTheMotionLogAtMostMaxWait) {
  LiveLabeller live(parse_live_settings({"--model", file("model"), "--max-wait", "0.05"}));
  const SensorGeometry g{304, 240};
  LiveOutput out;
  // No motion at all: an event runs once the newest is 50 ms of event time past it.
  const EventBuffer first{make_event(0, 10, 10, 1), make_event(20000, 11, 10, 1), make_event(50000, 12, 10, 0)};
  live.add_events(first, g, out);
  EXPECT_EQ(live.status().events_processed, 1u);  // the event at 0: 50 ms behind the newest
  EXPECT_EQ(live.status().events_held, 2u);
  EXPECT_EQ(live.status().events_ahead_of_motion, 1u);
  // A sample at 20 ms covers the event at 20 ms (not the one at 50 ms).
  live.add_joints({20000, {0, 0, 0, 0, 0, 0}}, out);
  EXPECT_EQ(live.status().events_processed, 2u);
  EXPECT_EQ(live.status().events_ahead_of_motion, 1u);
  live.add_joints({60000, {0, 0, 0, 0, 0, 0}}, out);
  EXPECT_EQ(live.status().events_processed, 3u);
  EXPECT_EQ(live.status().events_held, 0u);
  live.finish(out);
  EXPECT_EQ(live.status().events_labelled, 3u);
  EXPECT_FALSE(live.pending());
  // A new stream may start earlier than the last.
  live.add_events(first, g, out);
  EXPECT_EQ(live.status().events_received, 6u);
}

TEST_F(LiveLabellerTest, ShedsPacketsThatArriveLateUnderALatencyBudgetAndStillLabelsThem) {
  LiveLabeller live(parse_live_settings({"--model", file("model"), "--max-wait", "0", "--latency-budget", "0.02"}));
  auto reader = open_event_reader(recording() + "/events.imdev");
  const SensorGeometry g = reader->info().geometry;
  const EventBuffer events = test::read_all(*reader);
  LiveOutput out;
  std::uint64_t shed = 0, late = 0;
  const std::int64_t t0 = events.front().t;
  for (std::size_t i = 0; i < events.size();) {
    std::size_t n = 0;
    while (i + n < events.size() && events[i + n].t < events[i].t + 1000) ++n;
    // The packets of [0.4 s, 0.6 s) arrive a second before they are handed in (a stalled queue).
    const bool stalled = events[i].t - t0 >= 400000 && events[i].t - t0 < 600000;
    late += stalled ? n : 0;
    live.add_events(EventSpan(events).subspan(i, n), g, out, stalled ? LiveLabeller::Clock::now() - std::chrono::seconds(1) : LiveLabeller::Clock::now());
    shed += out.shed_events;
    out.clear();
    i += n;
  }
  live.finish(out);
  shed += out.shed_events;
  const LiveStatus s = live.status();
  EXPECT_EQ(s.events_labelled, events.size());
  EXPECT_EQ(s.events_shed, shed);
  EXPECT_GE(s.events_shed_whole, late);
  EXPECT_GE(s.events_shed, s.events_shed_whole);
  // Without a budget (the default) nothing is shed, whatever the arrival times.
  LiveLabeller unbounded(parse_live_settings({"--model", file("model"), "--max-wait", "0"}));
  unbounded.add_events(events, g, out, LiveLabeller::Clock::now() - std::chrono::seconds(10));
  unbounded.finish(out);
  EXPECT_EQ(unbounded.status().events_shed, 0u);
  EXPECT_EQ(out.shed_events, 0u);
}

TEST_F(LiveLabellerTest, RunsEventsAheadOfALateMotionLogWithoutWaiting) {
  // --max-wait 0: no event waits, so the motion (up to 20 ms late) reaches the stages after
  // events past its time; each sample then applies from the newest event run on.
  LiveLabeller live(parse_live_settings({"--model", file("model"), "--max-wait", "0"}));
  auto reader = open_event_reader(recording() + "/events.imdev");
  const EventBuffer events = test::read_all(*reader);
  const std::vector<JointSample> joints = read_joint_log(recording() + "/joints.txt");
  LiveOutput out;
  std::size_t next_joint = 0;
  for (std::size_t i = 0; i < events.size(); i += 1000) {
    const std::size_t n = std::min<std::size_t>(1000, events.size() - i);
    live.add_events(EventSpan(events).subspan(i, n), reader->info().geometry, out);
    while (next_joint < joints.size() && joints[next_joint].t + 20000 <= events[i + n - 1].t) live.add_joints(joints[next_joint++], out);
  }
  live.finish(out);
  const LiveStatus s = live.status();
  EXPECT_EQ(s.events_labelled, events.size());
  EXPECT_EQ(s.events_ahead_of_motion, events.size());
  EXPECT_EQ(s.motion_samples, next_joint);
}

TEST_F(LiveLabellerTest, RefusesWhatImdRunWouldNotTake) {
  LiveLabeller live(parse_live_settings({"--model", file("model")}));
  const SensorGeometry g{304, 240};
  LiveOutput out;
  const auto refuses = [](auto&& action, const std::string& expected) {
    try {
      action();
      ADD_FAILURE() << "no error; expected one containing: " << expected;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refuses([&] { live.add_events(EventBuffer{make_event(5, 1, 1, 1), make_event(4, 1, 2, 1)}, g, out); }, "time order");
  refuses([&] { live.add_events(EventBuffer{make_event(5, 304, 1, 1)}, g, out); }, "outside the 304x240 sensor");
  EXPECT_EQ(live.status().events_received, 0u);  // nothing of a refused packet taken
  live.add_events(EventBuffer{make_event(100, 1, 1, 1)}, g, out);
  refuses([&] { live.add_events(EventBuffer{make_event(99, 1, 1, 1)}, g, out); }, "before 100");
  refuses([&] { live.add_events(EventBuffer{make_event(200, 1, 1, 1)}, SensorGeometry{640, 480}, out); }, "from a 304x240 sensor");
  refuses([&] { live.add_joints({0, {1, 2, 3}}, out); }, "takes 6");
  live.add_joints({1000, {0, 0, 0, 0, 0, 0}}, out);
  refuses([&] { live.add_joints({1000, {0, 0, 0, 0, 0, 0}}, out); }, "does not follow");
  // The encoders are the source now: a gyroscope sample is ignored, and counted.
  live.add_imu({2000, 0, {}, {1, 2, 3}, {}}, out);
  EXPECT_EQ(live.status().motion_ignored, 1u);
  // Options as imd run's: unknown ones, impossible values, a missing model.
  const auto bad_option = [](const std::vector<std::string>& args, const std::string& expected) {
    try {
      parse_live_settings(args);
      ADD_FAILURE() << "no error; expected one containing: " << expected;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  bad_option({"--threshold", "4"}, "--model");
  bad_option({"--model", "m", "--no-such-option"}, "no-such-option");
  bad_option({"--model", "m", "--objects", "maybe"}, "maybe");
  bad_option({"--model", "m", "--window", "1"}, "window");
  const LiveSettings paper = parse_live_settings({"--model", "m", "--preset", "paper"});
  EXPECT_FALSE(paper.objects.has_value());  // as imd run: --objects auto is off with the paper's method
  EXPECT_FALSE(paper.classifier.time_aligned);
  EXPECT_THROW(LiveLabeller(parse_live_settings({"--model", file("no-model")})), std::exception);
}

}  // namespace
}  // namespace imd
