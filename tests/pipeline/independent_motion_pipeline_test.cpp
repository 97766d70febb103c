// The pipeline end to end on short simulated recordings: a model learned from the static scene,
// then a test recording labelled. Fed live (packets of any size, velocity samples as they
// arrive, corners on Vulkan; or each packet's last chunk deferred to the next call) it gives the
// same labels as fed from a file; dense fits only give the same labels to the flow events they
// keep; the labels agree with the simulator's well above chance.

#include "pipeline/independent_motion_pipeline.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <random>

#include <gtest/gtest.h>

#include "corner_backend.hpp"
#include "corners/cpu_detector.hpp"
#include "eval/precision_recall.hpp"
#include "io/event_array_format.hpp"
#include "io/native_format.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/source_events.hpp"
#include "pipeline/training_samples.hpp"
#include "sim/simulator.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

std::string simulated(const test::TempDir& dir, const std::string& preset, double seconds, std::uint64_t seed) {
  sim::SimulationConfig c = sim::preset_config(preset);
  c.duration_s = seconds;
  c.seed = seed;
  const std::string out = dir.file(preset);
  sim::simulate(c, out);
  return out;
}

std::vector<VelocitySample> velocities_of(const std::string& rec) {
  return recording_velocities(RecordingPaths{rec}, VelocitySourceKind::encoders, {}).samples;
}

EgoMotionModel trained_on(const std::string& rec) {
  NativeReader events(RecordingPaths{rec}.events());
  TrainingRunSummary summary;
  const std::vector<TrainingSample> samples = collect_training_samples(events, velocities_of(rec), {}, summary);
  TrainingOptions o;
  o.folds = 2;
  o.c_grid = {1, 10};
  o.gamma_grid = {1};
  o.nu_grid = {0.5};
  return EgoMotionModel::train(samples, o);
}

