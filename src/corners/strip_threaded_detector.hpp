#pragma once
// The corner stage on several cores, exactly: the sensor is cut into vertical strips, one per
// worker. Each strip keeps the surface of its columns plus an l-pixel halo on either side,
// applies every event that falls there in time order, and scores only the events of its own
// columns. An event's window never leaves its strip and halo, and a strip sees the events there
// in their order, so each score is the one-thread path's; the results are written back in input
// order.
//
// The strips follow the events: each strip counts a sample of its events column by column, and
// once its own fall unevenly on the strips the sensor is cut anew by those counts. A new strip
// starts from the columns the old ones held, renumbered into the stream's order: a strip numbers
// the events it applies 1, 2, 3 ... and keeps which event of the stream each number was, so every
// pixel's last event is known in the stream's numbering, and a strip's surface is then exactly
// what it would be had it held its columns from the start.
//
// In chunks (process_in_chunks), a strip's events are tasks of a few thousand events that any
// thread may run, one at a time and in order: a thread runs the next task of the strip that is
// furthest behind, and the calling thread runs the work beside as soon as a chunk is complete. So
// no thread waits for the others chunk by chunk, the work beside waits as little as it can, and
// is shared out whatever the strips' widths. The strips are re-cut between calls. A long
// process() call runs the same way in sub-runs, re-cut between them, the calling thread growing
// the output for the next sub-run meanwhile.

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
  // How many times the sensor has been cut anew after the first cut.
  std::size_t recuts() const { return recuts_; }

 private:
  // A strip's run of events (a packet or a chunk): the events in its columns and halo, shifted
  // by -first, whether each is the strip's own, each own event's position in the run, and the
  // own events' scores. Reused.
  struct Run {
    std::vector<Event> events;
    std::vector<std::uint8_t> own;
    std::vector<std::uint32_t> source;
    std::vector<std::int64_t> scores;
    std::size_t scored = 0;  // own events in the last run
  };
  struct Strip {
    int x0 = 0, x1 = 0;      // its own columns: [x0, x1)
    int first = 0, end = 0;  // the columns its surface holds: [x0 - l, x1 + l) within the sensor
    std::unique_ptr<CpuCornerDetector> detector;
    // The detector's numbers up to numbered_to are the stream's (event k of the stream is number
    // k, from 1); number numbered_to + 1 + j is the strip's j-th event since, stream event
    // kept_numbers[j].
    std::uint64_t numbered_to = 0;
    std::vector<std::uint64_t> kept_numbers;
    std::size_t kept = 0;
    // Events per column of [first, end) since the strips were last weighed, every 8th of a run
    // counted (the last: those outside, not counted).
    std::vector<std::uint32_t> column_events;
    Run run;
  };
  // A strip's tasks (parts of chunks) scored so far in process_in_chunks, and whether a thread
  // is scoring one. A line each: the threads poll them.
  struct alignas(64) StripProgress {
    std::atomic<std::size_t> tasks{0};
    std::atomic<bool> taken{false};
  };
  // Strip boundaries (n + 1 of them) that share out these events per column about evenly.
  std::vector<int> cuts_for(const std::vector<std::size_t>& column_events) const;
  // The strips as `cuts` says, each surface made from the columns the strips before held (all
  // of them at stream event applied_), or empty ones for the first cut.
  void cut(const std::vector<int>& cuts);
  // The first cut, by these events' columns, if not cut yet.
  void cut_first(EventSpan events);
  // Re-cuts the strips by their counts if the own events counted since the last weighing fell
  // on them unevenly (and were enough to tell). The strips must all be at stream event applied_.
  void balance();
  // Strip s's surface, in the stream's numbering, into `numbers` (its columns [first, end)).
  void export_in_stream_numbers(const Strip& s, int first, int end, std::uint64_t* numbers) const;
  // Filters and scores a run of events into r: the stream numbers them after `applied`. Strips
  // run this in parallel, each on its own.
  void score_run(Strip& s, Run& r, EventSpan events, std::uint64_t applied);
  // Writes run r's scores back to out (indexed as the run's events).
  void write_back(const Run& r, EventSpan events, CornerEvent* out) const;
  // The valid events strip after strip on the calling thread, into out[i] for event i.
  void run_in_turn(EventSpan valid, CornerEvent* out);
  // process_in_chunks on the strips' threads, into out[i] for event i (at least
  // kThreadedPacketEvents valid events, two strips or more).
  void run_in_chunks(EventSpan valid, std::size_t chunk_events, CornerEvent* out, const std::function<void(std::size_t)>& beside);
  // Events up to the first outside the sensor.
  EventSpan valid_prefix(EventSpan events) const;

  SensorGeometry geometry_;
  HarrisParameters parameters_;
  std::int64_t threshold_;
  std::vector<Strip> strips_;
  std::uint64_t applied_ = 0;  // stream events applied to the strips
  std::size_t recuts_ = 0;
  std::vector<std::uint64_t> handover_;  // the whole surface in the stream's numbering, while cutting
  std::unique_ptr<StripProgress[]> progress_;  // one per strip
  WorkerPool pool_;
};

}  // namespace imd
