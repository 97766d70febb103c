// The live mode: the shed policy's rule in closed form (pipeline/load_shedder.hpp), the
// pipeline's packets run or shed by the age they arrive with (every event still labelled, in
// order, every shed one counted), the object stage's thinned fits, and a replay
// faster than the pipeline's capacity whose latency the budget bounds where without it the
// latency grows past the budget.

#include <chrono>
#include <cstring>
#include <thread>

#include <gtest/gtest.h>

#include "corners/cpu_detector.hpp"
#include "egomotion/flow_field_model.hpp"
#include "io/native_format.hpp"
#include "objects/object_segmenter.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/load_shedder.hpp"
#include "pipeline/realtime_replay.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/training_samples.hpp"
#include "sim/simulator.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

using Clock = std::chrono::steady_clock;

TEST(LoadShedder, PicksTheLowestLevelWhosePredictedRunFitsThePlannedShareOfTheBudget) {
  LoadShedder s(0.02);  // planned share: 15 ms
  EXPECT_EQ(s.level_for(1000, 0), ShedLevel::full);  // nothing measured: every level is tried
  EXPECT_EQ(s.level_for(1000, 0.016), ShedLevel::whole);  // waited past the share already
  for (const ShedLevel level : {ShedLevel::full, ShedLevel::half, ShedLevel::quarter, ShedLevel::eighth, ShedLevel::whole})
    s.measured(level, 1000, 1.0);  // the first runs warm up: not measured
  EXPECT_EQ(s.seconds_per_event(ShedLevel::full), 0);
  EXPECT_EQ(s.level_for(1000, 0), ShedLevel::full);
  s.measured(ShedLevel::full, 1000, 0.010);
  EXPECT_DOUBLE_EQ(s.seconds_per_event(ShedLevel::full), 1e-5);
  EXPECT_EQ(s.level_for(1000, 0.004), ShedLevel::full);     // 4 + 10 <= 15 ms
  EXPECT_EQ(s.level_for(1000, 0.006), ShedLevel::half);  // 6 + 10 > 15; half not yet run
  s.measured(ShedLevel::half, 1000, 0.004);
  EXPECT_DOUBLE_EQ(s.seconds_per_event(ShedLevel::full), 1e-5 * LoadShedder::kForget);  // the level below fades
  EXPECT_EQ(s.level_for(1000, 0.006), ShedLevel::half);  // 6 + 4 ms
  s.measured(ShedLevel::half, 1000, 0.006);
  EXPECT_DOUBLE_EQ(s.seconds_per_event(ShedLevel::half), 4e-6 + 0.25 * (6e-6 - 4e-6));
  s.measured(ShedLevel::half, 1000, 1.0);  // a stall counts as twice the prediction
  EXPECT_DOUBLE_EQ(s.seconds_per_event(ShedLevel::half), 4.5e-6 + 0.25 * 4.5e-6);
  // The full level's prediction fades while it is not run, until it is tried again.
  // At 10 ms waited, full fits once its 10 ms prediction has faded to 5: 0.95^14 <= 0.5 < 0.95^13,
  // three fades behind it already.
  int runs = 0;
  while (s.level_for(1000, 0.010) != ShedLevel::full && runs < 100) {
    s.measured(ShedLevel::half, 1000, 0.002);
    ++runs;
  }
  EXPECT_EQ(runs, 11);
  // The cheapest level is the answer when none fits.
  for (const ShedLevel level : {ShedLevel::quarter, ShedLevel::eighth, ShedLevel::whole}) s.measured(level, 1000, 0.02);
  EXPECT_EQ(s.level_for(100000, 0), ShedLevel::whole);
  EXPECT_THROW(LoadShedder(0), std::invalid_argument);
  EXPECT_THROW(LoadShedder(11), std::invalid_argument);
  EXPECT_THROW(LoadShedder(-1), std::invalid_argument);
}

TEST(LoadShedder, FirstKeepsUpWithTheInputRateAndTheCallersOwnTime) {
  LoadShedder s(0.02);
  for (const ShedLevel level : {ShedLevel::full, ShedLevel::half, ShedLevel::quarter, ShedLevel::eighth, ShedLevel::whole})
    s.measured(level, 1000, 1.0);
  s.measured(ShedLevel::full, 1000, 0.001);   // 1 µs an event
  s.measured(ShedLevel::half, 1000, 0.0005);  // 0.5 µs; full's fades to 0.95 µs
  EXPECT_EQ(s.input_rate(), 0);
  s.arrived(1000, 10.000);
  s.arrived(1000, 10.001);
  EXPECT_NEAR(s.input_rate(), 1e6, 1e-3);
  EXPECT_EQ(s.level_for(1000, 0), ShedLevel::half);  // full would take 0.95 of the input's time
  s.arrived(1000, 10.003);  // intervals 1 ms, then 2: 1.25 ms on average, 0.8 M ev/s
  EXPECT_NEAR(s.input_rate(), 0.8e6, 1e-3);
  EXPECT_EQ(s.level_for(1000, 0), ShedLevel::full);  // 0.76
  s.caller_time(1000, 0.0002);                        // the caller's 0.2 µs an event on top: 0.92
  EXPECT_NEAR(s.caller_seconds_per_event(), 2e-7, 1e-15);
  EXPECT_EQ(s.level_for(1000, 0), ShedLevel::half);
}