TEST(IndependentMotionPipeline, LabelsLiveAsFromAFileAndAgreeWithTheSimulator) {
  test::TempDir dir;
  const std::string train = simulated(dir, "train", 3, 1), rec = simulated(dir, "test-hand-130", 2, 1);
  const EgoMotionModel model = trained_on(train);
  const std::string model_dir = dir.file("model");
  model.save(model_dir);
  NativeReader reader(RecordingPaths{rec}.events());
  const SensorGeometry g = reader.info().geometry;
  const EventBuffer events = test::read_all(reader);
  const std::vector<VelocitySample> velocities = velocities_of(rec);

  // From a file: every velocity sample known in advance, events in large blocks, CPU corners.
  IndependentMotionPipeline batch(make_cpu_detector(g, {}).detector, g, {}, load_flow_predictor(model_dir), {});
  for (const VelocitySample& v : velocities) batch.push_velocity(v);
  std::vector<LabelledEvent> from_file;
  std::vector<CornerEvent> corner_events;
  for (std::size_t i = 0; i < events.size(); i += 65536) {
    batch.process(EventSpan(events).subspan(i, std::min<std::size_t>(65536, events.size() - i)), from_file);
    corner_events.insert(corner_events.end(), batch.corner_events().begin(), batch.corner_events().end());
  }
  batch.finish();

  // The stages one after the other, on all cores and on one, in a single packet: the overlapped
  // run above (packets of 65536 are run in overlapped chunks) gives the same labels.
  for (const unsigned threads : {1u, 2u}) {
    IndependentMotionPipeline sequential(make_cpu_detector(g, {}, threads).detector, g, {}, load_flow_predictor(model_dir), {});
    sequential.set_overlap(false);
    for (const VelocitySample& v : velocities) sequential.push_velocity(v);
    std::vector<LabelledEvent> one_by_one;
    sequential.process(events, one_by_one);
    ASSERT_EQ(one_by_one.size(), from_file.size()) << threads;
    EXPECT_EQ(std::memcmp(one_by_one.data(), from_file.data(), from_file.size() * sizeof(LabelledEvent)), 0) << threads;
    EXPECT_EQ(sequential.statistics().independent_events, batch.statistics().independent_events);
  }
  // Deferred (imd run's default): each overlapped packet's last chunk is tracked beside the next
  // packet's first; its labels come with the next call, or with finish(out). Packets of sizes
  // that are overlapped (at least two chunks of 16384) and not (5000, run after the held-back
  // chunk), on one thread and two: the same labels, concatenated, as from the file.
  for (const unsigned threads : {1u, 2u}) {
    IndependentMotionPipeline deferred(make_cpu_detector(g, {}, threads).detector, g, {}, load_flow_predictor(model_dir), {});
    deferred.set_deferred(true);
    for (const VelocitySample& v : velocities) deferred.push_velocity(v);
    std::vector<LabelledEvent> labelled;
    const std::size_t sizes[] = {65536, 40000, 5000, 100000, 32768};
    std::size_t last = 0;
    for (std::size_t i = 0, k = 0; i < events.size(); ++k, i += last) {
      last = std::min(sizes[k % std::size(sizes)], events.size() - i);
      deferred.process(EventSpan(events).subspan(i, last), labelled);
      if (k == 0) {  // the first packet's last chunk is still held back
        const std::int64_t end = events[last - 1].t;
        const auto in_packet = std::count_if(from_file.begin(), from_file.end(), [&](const LabelledEvent& l) { return l.flow.event.t <= end; });
        EXPECT_LT(labelled.size(), static_cast<std::size_t>(in_packet)) << threads;
      }
    }
    if (last >= 32768) {
      EXPECT_THROW(deferred.finish(), std::logic_error);
    }
    deferred.finish(labelled);
    ASSERT_EQ(labelled.size(), from_file.size()) << threads;
    EXPECT_EQ(std::memcmp(labelled.data(), from_file.data(), from_file.size() * sizeof(LabelledEvent)), 0) << threads;
    EXPECT_EQ(deferred.statistics().independent_events, batch.statistics().independent_events);
    EXPECT_THROW(deferred.set_flow_hook([](std::span<FlowEvent>) {}), std::logic_error);
  }

  // The object stage: a label and object for every event, in order, the same whether fed from
  // a file or deferred in packets of any size on two threads; its labels agree with the
  // simulator's well above chance and its objects are confirmed tracks.
  {
    const auto objects_run = [&](unsigned threads, bool deferred_on, std::span<const std::size_t> sizes) {
      IndependentMotionPipeline p(make_cpu_detector(g, {}, threads).detector, g, {}, load_flow_predictor(model_dir), {});
      p.set_objects({});
      p.set_deferred(deferred_on);
      for (const VelocitySample& v : velocities) p.push_velocity(v);
      PipelineOutput out;
      for (std::size_t i = 0, k = 0, n = 0; i < events.size(); ++k, i += n) {
        n = std::min(sizes[k % sizes.size()], events.size() - i);
        p.process(EventSpan(events).subspan(i, n), out);
      }
      EXPECT_THROW(p.finish(), std::logic_error);
      p.finish(out);
      return out;
    };
    const std::size_t blocks[] = {65536}, mixed[] = {65536, 40000, 5000, 100000, 32768};
    const PipelineOutput reference = objects_run(1, false, blocks), live = objects_run(2, true, mixed);
    ASSERT_EQ(reference.events.size(), events.size());
    EXPECT_EQ(reference.flow, from_file);
    EXPECT_EQ(live.events, reference.events);
    EXPECT_EQ(live.objects, reference.objects);
    EventArrayReader<EventLabel> truth_reader(RecordingPaths{rec}.labels());
    std::vector<EventLabel> truth(truth_reader.count());
    truth_reader.read(truth);
    ASSERT_EQ(truth.size(), events.size());
    std::size_t tp = 0, fp = 0, fn = 0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      ASSERT_EQ(reference.events[i].event, events[i]);
      const bool object = truth[i] == EventLabel::object, independent = reference.events[i].independent != 0;
      tp += object && independent;
      fp += !object && independent;
      fn += object && !independent;
    }
    // On these 2 s the box moves for a fraction of the time (under 4 % of the events are its):
    // the labels are precise far beyond chance, and find part of it after the tracks' warm-up.
    EXPECT_GT(static_cast<double>(tp) / static_cast<double>(tp + fp), 0.8) << tp << " " << fp << " " << fn;
    EXPECT_GT(static_cast<double>(tp) / static_cast<double>(tp + fn), 0.1) << tp << " " << fp << " " << fn;
    EXPECT_TRUE(std::any_of(reference.objects.begin(), reference.objects.end(),
                            [](const ObjectTrack& r) { return r.state == TrackState::confirmed && r.events > 0; }));
    std::vector<LabelledEvent> flow_only;
    IndependentMotionPipeline refuses(make_cpu_detector(g, {}).detector, g, {}, load_flow_predictor(model_dir), {});
    refuses.set_objects({});
    EXPECT_THROW(refuses.process(events, flow_only), std::logic_error);
  }

  // Dense fits only (--span-events 45 on imd run, the flow-accuracy option of docs/results.md):
  // the labelled events of the defaults whose fit counts at least 45 events within its span,
  // field for field, since the classifier labels each flow event by itself: a user can filter a
  // default run for accurate velocities and keep its labels.
  {
    TrackerParameters dense_fits;
    dense_fits.span_events = 45;
    IndependentMotionPipeline dense(make_cpu_detector(g, {}).detector, g, dense_fits, load_flow_predictor(model_dir), {});
    for (const VelocitySample& v : velocities) dense.push_velocity(v);
    std::vector<LabelledEvent> dense_labelled, enough;
    dense.process(events, dense_labelled);
    std::copy_if(from_file.begin(), from_file.end(), std::back_inserter(enough), [](const LabelledEvent& l) { return l.flow.fit_events >= 45; });
    ASSERT_FALSE(dense_labelled.empty());
    EXPECT_LT(dense_labelled.size(), from_file.size());
    ASSERT_EQ(dense_labelled.size(), enough.size());
    EXPECT_EQ(std::memcmp(dense_labelled.data(), enough.data(), enough.size() * sizeof(LabelledEvent)), 0);
    EXPECT_GT(std::count_if(enough.begin(), enough.end(), [](const LabelledEvent& l) { return l.independent != 0; }), 0);
  }

  // An event outside the sensor is refused before anything of its packet is run.
  EventBuffer bad(events.begin(), events.begin() + 40000);
  bad[39000].y = static_cast<std::uint16_t>(g.height);
  std::vector<LabelledEvent> none;
  EXPECT_THROW(batch.process(bad, none), std::invalid_argument);
  EXPECT_TRUE(none.empty());

  // Live: packets of random sizes; a velocity sample is pushed once the events have reached its
  // time, as a robot's would arrive; corners on the Vulkan device in small batches.
  IMD_REQUIRE_VULKAN();
  vk::CornerBackend vulkan = vk::open_corner_backend(vk::CornerBackendKind::vulkan, g, {}, 777);
  ASSERT_EQ(vulkan.name, "vulkan") << vulkan.fallback_reason;
  IndependentMotionPipeline live(std::move(vulkan.detector), g, {}, load_flow_predictor(model_dir), {});
  std::vector<LabelledEvent> from_live;
  std::mt19937 random(5);
  std::size_t next_sample = 0;
  for (std::size_t i = 0; i < events.size();) {
    const std::size_t n = std::min<std::size_t>(std::uniform_int_distribution<std::size_t>(1, 5000)(random), events.size() - i);
    const std::int64_t packet_end = events[i + n - 1].t;
    while (next_sample < velocities.size() && velocities[next_sample].t <= packet_end) live.push_velocity(velocities[next_sample++]);
    live.process(EventSpan(events).subspan(i, n), from_live);
    i += n;
  }
  ASSERT_EQ(from_live.size(), from_file.size());
  for (std::size_t i = 0; i < from_file.size(); ++i) {
    ASSERT_EQ(from_live[i].flow.event, from_file[i].flow.event) << i;
    ASSERT_EQ(from_live[i].distance, from_file[i].distance) << i;
    ASSERT_EQ(from_live[i].independent, from_file[i].independent) << i;
  }
  EXPECT_EQ(live.statistics().independent_events, batch.statistics().independent_events);

  // Against the simulator's per-event labels.
  EventArrayReader<EventLabel> label_reader(RecordingPaths{rec}.labels());
  std::vector<EventLabel> labels(label_reader.count());
  label_reader.read(labels);
  PrecisionRecall pr;
  std::uint64_t object = 0, true_positive = 0, positive = 0;
  for_each_source(std::span<const CornerEvent>(corner_events), std::span<const LabelledEvent>(from_file),
                  [](const LabelledEvent& l) { return l.flow.event; },
                  [&](std::size_t i, const LabelledEvent& l) {
                    const bool is_object = labels[i] == EventLabel::object;
                    pr.add(l.distance, is_object);
                    object += is_object;
                    positive += l.independent;
                    true_positive += is_object && l.independent;
                  });
  ASSERT_GT(object, 0u);
  const double prevalence = static_cast<double>(object) / static_cast<double>(from_file.size());
  const double precision = static_cast<double>(true_positive) / static_cast<double>(positive);
  const double recall = static_cast<double>(true_positive) / static_cast<double>(object);
  const PrCurve curve = pr.curve();
  std::printf("prevalence %.3f, at T = 4 precision %.3f recall %.3f; precision at recall 0.2 %.3f, AP %.3f\n", prevalence, precision, recall,
              curve.precision_at_recall(0.2), curve.average_precision);
  // Floors, against chance (the prevalence, 0.043 here). Measured when set: at T = 4 precision
  // 0.224, recall 0.437; precision at recall 0.2 0.361; AP 0.294.
  EXPECT_GT(precision, 3 * prevalence);
  EXPECT_GT(recall, 0.25);
  EXPECT_GT(curve.precision_at_recall(0.2), 5 * prevalence);
  EXPECT_GT(curve.average_precision, 4 * prevalence);
}

