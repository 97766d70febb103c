#pragma once
// imd run for a robot: event packets and motion samples (joint encoders or a gyroscope) go in as
// they arrive, in any interleaving, and each call hands back what has been decided since the
// last: the independent events, the objects' rows and a status (rates, latency). The labels
// equal imd run's on the same events and motion log, because the pipeline sees them in the same
// order: an event runs only once the motion log has reached its time (every sample at or before
// it has arrived), or once the events have run max_wait_s of event time past the log (a stalled
// log). No middleware in here: a ROS 1 or ROS 2 node is a thin wrapper (ros/).

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "events/event.hpp"
#include "events/object_track.hpp"
#include "events/proprioception.hpp"
#include "events/sensor_geometry.hpp"
#include "live/live_settings.hpp"
#include "pipeline/independent_motion_pipeline.hpp"

namespace imd {

// One event labelled independent motion.
struct IndependentEvent {
  std::int64_t t = 0;       // µs, the events' clock
  std::uint16_t x = 0;      // pixel column
  std::uint16_t y = 0;      // pixel row
  std::uint8_t p = 0;       // polarity, 1 ON
  // The Mahalanobis distance of its flow where the event is a flow event (imd run's
  // labelled.imdlab); NaN for the object stage's other events.
  float distance = 0;
  std::uint32_t object = 0;  // its track's id (objects.csv, event_objects.imdarr); 0 with the object stage off
  friend bool operator==(const IndependentEvent&, const IndependentEvent&) = default;  // field by field (NaN unequal)
};

// How the labeller is keeping up.
struct LiveStatus {
  std::uint64_t events_received = 0;   // events handed in
  std::uint64_t events_processed = 0;  // of those, run through the pipeline
  std::uint64_t events_labelled = 0;   // of those, with their final label handed out
  std::uint64_t events_held = 0;       // waiting for the motion log
  std::uint64_t events_ahead_of_motion = 0;  // run before the motion log reached them (max_wait_s)
  std::uint64_t independent_events = 0;      // handed out as independent
  // Of the events processed, left out of the corner stage under the latency budget (and of
  // those, left out of the object stage too); each is still labelled.
  std::uint64_t events_shed = 0, events_shed_whole = 0;
  std::uint64_t motion_samples = 0;    // motion samples used
  std::uint64_t motion_ignored = 0;    // of the other kind than the one in use
  std::int64_t newest_event_us = 0;    // the newest event's time (0 before any)
  std::int64_t newest_motion_us = 0;   // the newest motion sample's time (0 before any)
  std::uint64_t streams = 0;           // streams finished (finish())
  // Over the last second of wall time: events handed in and processed per second.
  double input_rate = 0, processed_rate = 0;
  // Wall time from a packet's arrival to the handing out of its last event's label (what the
  // hold, the 30 ms label delay of the object stage and the computing add up to), s: the last
  // packet completed and the mean and maximum over the last second (0 when none completed).
  double latency_s = 0, latency_mean_s = 0, latency_max_s = 0;
};

// What one call decided.
struct LiveOutput {
  std::vector<IndependentEvent> independent;  // in input order
  std::vector<ObjectTrack> objects;           // objects.csv's rows, in time order
  std::uint64_t shed_events = 0;              // events this call ran with work shed (LiveStatus::events_shed)
  // Empties both and the count.
  void clear() {
    independent.clear();
    objects.clear();
    shed_events = 0;
  }
};

// imd run, streaming: event packets and motion samples in, labels out as soon as they are final.
class LiveLabeller {
 public:
  using Clock = std::chrono::steady_clock;  // arrival times, for the latency
  // Loads the model (throws naming the folder, as imd run does); the pipeline itself is built at
  // the first packet, whose sensor size it takes.
  explicit LiveLabeller(LiveSettings settings);

