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
// Strips number a run's events in 32 bits.
constexpr std::size_t kMostPerRun = std::size_t{1} << 31;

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

void StripThreadedDetector::cut_strips(EventSpan first_packet) {
  const int w = static_cast<int>(geometry_.width), l = parameters_.radius;
  const auto n = static_cast<int>(pool_.size());
  // Column k + 1 of `cumulative`: the packet's events left of column k + 1. Too few events to
  // go by: every column counts as one event, so the strips are equally wide.
  std::vector<std::size_t> cumulative(static_cast<std::size_t>(w) + 1, 0);
  const bool by_events = first_packet.size() >= 64 * static_cast<std::size_t>(n);
  for (int x = 0; x < w; ++x) cumulative[static_cast<std::size_t>(x) + 1] = by_events ? 0 : 1;
  if (by_events)
    for (const Event& e : first_packet) ++cumulative[static_cast<std::size_t>(e.x) + 1];
  for (int x = 0; x < w; ++x) cumulative[static_cast<std::size_t>(x) + 1] += cumulative[static_cast<std::size_t>(x)];
  std::vector<int> cuts{0};
  for (int k = 1; k < n; ++k) {
    const std::size_t target = cumulative.back() * static_cast<std::size_t>(k) / static_cast<std::size_t>(n);
    int x = static_cast<int>(std::lower_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin());
    // At least one column per strip, leaving one for each strip still to come.
    x = std::clamp(x, cuts.back() + 1, w - (n - k));
    cuts.push_back(x);
  }
  cuts.push_back(w);
  strips_.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    Strip& s = strips_[static_cast<std::size_t>(k)];
    s.x0 = cuts[static_cast<std::size_t>(k)];
    s.x1 = cuts[static_cast<std::size_t>(k) + 1];
    s.first = std::max(0, s.x0 - l);
    s.end = std::min(w, s.x1 + l);
    s.detector = make_one_thread_cpu_detector({static_cast<std::uint32_t>(s.end - s.first), geometry_.height}, parameters_);
  }
}

void StripThreadedDetector::run_strip(Strip& s, EventSpan events, CornerEvent* out) {
  // Sized for the largest packet so far (plus one: the scan below writes one past its last
  // event), and written through pointers: push_back would store the vector's end per event.
  if (s.events.size() <= events.size()) {
    s.events.resize(events.size() + 1);
    s.own.resize(events.size() + 1);
    s.source.resize(events.size() + 1);
    s.scores.resize(events.size() + 1);
  }
  // Without branches on the column, which is as good as random between strips: every event is
  // written, and the write positions advance only past the ones kept.
  Event* shifted = s.events.data();
  std::uint8_t* own = s.own.data();
  std::uint32_t* source = s.source.data();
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
  }
  s.detector->score_subset(EventSpan(s.events.data(), static_cast<std::size_t>(shifted - s.events.data())), s.own.data(), s.scores.data());
  const std::size_t scored = static_cast<std::size_t>(source - s.source.data());
  for (std::size_t j = 0; j < scored; ++j) {
    // Field by field: a whole-record assignment is built on the stack and copied back with
    // overlapping moves, whose load waits on the store before it (measured: most of this loop).
    const std::uint32_t i = s.source[j];
    const std::int64_t score = s.scores[j];
    CornerEvent& c = out[i];
    c.event = events[i];
    c.score = score;
    c.corner = score > threshold_;
  }
}

EventSpan StripThreadedDetector::valid_prefix(EventSpan events) {
  // An event outside the sensor belongs to no strip: find the first one before any strip runs,
  // so that, as on one thread, the events before it are scored and then the call throws.
  const auto bad = std::find_if(events.begin(), events.end(), [&](const Event& e) { return !geometry_.contains(e.x, e.y); });
  const EventSpan valid = events.first(static_cast<std::size_t>(bad - events.begin()));
  if (!valid.empty() && strips_.empty()) {
    cut_strips(valid);
    progress_ = std::make_unique<StripProgress[]>(strips_.size());
  }
  return valid;
}

void StripThreadedDetector::process(EventSpan events, std::vector<CornerEvent>& out) {
  EventSpan valid = valid_prefix(events);
  const bool outside = valid.size() < events.size();
  const std::size_t first = out.size();
  out.resize(first + valid.size());
  CornerEvent* written = out.data() + first;
  while (!valid.empty()) {
    const EventSpan run = valid.first(std::min(valid.size(), kMostPerRun));
    if (run.size() < kThreadedPacketEvents) {
      for (Strip& s : strips_) run_strip(s, run, written);
    } else {
      pool_.run([&](unsigned k) { run_strip(strips_[k], run, written); });
    }
    written += run.size();
    valid = valid.subspan(run.size());
  }
  if (outside) throw std::invalid_argument("event outside the sensor");
}

void StripThreadedDetector::process_in_chunks(EventSpan events, std::size_t chunk_events, std::span<CornerEvent> out,
                                              const std::function<void(std::size_t)>& beside) {
  check_chunks(events, chunk_events, out);
  const EventSpan valid = valid_prefix(events);
  if (valid.size() < kThreadedPacketEvents || chunk_events > kMostPerRun || strips_.size() < 2) {
    CornerDetector::process_in_chunks(valid, chunk_events, out.first(valid.size()), beside);  // in turn, on this thread
  } else {
    const std::size_t chunks = (valid.size() + chunk_events - 1) / chunk_events, n = strips_.size();
    CornerEvent* written = out.data();
    for (std::size_t s = 0; s < n; ++s) {
      progress_[s].chunks.store(0, std::memory_order_relaxed);
      progress_[s].taken.store(false, std::memory_order_relaxed);  // a strip that threw last time kept it
    }
    std::atomic<bool> failed{false};
    // Strip s's next chunk, if it has one and no thread is scoring it: whether this thread ran it.
    // Taking the strip orders this thread's work on its surface after the last one's.
    const auto run_next = [&](std::size_t s) {
      StripProgress& p = progress_[s];
      if (p.chunks.load(std::memory_order_relaxed) >= chunks || p.taken.exchange(true, std::memory_order_acquire)) return false;
      const std::size_t c = p.chunks.load(std::memory_order_relaxed);
      if (c < chunks) {
        const std::size_t at = c * chunk_events;
        run_strip(strips_[s], valid.subspan(at, std::min(chunk_events, valid.size() - at)), written + at);
        p.chunks.store(c + 1, std::memory_order_release);
      }
      p.taken.store(false, std::memory_order_release);
      return c < chunks;
    };
    // Its own strip first: its surface is in this thread's cache.
    const auto run_any = [&](unsigned own) {
      for (std::size_t i = 0; i < n; ++i)
        if (run_next((own + i) % n)) return true;
      return false;
    };
    const auto complete = [&](std::size_t k) {  // chunks 0 .. k - 1, in every strip
      for (std::size_t s = 0; s < n; ++s)
        if (progress_[s].chunks.load(std::memory_order_acquire) < k) return false;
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
  if (valid.size() < events.size()) throw std::invalid_argument("event outside the sensor");
}

}  // namespace imd