// A robot's log can lag its events: a sample older than events already run applies from the
// newest of them on (the stages cannot go back), and the flow events are those of a file's run.
TEST(IndependentMotionPipeline, ALateVelocitySampleAppliesFromNowOn) {
  test::TempDir dir;
  const std::string train = simulated(dir, "train", 2, 3), rec = simulated(dir, "test-hand-130", 1, 3);
  const std::string model_dir = dir.file("model");
  trained_on(train).save(model_dir);
  NativeReader reader(RecordingPaths{rec}.events());
  const SensorGeometry g = reader.info().geometry;
  const EventBuffer events = test::read_all(reader);
  const std::vector<VelocitySample> velocities = velocities_of(rec);
  IndependentMotionPipeline batch(make_cpu_detector(g, {}).detector, g, {}, load_flow_predictor(model_dir), {});
  for (const VelocitySample& v : velocities) batch.push_velocity(v);
  std::vector<LabelledEvent> from_file, late_labels;
  batch.process(events, from_file);
  batch.finish(from_file);

  IndependentMotionPipeline late(make_cpu_detector(g, {}).detector, g, {}, load_flow_predictor(model_dir), {});
  late.push_velocity(velocities.front());
  std::size_t next_sample = 1;
  for (std::size_t i = 0; i < events.size(); i += 20000) {
    const EventSpan packet = EventSpan(events).subspan(i, std::min<std::size_t>(20000, events.size() - i));
    ASSERT_NO_THROW(late.process(packet, late_labels)) << "packet at event " << i;
    // The packet's samples arrive after it has run: each of them late.
    while (next_sample < velocities.size() && velocities[next_sample].t <= packet.back().t) late.push_velocity(velocities[next_sample++]);
  }
  late.finish(late_labels);
  ASSERT_EQ(late_labels.size(), from_file.size());
  for (std::size_t i = 0; i < from_file.size(); ++i) ASSERT_EQ(late_labels[i].flow.event, from_file[i].flow.event) << i;
}

}  // namespace
}  // namespace imd
