#include "pipeline/realtime_replay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "events/event.hpp"

namespace imd {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kLatencyBins = 1000000;  // 10 µs each: 10 s

// A sleep overshoots by the kernel's timer slack (50 µs by default), as long as a fast replay's
// whole period: the last stretch is spun.
void wait_until(Clock::time_point t) {
  constexpr auto kSpin = std::chrono::microseconds(200);
  if (Clock::now() + kSpin < t) std::this_thread::sleep_until(t - kSpin);
  while (Clock::now() < t) std::this_thread::yield();
}

}  // namespace

void ReplayOptions::validate() const {
  if (!(speed > 0 && speed <= 1e6)) throw std::invalid_argument("replay speed must be in (0, 1e6] times real time");
  if (packet_us < 1 || packet_us > 10000000) throw std::invalid_argument("replay packets must be 1 µs to 10 s apart");
}

LatencyHistogram::LatencyHistogram() : bins_(kLatencyBins + 1, 0) {}

void LatencyHistogram::add(double latency_s) {
  const double bin = std::max(0.0, latency_s) / kBinSeconds;
  ++bins_[bin >= static_cast<double>(kLatencyBins) ? kLatencyBins : static_cast<std::size_t>(bin)];
  ++count_;
  max_ = std::max(max_, latency_s);
}

double LatencyHistogram::quantile(double q) const {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen > rank) return static_cast<double>(b + 1) * kBinSeconds;
  }
  return static_cast<double>(kLatencyBins) * kBinSeconds;
}

RealtimeReplay::RealtimeReplay(const ReplayOptions& options) : options_(options) { options_.validate(); }

ReplaySummary RealtimeReplay::run(EventStream& events, IndependentMotionPipeline& pipeline,
                                  const std::function<void(const ReplayPacket&, const PipelineOutput&)>& sink) {
  ReplaySummary summary;
  EventBuffer block(1 << 16), packet;
  std::size_t in_block = 0, next = 0;
  bool ended = false;
  PipelineOutput out;
  Clock::time_point start;
  std::int64_t t0 = 0;
  bool started = false;
  double last_handover_s = 0;
  // Event time per packet, at least 1 µs.
  const auto window_us = std::max<std::int64_t>(1, std::llround(static_cast<double>(options_.packet_us) * options_.speed));
  // Seconds after the start, and the wall time, at which event time t has arrived.
  const auto arrival_s = [&](std::int64_t t) { return static_cast<double>(t - t0) * 1e-6 / options_.speed; };
  const auto arrival = [&](std::int64_t t) { return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(arrival_s(t))); };
  while (true) {
    // The next packet: the events of [window, window + packet_us) of event time.
    packet.clear();
    std::int64_t window_end = 0;
    while (true) {
      if (next == in_block && !ended) {
        in_block = events.read(block);
        next = 0;
        ended = in_block == 0;
      }
      if (next == in_block) break;
      const Event& e = block[next];
      if (!started) {
        started = true;
        t0 = e.t;
        start = Clock::now();
      }
      if (packet.empty()) window_end = t0 + ((e.t - t0) / window_us + 1) * window_us;
      if (e.t >= window_end) break;
      packet.push_back(e);
      ++next;
    }
    if (packet.empty()) break;
    // Handed over when its window has passed.
    const Clock::time_point handover = arrival(window_end);
    last_handover_s = std::chrono::duration<double>(handover - start).count();
    wait_until(handover);
    const Clock::time_point taken = Clock::now();
    out.clear();
    pipeline.process(packet, out, handover);
    const Clock::time_point done = Clock::now();
    ReplayPacket p;
    p.first_t = packet.front().t;
    p.last_t = packet.back().t;
    p.events = static_cast<std::uint32_t>(packet.size());
    p.shed_events = static_cast<std::uint32_t>(out.shed_events);
    p.shed_level = out.shed_level;
    ++summary.packets_at_level[static_cast<std::size_t>(p.shed_level)];
    p.waited_s = std::chrono::duration<double>(taken - handover).count();
    p.latency_s = std::chrono::duration<double>(done - arrival(p.first_t)).count();
    const double done_s = std::chrono::duration<double>(done - start).count();
    for (const Event& e : packet) summary.latency.add(done_s - arrival_s(e.t));
    summary.events += p.events;
    summary.shed_events += p.shed_events;
    ++summary.packets;
    summary.wall_s = done_s;
    sink(p, out);
  }
  if (summary.wall_s > 0) summary.achieved_rate = static_cast<double>(summary.events) / summary.wall_s;
  if (last_handover_s > 0) summary.input_rate = static_cast<double>(summary.events) / last_handover_s;
  return summary;
}

}  // namespace imd
