// Time bases far from zero: the same events and velocity samples shifted to start near 2^62 µs
// give the same labels (every field but t) as they do starting at zero, and the Vulkan corner
// stage the CPU's scores there; and a YARP log whose
// clock wraps hundreds of times decodes to the events it was written from, so its labels are
// those of the original too.

#include <gtest/gtest.h>

#include "corner_backend.hpp"
#include "corners/cpu_detector.hpp"
#include "egomotion/flow_field_model.hpp"
#include "io/event_files.hpp"
#include "io/native_format.hpp"
#include "io/recording.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/training_samples.hpp"
#include "sim/simulator.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

struct Recording {
  EventBuffer events;
  std::vector<VelocitySample> velocities;
  SensorGeometry geometry;
};

Recording simulated(const test::TempDir& dir, const std::string& preset, double seconds) {
  sim::SimulationConfig c = sim::preset_config(preset);
  c.duration_s = seconds;
  const std::string out = dir.file(preset);
  sim::simulate(c, out);
  NativeReader reader(RecordingPaths{out}.events());
  return {test::read_all(reader), recording_velocities(RecordingPaths{out}, VelocitySourceKind::encoders, {}).samples,
          reader.info().geometry};
}

Recording shifted(Recording r, std::int64_t by) {
  for (Event& e : r.events) e.t += by;
  for (VelocitySample& v : r.velocities) v.t += by;
  return r;
}

std::vector<LabelledEvent> labelled(const Recording& r, const std::string& model_dir) {
  IndependentMotionPipeline pipeline(make_cpu_detector(r.geometry, {}).detector, r.geometry, {}, load_flow_predictor(model_dir), {});
  for (const VelocitySample& v : r.velocities) pipeline.push_velocity(v);
  std::vector<LabelledEvent> out;
  pipeline.process(r.events, out);
  pipeline.finish();
  return out;
}

class FarTimeBase : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    const Recording train = simulated(*dir_, "train", 1.5);
    test::VectorStream stream(train.events, train.geometry);
    TrainingRunSummary summary;
    FlowFieldModel::train(collect_training_samples(stream, train.velocities, {}, summary), train.geometry, {}).save(dir_->file("model"));
    recording_ = new Recording(simulated(*dir_, "test-hand-130", 1.0));
  }
  static void TearDownTestSuite() {
    delete recording_;
    delete dir_;
  }
  static void expect_same_labels_shifted(const std::vector<LabelledEvent>& a, const std::vector<LabelledEvent>& b, std::int64_t by) {
    ASSERT_EQ(a.size(), b.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      LabelledEvent moved = a[i];
      moved.flow.event.t += by;
      differ += !(moved == b[i]);
    }
    EXPECT_EQ(differ, 0u) << "of " << a.size() << " labelled events";
  }
  static test::TempDir* dir_;
  static Recording* recording_;
};

test::TempDir* FarTimeBase::dir_ = nullptr;
Recording* FarTimeBase::recording_ = nullptr;

TEST_F(FarTimeBase, NearTwoToTheSixtySecondGivesTheLabelsOfZero) {
  const std::int64_t start = recording_->events.front().t;
  const Recording at_zero = shifted(*recording_, -start);
  const std::int64_t far = (std::int64_t{1} << 62) - start;
  const Recording at_far = shifted(*recording_, far);
  const auto zero = labelled(at_zero, dir_->file("model"));
  EXPECT_GT(zero.size(), 1000u);
  expect_same_labels_shifted(zero, labelled(at_far, dir_->file("model")), far + start);
}

TEST_F(FarTimeBase, TheVulkanCornerStageScoresAsTheCpuNearTwoToTheSixtySecond) {
  IMD_REQUIRE_VULKAN();
  const std::int64_t far = (std::int64_t{1} << 62) - recording_->events.front().t;
  const Recording at_far = shifted(*recording_, far);
  const EventSpan events = EventSpan(at_far.events).first(200000);
  std::vector<CornerEvent> cpu, gpu;
  make_cpu_detector(at_far.geometry, {}).detector->process(events, cpu);
  vk::CornerBackend vulkan = vk::open_corner_backend(vk::CornerBackendKind::vulkan, at_far.geometry, {}, 65536, 1);
  ASSERT_EQ(vulkan.name, "vulkan") << vulkan.fallback_reason;
  vulkan.detector->process(events, gpu);
  ASSERT_EQ(cpu.size(), gpu.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < cpu.size(); ++i) differ += !(cpu[i] == gpu[i]);
  EXPECT_EQ(differ, 0u) << "of " << cpu.size();
}

TEST_F(FarTimeBase, AYarpClockWrappingHundredsOfTimesGivesTheLabelsOfTheOriginal) {
  // 1 µs ticks and a 12-bit timestamp: the clock wraps every 4.096 ms, 244 times a second.
  const Recording& original = *recording_;
  const std::string path = dir_->file("data.log");
  {
    std::string log;
    const std::uint32_t mask = (1u << 12) - 1;
    for (std::size_t i = 0, bottle = 0; i < original.events.size(); ++bottle) {
      log += std::to_string(bottle) + " 1000.0 AE (";
      for (std::size_t k = 0; k < 100 && i < original.events.size(); ++k, ++i) {
        const Event& e = original.events[i];
        const std::uint32_t address = (std::uint32_t{e.y} << 10) | (std::uint32_t{e.x} << 1) | (e.p ? 0u : 1u);  // raw p 0 is ON
        if (k) log += ' ';
        log += std::to_string(static_cast<std::uint32_t>(e.t) & mask);
        log += ' ';
        log += std::to_string(address);
      }
      log += ")\n";
    }
    test::write_bytes(path, log);
  }
  ReadOptions o;
  o.format = EventFormat::yarp;
  o.geometry = original.geometry;
  o.yarp.tick_ns = 1000;
  o.yarp.timestamp_bits = 12;
  auto reader = open_event_reader(path, o);
  Recording decoded{test::read_all(*reader), original.velocities, original.geometry};
  ASSERT_EQ(decoded.events.size(), original.events.size());
  EXPECT_GT(decoded.events.back().t - decoded.events.front().t, 200 * 4096) << "wraps";
  // The decoding starts the clock at the first raw value: the events are the original's shifted.
  const std::int64_t by = decoded.events.front().t - original.events.front().t;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < original.events.size(); ++i) {
    Event moved = original.events[i];
    moved.t += by;
    differ += !(moved == decoded.events[i]);
  }
  ASSERT_EQ(differ, 0u);
  for (VelocitySample& v : decoded.velocities) v.t += by;
  expect_same_labels_shifted(labelled(original, dir_->file("model")), labelled(decoded, dir_->file("model")), by);
}

}  // namespace
}  // namespace imd
