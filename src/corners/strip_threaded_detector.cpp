#include "corners/strip_threaded_detector.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "corners/cpu_detector.hpp"

namespace imd {

namespace {

// Below this many events a packet is run strip after strip on the calling thread: waking the
// workers would cost more than it saves. The result is the same either way.
constexpr std::size_t kThreadedPacketEvents = 4096;
// A long call runs in sub-runs, the strips weighed and perhaps re-cut between them, each in
// chunks that the threads take strip by strip without waiting for each other: long enough that
// a sub-run's start and end (where the threads do wait) cost little, short enough to follow the
// events across the sensor.
constexpr std::size_t kSubRunEvents = 262144;
constexpr std::size_t kSubRunChunkEvents = 32768;
// The threads take a chunk's events from a strip in tasks of about this many: a thread that the
// machine stops (another process's turn on a shared core) holds up at most one of them, and the
// other threads can take over the rest of the strip.
constexpr std::size_t kTaskEvents = 4096;
// Longer chunks run in turn on the calling thread (their tasks' bounds are reckoned in 64 bits).
constexpr std::size_t kMostChunkEvents = std::size_t{1} << 31;
// The strips count every 8th event of a run per column (enough to weigh them, at an eighth of
// the counting); they are weighed once they have counted this many own events, and re-cut when
// the busiest has more than a tenth above the mean.
constexpr std::size_t kCountedEvery = 8;
constexpr std::size_t kWeighedCounts = 32768 / kCountedEvery;
constexpr std::size_t kImbalanceTenths = 11;
// A strip renumbers its surface into the stream's numbers when it has kept this many events'
// numbers, so that the list stays short.
constexpr std::size_t kMostKeptNumbers = std::size_t{1} << 20;

}  // namespace

StripThreadedDetector::StripThreadedDetector(SensorGeometry geometry, const HarrisParameters& parameters, unsigned threads)
    : geometry_(geometry), parameters_(parameters), threshold_(HarrisTables::from(parameters).threshold),
      pool_(std::max(1u, std::min(threads, geometry.valid() ? geometry.width : 1u))) {
  if (!geometry.valid()) throw std::invalid_argument("impossible sensor size " + geometry.to_string());
  if (threads < 1) throw std::invalid_argument("the corner stage needs at least one thread");
  parameters.validate();
}

std::vector<int> StripThreadedDetector::boundaries() const {
  std::vector<int> b;
  for (const Strip& s : strips_) b.push_back(s.x0);
  if (!strips_.empty()) b.push_back(strips_.back().x1);
  return b;
}

std::vector<int> StripThreadedDetector::cuts_for(const std::vector<std::size_t>& column_events) const {
  const int w = static_cast<int>(geometry_.width);
  const auto n = static_cast<int>(pool_.size());
  // Column k + 1 of `cumulative`: the events left of column k + 1. Too few events to go by:
  // every column counts as one event, so the strips are equally wide.
  std::size_t total = 0;
  for (const std::size_t c : column_events) total += c;
  const bool by_events = total >= 64 * static_cast<std::size_t>(n);
  std::vector<std::size_t> cumulative(static_cast<std::size_t>(w) + 1, 0);
  for (int x = 0; x < w; ++x)
    cumulative[static_cast<std::size_t>(x) + 1] = cumulative[static_cast<std::size_t>(x)] + (by_events ? column_events[static_cast<std::size_t>(x)] : 1);
  std::vector<int> cuts{0};
  for (int k = 1; k < n; ++k) {
    const std::size_t target = cumulative.back() * static_cast<std::size_t>(k) / static_cast<std::size_t>(n);
    int x = static_cast<int>(std::lower_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin());
    // At least one column per strip, leaving one for each strip still to come.
    x = std::clamp(x, cuts.back() + 1, w - (n - k));
    cuts.push_back(x);
  }
  cuts.push_back(w);
  return cuts;
}

void StripThreadedDetector::export_in_stream_numbers(const Strip& s, int first, int end, std::uint64_t* numbers) const {
  s.detector->export_columns(first, end, numbers);
  const std::size_t count = static_cast<std::size_t>(end - first) * geometry_.height * (parameters_.split_polarity ? 2 : 1);
  for (std::size_t i = 0; i < count; ++i)
    if (numbers[i] > s.numbered_to) numbers[i] = s.kept_numbers[numbers[i] - s.numbered_to - 1];
}

void StripThreadedDetector::cut(const std::vector<int>& cuts) {
  const int w = static_cast<int>(geometry_.width), h = static_cast<int>(geometry_.height), l = parameters_.radius;
  const int planes = parameters_.split_polarity ? 2 : 1;
  const auto rows = static_cast<std::size_t>(h) * static_cast<std::size_t>(planes);
  const bool handing_over = !strips_.empty();
  if (handing_over) {
    // Every column from the strip that owns it, in the stream's numbering; the strips at once.
    handover_.resize(static_cast<std::size_t>(w) * rows);
    pool_.run([&](unsigned k) {
      const Strip& s = strips_[k];
      const auto width = static_cast<std::size_t>(s.x1 - s.x0);
      std::vector<std::uint64_t> columns(width * rows);
      export_in_stream_numbers(s, s.x0 - s.first, s.x1 - s.first, columns.data());
      for (std::size_t r = 0; r < rows; ++r)
        std::copy_n(columns.begin() + static_cast<std::ptrdiff_t>(r * width), width, handover_.begin() + static_cast<std::ptrdiff_t>(r * w + s.x0));
    });
    ++recuts_;
  } else {
    strips_.resize(static_cast<std::size_t>(pool_.size()));
  }
  // The detectors made here (choosing a path reads the CPU's features, which is not for
  // several threads at once), their surfaces filled on the strips' threads.
  for (std::size_t k = 0; k < strips_.size(); ++k) {
    Strip& s = strips_[k];
    s.x0 = cuts[k];
    s.x1 = cuts[k + 1];
    s.first = std::max(0, s.x0 - l);
    s.end = std::min(w, s.x1 + l);
    s.detector = make_one_thread_cpu_detector({static_cast<std::uint32_t>(s.end - s.first), geometry_.height}, parameters_);
  }
  pool_.run([&](unsigned k) {
    Strip& s = strips_[k];
    const auto width = static_cast<std::size_t>(s.end - s.first);
    // A fresh detector numbers from 1, as the stream does from its first event.
    s.numbered_to = 0;
    if (handing_over) {
      std::vector<std::uint64_t> columns(width * rows);
      for (std::size_t r = 0; r < rows; ++r)
        std::copy_n(handover_.begin() + static_cast<std::ptrdiff_t>(r * w + s.first), width, columns.begin() + static_cast<std::ptrdiff_t>(r * width));
      s.detector->import_surface(columns.data(), applied_);
      s.numbered_to = applied_;
    }
    s.kept = 0;
    s.column_events.assign(width + 1, 0);
  });
}

void StripThreadedDetector::cut_first(EventSpan events) {
  if (!strips_.empty() || events.empty()) return;
  std::vector<std::size_t> column_events(geometry_.width, 0);
  for (const Event& e : events) ++column_events[e.x];
  cut(cuts_for(column_events));
  progress_ = std::make_unique<StripProgress[]>(strips_.size());
}

void StripThreadedDetector::balance() {
  if (strips_.size() < 2) return;
  std::size_t total = 0, most = 0;
  for (const Strip& s : strips_) {
    std::size_t own = 0;
    for (int x = s.x0; x < s.x1; ++x) own += s.column_events[static_cast<std::size_t>(x - s.first)];
    total += own;
    most = std::max(most, own);
  }
  if (total < kWeighedCounts) return;
  std::vector<std::size_t> column_events(geometry_.width, 0);
  for (Strip& s : strips_) {
    for (int x = s.x0; x < s.x1; ++x) column_events[static_cast<std::size_t>(x)] = s.column_events[static_cast<std::size_t>(x - s.first)];
    std::fill(s.column_events.begin(), s.column_events.end(), 0u);
  }
  if (most * strips_.size() * 10 <= total * kImbalanceTenths) return;
  const std::vector<int> cuts = cuts_for(column_events);
  if (cuts != boundaries()) cut(cuts);
}

void StripThreadedDetector::score_run(Strip& s, Run& r, EventSpan events, std::uint64_t applied) {
  if (s.kept > 0 && s.kept + events.size() > kMostKeptNumbers) {
    // The surface in the stream's numbers, as if just handed over.
    std::vector<std::uint64_t> numbers(static_cast<std::size_t>(s.end - s.first) * geometry_.height * (parameters_.split_polarity ? 2 : 1));
    export_in_stream_numbers(s, 0, s.end - s.first, numbers.data());
    s.detector->import_surface(numbers.data(), applied);
    s.numbered_to = applied;
    s.kept = 0;
  }
  // Sized for the largest run so far (plus one: the scan below writes one past its last event),
  // and written through pointers: push_back would store the vector's end per event.
  if (s.kept_numbers.size() <= s.kept + events.size()) s.kept_numbers.resize(s.kept + events.size() + 1);
  if (r.events.size() <= events.size()) {
    r.events.resize(events.size() + 1);
    r.own.resize(events.size() + 1);
    r.source.resize(events.size() + 1);
    r.scores.resize(events.size() + 1);
  }
  // Without branches on the column, which is as good as random between strips: every event is
  // written, and the write positions advance only past the ones kept.
  Event* shifted = r.events.data();
  std::uint8_t* own = r.own.data();
  std::uint32_t* source = r.source.data();
  std::uint64_t* number = s.kept_numbers.data() + s.kept;
  std::uint32_t* column_events = s.column_events.data();
  const auto first = static_cast<unsigned>(s.first), width = static_cast<unsigned>(s.end - s.first);
  const auto own_first = static_cast<unsigned>(s.x0 - s.first), own_width = static_cast<unsigned>(s.x1 - s.x0);
  for (std::size_t i = 0; i < events.size(); ++i) {
    const unsigned x = events[i].x - first;  // wraps for columns left of the surface
    const bool kept = x < width, mine = x - own_first < own_width;
    *shifted = events[i];
    shifted->x = static_cast<std::uint16_t>(x);
    shifted += kept;
    *own = mine;
    own += kept;
    *source = static_cast<std::uint32_t>(i);
    source += mine;
    *number = applied + i + 1;
    number += kept;
  }
  for (std::size_t i = 0; i < events.size(); i += kCountedEvery) ++column_events[std::min(events[i].x - first, width)];
  s.kept = static_cast<std::size_t>(number - s.kept_numbers.data());
  s.detector->score_subset(EventSpan(r.events.data(), static_cast<std::size_t>(shifted - r.events.data())), r.own.data(), r.scores.data());
  r.scored = static_cast<std::size_t>(source - r.source.data());
}

void StripThreadedDetector::write_back(const Run& r, EventSpan events, CornerEvent* out) const {
  for (std::size_t j = 0; j < r.scored; ++j) {
    // Field by field: a whole-record assignment is built on the stack and copied back with
    // overlapping moves, whose load waits on the store before it (measured: most of this loop).
    const std::uint32_t i = r.source[j];
    const std::int64_t score = r.scores[j];
    CornerEvent& c = out[i];
    c.event = events[i];
    c.score = score;
    c.corner = score > threshold_;
  }
}

EventSpan StripThreadedDetector::valid_prefix(EventSpan events) const {
  // An event outside the sensor belongs to no strip: find the first one before any strip runs,
  // so that, as on one thread, the events before it are scored and then the call throws.
  const auto bad = std::find_if(events.begin(), events.end(), [&](const Event& e) { return !geometry_.contains(e.x, e.y); });
  return events.first(static_cast<std::size_t>(bad - events.begin()));
}

void StripThreadedDetector::run_in_turn(EventSpan valid, CornerEvent* out) {
  if (valid.empty()) return;
  balance();
  for (Strip& s : strips_) {
    score_run(s, s.run, valid, applied_);
    write_back(s.run, valid, out);
  }
  applied_ += valid.size();
}

void StripThreadedDetector::process(EventSpan events, std::vector<CornerEvent>& out) {
  const std::size_t first = out.size();
  std::size_t done = 0;  // the events before the first outside the sensor
  if (events.size() < kThreadedPacketEvents || pool_.size() < 2) {
    const EventSpan valid = valid_prefix(events);
    cut_first(valid);
    out.resize(first + valid.size());
    run_in_turn(valid, out.data() + first);
    done = valid.size();
  } else {
    // In sub-runs. While the strips score one, the calling thread checks the next one's events
    // and grows the output for them (a first touch of fresh memory would otherwise run alone).
    const auto sub_run = [&](std::size_t from) { return valid_prefix(events.subspan(from, std::min(kSubRunEvents, events.size() - from))); };
    EventSpan run = sub_run(0);
    cut_first(run);
    out.reserve(first + events.size());
    out.resize(first + run.size());
    while (!run.empty()) {
      const bool whole = run.size() == std::min(kSubRunEvents, events.size() - done);  // no event outside the sensor
      CornerEvent* written = out.data() + first + done;
      EventSpan next;
      const auto check_next = [&] {
        if (!whole || done + run.size() == events.size()) return;
        next = sub_run(done + run.size());
        out.resize(out.size() + next.size());
      };
      if (run.size() < kThreadedPacketEvents) {
        check_next();
        run_in_turn(run, written);
      } else {
        balance();
        run_in_chunks(run, kSubRunChunkEvents, written, [&](std::size_t chunk) {
          if (chunk == 0) check_next();
        });
      }
      done += run.size();
      run = next;
    }
  }
  if (done < events.size()) throw std::invalid_argument("event outside the sensor");
}

void StripThreadedDetector::process_in_chunks(EventSpan events, std::size_t chunk_events, std::span<CornerEvent> out,
                                              const std::function<void(std::size_t)>& beside) {
  check_chunks(events, chunk_events, out);
  const EventSpan valid = valid_prefix(events);
  cut_first(valid);
  if (valid.size() < kThreadedPacketEvents || chunk_events > kMostChunkEvents || strips_.size() < 2) {
    CornerDetector::process_in_chunks(valid, chunk_events, out.first(valid.size()), beside);  // in turn, on this thread
  } else {
    balance();
    run_in_chunks(valid, chunk_events, out.data(), beside);
  }
  if (valid.size() < events.size()) throw std::invalid_argument("event outside the sensor");
}

void StripThreadedDetector::run_in_chunks(EventSpan valid, std::size_t chunk_events, CornerEvent* written,
                                          const std::function<void(std::size_t)>& beside) {
  const std::size_t chunks = (valid.size() + chunk_events - 1) / chunk_events, n = strips_.size();
  // Each chunk in `parts` tasks, task t being part t % parts of chunk t / parts (the last chunk's
  // may be empty).
  const std::size_t parts = (chunk_events + kTaskEvents - 1) / kTaskEvents, tasks = chunks * parts;
  const auto task = [&](std::size_t t) {
    const std::size_t chunk = t / parts * chunk_events, part = t % parts;
    const std::size_t from = std::min(valid.size(), chunk + chunk_events * part / parts);
    return valid.subspan(from, std::min(valid.size(), chunk + chunk_events * (part + 1) / parts) - from);
  };
  const std::uint64_t applied = applied_;
  applied_ += valid.size();  // every chunk is scored, whatever beside does
  for (std::size_t s = 0; s < n; ++s) {
    progress_[s].tasks.store(0, std::memory_order_relaxed);
    progress_[s].taken.store(false, std::memory_order_relaxed);  // a strip that threw last time kept it
  }
  std::atomic<bool> failed{false};
  // Strip s's next task, if it has one and no thread is scoring it: whether this thread ran it.
  // Taking the strip orders this thread's work on its surface after the last one's.
  const auto run_next = [&](std::size_t s) {
    StripProgress& p = progress_[s];
    if (p.tasks.load(std::memory_order_relaxed) >= tasks || p.taken.exchange(true, std::memory_order_acquire)) return false;
    const std::size_t t = p.tasks.load(std::memory_order_relaxed);
    if (t < tasks) {
      const EventSpan events = task(t);
      const std::size_t at = static_cast<std::size_t>(events.data() - valid.data());
      Strip& strip = strips_[s];
      if (!events.empty()) {
        score_run(strip, strip.run, events, applied + at);
        write_back(strip.run, events, written + at);
      }
      p.tasks.store(t + 1, std::memory_order_release);
    }
    p.taken.store(false, std::memory_order_release);
    return t < tasks;
  };
  // The strip furthest behind that no thread is scoring, its own on a tie (its surface is in
  // this thread's cache): the work beside waits for the slowest strip.
  const auto run_any = [&](unsigned own) {
    for (;;) {
      std::size_t behind = n, behind_tasks = tasks;
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t s = (own + i) % n;
        const std::size_t t = progress_[s].tasks.load(std::memory_order_relaxed);
        if (t < behind_tasks && !progress_[s].taken.load(std::memory_order_relaxed)) {
          behind = s;
          behind_tasks = t;
        }
      }
      if (behind == n) return false;
      if (run_next(behind)) return true;  // else another thread took it meanwhile: look again
    }
  };
  const auto complete = [&](std::size_t k) {  // chunks 0 .. k - 1, in every strip
    for (std::size_t s = 0; s < n; ++s)
      if (progress_[s].tasks.load(std::memory_order_acquire) < k * parts) return false;
    return true;
  };
  // Scores strips' chunks until chunks 0 .. k - 1 are in every strip; false if a thread failed.
  const auto score_until = [&](std::size_t k, unsigned own) {
    while (!complete(k)) {
      if (failed.load(std::memory_order_relaxed)) return false;
      if (!run_any(own)) std::this_thread::yield();  // every strip left is being scored: the wait is short
    }
    return true;
  };
  pool_.run([&](unsigned worker) {
    try {
      if (worker != 0) {  // no work beside: every chunk
        score_until(chunks, worker);
        return;
      }
      for (std::size_t k = 0; k <= chunks && score_until(k, 0); ++k) {
        try {
          beside(k);
        } catch (...) {
          // The packet's corners are still all found, so that the strips' surfaces stay the
          // one-thread path's; then the work's exception goes on.
          score_until(chunks, 0);
          throw;
        }
      }
    } catch (...) {
      failed.store(true, std::memory_order_relaxed);
      throw;
    }
  });
}

}  // namespace imd