  // A packet of events in time order, none before the last one handed in, from a sensor of this
  // size (the same for every packet of a stream). Appends what is decided to `out`. Throws
  // std::invalid_argument, taking nothing of the packet, for events out of order, outside the
  // sensor, or a sensor that changed.
  void add_events(EventSpan events, SensorGeometry geometry, LiveOutput& out, Clock::time_point arrival = Clock::now());
  // An encoder reading (degrees) on the motion log's clock (moved by --time-offset), its time
  // after the last one's; its velocity comes from the
  // same estimator as imd run's (egomotion/velocity_source.hpp). Appends what it releases.
  // Throws std::invalid_argument for a time that does not increase or a joint count that is
  // not the model's; ignored (and counted) when the gyro is the source in use.
  void add_joints(const JointSample& sample, LiveOutput& out);
  // A gyroscope reading (°/s); as add_joints, the other way round.
  void add_imu(const ImuSample& sample, LiveOutput& out);
  // The end of a stream: every held event runs, with the motion it has, and every label and the
  // last objects are handed out. The next packet starts a new stream (a new pipeline, a new
  // velocity estimator, track ids from 1 again), as a new imd run would.
  void finish(LiveOutput& out);

  // Events handed in whose labels are not yet handed out.
  bool pending() const { return status_.events_received > status_.events_labelled; }
  // The newest event's and motion sample's time in the current stream (nullopt before its
  // first, and after finish()): what the next one must not precede.
  std::optional<std::int64_t> stream_event_us() const { return have_events_ ? std::optional(status_.newest_event_us) : std::nullopt; }
  std::optional<std::int64_t> stream_motion_us() const { return have_motion_ ? std::optional(status_.newest_motion_us) : std::nullopt; }  // as stream_event_us
  // The counters, with rates and latencies over the second before `now`.
  LiveStatus status(Clock::time_point now = Clock::now());
  const LiveSettings& settings() const { return settings_; }  // as given
  // The current stream's corner stage, as imd run prints it ("avx-512 on 2 threads: auto: no
  // GPU ..."); empty before the first packet.
  const std::string& backend() const { return backend_; }

 private:
  void add_velocity(VelocitySample v, VelocitySourceKind kind, LiveOutput& out);
  // Runs the held events the motion log covers (all with `everything`).
  void release(LiveOutput& out, bool everything);
  void run(EventSpan events, LiveOutput& out);
  // Hands out the pipeline's per-event labels and objects, and completes packets.
  void collect(PipelineOutput& o, LiveOutput& out);
  void label_done(std::uint64_t labelled);
  void start_stream(SensorGeometry geometry);

  LiveSettings settings_;
  std::unique_ptr<FlowPredictor> next_model_;  // loaded, for the next stream's pipeline
  int input_dimensions_ = 0;                   // the model's
  std::unique_ptr<IndependentMotionPipeline> pipeline_;  // the stream's, from its first packet
  SensorGeometry geometry_;
  VelocitySourceKind source_ = VelocitySourceKind::automatic;  // the stream's, once a sample fixed it
  std::optional<AdaptiveWindowEstimator> estimator_;           // encoders: the stream's
  std::deque<VelocitySample> waiting_velocities_;  // before the stream's pipeline exists
  bool have_motion_ = false;
  bool have_events_ = false;
  bool processed_any_ = false;        // events of this stream have run
  std::int64_t processed_until_us_ = 0;  // the newest of them
  EventBuffer held_;  // events waiting for the motion log, in time order
  // Each flow event's input index and distance, until the object stage labels that event.
  struct FlowDistance {
    std::uint64_t index;
    float distance;
  };
  std::deque<FlowDistance> distances_;
  PipelineOutput pipeline_output_;
  // Packets not yet wholly labelled: the count of events up to their end and their arrival.
  struct Arrival {
    std::uint64_t end;
    Clock::time_point at;
  };
  std::deque<Arrival> arrivals_;
  // Recent history for the rates and latencies: (wall time, count or latency).
  struct Mark {
    Clock::time_point at;
    double value;
  };
  std::deque<Mark> received_marks_, processed_marks_, latency_marks_;
  std::string backend_;
  LiveStatus status_;
};

}  // namespace imd
