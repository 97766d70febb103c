#pragma once
// A recording handed to the pipeline as a camera driver would hand it over live: at `speed`
// times real time (event time t arrives (t - t0) / speed after the start), in a packet every
// packet_us of wall time (a driver's period: packet_us × speed of event time), each when its
// span has passed. The pipeline runs in live
// mode (its latency budget, if set, sheds what it cannot label in time); each event's latency
// runs from its own arrival to the end of its packet's run, when its flow labels are out (with
// the object stage, its event label follows ObjectParameters::label_delay_s of event time
// later, by design). When the pipeline falls behind, the next packets are handed over late:
// that wait is latency too.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "events/event_stream.hpp"
#include "pipeline/independent_motion_pipeline.hpp"

namespace imd {

// How a recording is handed over.
struct ReplayOptions {
  double speed = 1;              // times real time: > 0
  std::int64_t packet_us = 1000;  // wall time per packet: > 0
  // Throws std::invalid_argument for impossible values.
  void validate() const;
};

// One packet's fate.
struct ReplayPacket {
  std::int64_t first_t = 0;               // its first event's time, µs
  std::int64_t last_t = 0;                // its last event's time, µs
  std::uint32_t events = 0;               // its events
  std::uint32_t shed_events = 0;          // of those, left out of the corner stage
  ShedLevel shed_level = ShedLevel::full;  // the level it ran at
  double waited_s = 0;                   // from its hand-over to the start of its run
  double latency_s = 0;                  // from its first event's arrival to the end of its run
};

// Per-event latencies, from arrival to the end of the packet's run, in 10 µs bins up to 10 s.
class LatencyHistogram {
 public:
  static constexpr double kBinSeconds = 1e-5;  // a bin's width
  LatencyHistogram();
  // One event's latency, s.
  void add(double latency_s);
  std::uint64_t count() const { return count_; }  // latencies added
  // The q-quantile, to a bin (its upper edge); 0 when empty; 10 s for what lies beyond.
  double quantile(double q) const;
  double max() const { return max_; }  // s

 private:
  std::vector<std::uint64_t> bins_;  // the last one: 10 s and more
  std::uint64_t count_ = 0;
  double max_ = 0;
};

// What a replay did.
struct ReplaySummary {
  std::uint64_t events = 0;       // handed over
  std::uint64_t shed_events = 0;  // of those, left out of the corner stage
  std::array<std::uint64_t, LoadShedder::kLevels> packets_at_level{};  // packets run at each shed level
  std::uint64_t packets = 0;       // handed over
  // Of those, run at any shed level but full.
  std::uint64_t shed_packets() const { return packets - packets_at_level[0]; }
  double wall_s = 0;              // from the start to the end of the last packet's run
  double input_rate = 0;          // events per second of wall time, as handed over
  double achieved_rate = 0;       // events per second of wall time, as run
  LatencyHistogram latency;       // per event, from its arrival
};

// Replays recordings as a driver hands them over (see the top of this file).
class RealtimeReplay {
 public:
  // Throws std::invalid_argument for impossible options.
  explicit RealtimeReplay(const ReplayOptions& options);
  // Reads `events` to the end, handing each packet to `pipeline` on time, and calls
  // sink(packet, output) after each run with the packet's output (cleared before each). Velocity
  // samples are the caller's to push beforehand (a recording's motion log is all there at once).
  // Returns what happened; the pipeline's finish() is the caller's.
  ReplaySummary run(EventStream& events, IndependentMotionPipeline& pipeline,
                    const std::function<void(const ReplayPacket&, const PipelineOutput&)>& sink);

 private:
  ReplayOptions options_;
};

}  // namespace imd