class LiveMode : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    sim::SimulationConfig train = sim::preset_config("train"), test = sim::preset_config("test-hand-130");
    train.duration_s = 1, test.duration_s = 2;
    sim::simulate(train, dir_->file("train"));
    sim::simulate(test, dir_->file("test"));
    NativeReader events(dir_->file("train") + "/events.imdev");
    TrainingRunSummary summary;
    const auto samples = collect_training_samples(events, velocities_of("train"), {}, summary);
    FlowFieldModel::train(samples, events.info().geometry, {}).save(dir_->file("model"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::vector<VelocitySample> velocities_of(const std::string& name) {
    return recording_velocities(RecordingPaths{dir_->file(name)}, VelocitySourceKind::encoders, {}).samples;
  }
  static std::unique_ptr<IndependentMotionPipeline> pipeline(double budget_s) {
    const SensorGeometry g{304, 240};
    auto p = std::make_unique<IndependentMotionPipeline>(make_cpu_detector(g, {}, 2).detector, g, TrackerParameters{},
                                                         load_flow_predictor(dir_->file("model")), ClassifierOptions{});
    p->set_objects(ObjectParameters{});
    p->set_latency_budget(budget_s);
    for (const VelocitySample& v : velocities_of("test")) p->push_velocity(v);
    return p;
  }
  static EventBuffer test_events() {
    NativeReader reader(dir_->file("test") + "/events.imdev");
    return test::read_all(reader);
  }
  static inline test::TempDir* dir_ = nullptr;
};

TEST_F(LiveMode, WithoutABudgetAnArrivalTimeChangesNothing) {
  const EventBuffer events = test_events();
  auto with_arrival = pipeline(0), without = pipeline(0);
  PipelineOutput a, b;
  for (std::size_t i = 0; i < events.size(); i += 5000) {
    const EventSpan packet = EventSpan(events).subspan(i, std::min<std::size_t>(5000, events.size() - i));
    with_arrival->process(packet, a, Clock::now() - std::chrono::seconds(5));
    without->process(packet, b);
  }
  with_arrival->finish(a);
  without->finish(b);
  ASSERT_EQ(a.flow.size(), b.flow.size());
  EXPECT_EQ(std::memcmp(a.flow.data(), b.flow.data(), a.flow.size() * sizeof(LabelledEvent)), 0);
  EXPECT_EQ(a.events, b.events);
  EXPECT_EQ(with_arrival->statistics().shed_events, 0u);
}

TEST_F(LiveMode, PacketsThatArriveLateAreShedCountedAndStillLabelled) {
  const EventBuffer events = test_events();
  auto p = pipeline(0.02);
  PipelineOutput out;
  std::vector<SegmentedEvent> labelled;
  std::uint64_t shed = 0;
  double fresh_levels[LoadShedder::kLevels] = {};
  const std::int64_t t0 = events.front().t;
  const Clock::time_point start = Clock::now();
  std::size_t i = 0;
  while (i < events.size()) {
    // Packets of 1 ms; those of [1.85 s, 1.95 s), where the object is tracked, arrive a second
    // late (behind a stalled queue).
    std::size_t n = 0;
    const std::int64_t end = events[i].t + 1000;
    while (i + n < events.size() && events[i + n].t < end) ++n;
    const double at_s = static_cast<double>(events[i].t - t0) * 1e-6;
    const bool late = at_s >= 1.85 && at_s < 1.95;
    out.clear();
    // Handed over at twice real time (a packet every half millisecond), the late ones a second late.
    const Clock::time_point handed_over = start + std::chrono::microseconds((end - t0) / 2);
    std::this_thread::sleep_until(handed_over);
    p->process(EventSpan(events).subspan(i, n), out, late ? handed_over - std::chrono::seconds(1) : handed_over);
    if (late) {
      EXPECT_EQ(out.shed_level, ShedLevel::whole);
      EXPECT_EQ(out.shed_events, n);
      EXPECT_TRUE(out.flow.empty());
      shed += n;
    } else {
      fresh_levels[static_cast<std::size_t>(out.shed_level)] += 1;
    }
    labelled.insert(labelled.end(), out.events.begin(), out.events.end());
    i += n;
  }
  out.clear();
  p->finish(out);
  labelled.insert(labelled.end(), out.events.begin(), out.events.end());
  // Every event is labelled, in order; the shed ones are counted.
  ASSERT_EQ(labelled.size(), events.size());
  for (std::size_t k = 0; k < events.size(); ++k) ASSERT_EQ(labelled[k].event, events[k]) << k;
  EXPECT_GE(p->statistics().passed_events, shed);
  EXPECT_GE(p->statistics().shed_events, p->statistics().passed_events);
  // Well below capacity, the packets on time run fully but for stalls of the machine.
  EXPECT_GT(fresh_levels[0], 0.8 * (fresh_levels[0] + fresh_levels[1] + fresh_levels[2] + fresh_levels[3] + fresh_levels[4]));
  EXPECT_GT(shed, 5000u);
}

TEST_F(LiveMode, ThinnedFitsKeepTheEvidenceAboutWhatItIs) {
  const EventBuffer events = test_events();
  std::vector<CornerEvent> corners;
  for (const Event& e : events) corners.push_back({e, 0, false});
  std::uint64_t evidence[2] = {0, 0};
  for (const std::uint32_t fit_every : {1u, 8u}) {
    ObjectSegmenter s({304, 240}, ObjectParameters{});
    const auto model = load_flow_predictor(dir_->file("model"));
    s.set_prediction(model->field(velocities_of("test").front().v));
    std::vector<SegmentedEvent> out;
    std::vector<ObjectTrack> objects;
    s.process(corners, {}, out, objects, fit_every);
    evidence[fit_every == 1 ? 0 : 1] = s.statistics().evidence_events;
  }
  // One fit in 8: about an eighth of the events carry evidence (each weighing 8).
  EXPECT_GT(evidence[1] * 8, evidence[0] / 2);
  EXPECT_LT(evidence[1] * 8, evidence[0] * 2);
}

TEST_F(LiveMode, TheBudgetBoundsTheLatencyOfAReplayFasterThanCapacity) {
  NativeReader probe(dir_->file("test") + "/events.imdev");
  const double recording_rate = static_cast<double>(probe.event_count()) / 2.0;
  // Capacity: the packets back to back.
  double capacity = 0;
  {
    auto p = pipeline(0);
    NativeReader events(dir_->file("test") + "/events.imdev");
    capacity = RealtimeReplay({1e6, 1000}).run(events, *p, [](const ReplayPacket&, const PipelineOutput&) {}).achieved_rate;
  }
  ASSERT_GT(capacity, 0);
  const double speed = 4 * capacity / recording_rate, budget_s = 0.03;
  ReplaySummary bounded, unbounded;
  for (const double budget : {budget_s, 0.0}) {
    auto p = pipeline(budget);
    NativeReader events(dir_->file("test") + "/events.imdev");
    std::uint64_t shed = 0, seen = 0;
    const ReplaySummary r = RealtimeReplay({speed, 1000}).run(events, *p, [&](const ReplayPacket& packet, const PipelineOutput& o) {
      EXPECT_EQ(packet.shed_events, o.shed_events);
      shed += o.shed_events;
      seen += packet.events;
    });
    EXPECT_EQ(seen, probe.event_count());
    EXPECT_EQ(r.shed_events, shed);
    EXPECT_EQ(p->statistics().shed_events, shed);
    (budget > 0 ? bounded : unbounded) = r;
  }
  EXPECT_GT(bounded.shed_events, 0u);
  EXPECT_EQ(unbounded.shed_events, 0u);
  // Within the budget but for the machine's stalls (other tests share its cores), and far
  // below the latency without one.
  EXPECT_GT(unbounded.latency.quantile(0.99), 2 * budget_s) << "a replay this fast outruns the pipeline without a budget";
  EXPECT_LE(bounded.latency.quantile(0.5), budget_s);
  EXPECT_LE(bounded.latency.quantile(0.99), 1.5 * budget_s);
}

TEST_F(LiveMode, ABudgetAndDeferredLabelsExcludeEachOther) {
  auto p = pipeline(0);
  p->set_deferred(true);
  EXPECT_THROW(p->set_latency_budget(0.02), std::logic_error);
  p->set_deferred(false);
  p->set_latency_budget(0.02);
  EXPECT_THROW(p->set_deferred(true), std::logic_error);
  EXPECT_THROW(p->set_latency_budget(20), std::invalid_argument);
}

}  // namespace
}  // namespace imd
