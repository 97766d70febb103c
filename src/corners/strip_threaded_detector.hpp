#pragma once
// The corner stage on several cores, exactly: the sensor is cut into vertical strips, one per
// worker. Each strip keeps the surface of its columns plus an l-pixel halo on either side,
// applies every event that falls there in time order, and scores only the events of its own
// columns. An event's window never leaves its strip and halo, and a strip sees the events there
// in their order, so each score is the one-thread path's; the results are written back in input
// order. Strip widths are set once, from the first packet's columns, so that the strips get
// about as many events each.
//
// In chunks (process_in_chunks), a strip is a task that any thread may run, one chunk at a time
// and in order: each thread runs its own strip's next chunk where it can, else another's, and
// the calling thread runs the work beside as soon as a chunk is complete. So no thread waits for
// the others chunk by chunk, and the work beside is shared out whatever the strips' widths.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "corners/cpu_corner_detector.hpp"
#include "corners/harris_parameters.hpp"
#include "events/sensor_geometry.hpp"
#include "parallel/worker_pool.hpp"

namespace imd {

// The CPU corner stage on several threads, one vertical strip of the sensor each; the scores are
// the one-thread path's.
class StripThreadedDetector : public CornerDetector {
 public:
  // threads >= 1; a sensor narrower than that gets one strip per column.
  StripThreadedDetector(SensorGeometry geometry, const HarrisParameters& parameters, unsigned threads);
  void process(EventSpan events, std::vector<CornerEvent>& out) override;
  void process_in_chunks(EventSpan events, std::size_t chunk_events, std::span<CornerEvent> out,
                         const std::function<void(std::size_t)>& beside) override;

  unsigned threads() const override { return pool_.size(); }  // the strips' threads, the caller's included
  // The strips' first columns, and the width last; empty until the first events arrive.
  std::vector<int> boundaries() const;

 private:
  struct Strip {
    int x0 = 0, x1 = 0;        // its own columns: [x0, x1)
    int first = 0, end = 0;    // the columns its surface holds: [x0 - l, x1 + l) within the sensor
    std::unique_ptr<CpuCornerDetector> detector;
    // The packet's events in [first, end), shifted by -first, whether each is the strip's own,
    // and each own event's position in the packet. Reused from packet to packet.
    std::vector<Event> events;
    std::vector<std::uint8_t> own;
    std::vector<std::uint32_t> source;
    std::vector<std::int64_t> scores;
  };
  // A strip's chunks scored so far in process_in_chunks, and whether a thread is scoring one.
  // A line each: the threads poll them.
  struct alignas(64) StripProgress {
    std::atomic<std::size_t> chunks{0};
    std::atomic<bool> taken{false};
  };
  void cut_strips(EventSpan first_packet);
  void run_strip(Strip& s, EventSpan events, CornerEvent* out);
  // Events up to the first outside the sensor, after cutting the strips if not yet cut.
  EventSpan valid_prefix(EventSpan events);

  SensorGeometry geometry_;
  HarrisParameters parameters_;
  std::int64_t threshold_;
  std::vector<Strip> strips_;
  std::unique_ptr<StripProgress[]> progress_;  // one per strip
  WorkerPool pool_;
};

}  // namespace imd
