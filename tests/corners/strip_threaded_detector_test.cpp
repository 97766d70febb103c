// The corner stage in strips on several threads against the one-thread path: the same corner
// event for every input event, for any number of threads and any packet size.

#include "corners/strip_threaded_detector.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <thread>
#include <utility>

#include <gtest/gtest.h>

#include "corners/cpu_avx512_detector.hpp"
#include "corners/cpu_detector.hpp"
#include "corners/cpu_fast_detector.hpp"
#include "io/event_files.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

std::vector<CornerEvent> one_thread(SensorGeometry g, const HarrisParameters& p, EventSpan events) {
  std::vector<CornerEvent> out;
  make_one_thread_cpu_detector(g, p)->process(events, out);
  return out;
}

std::vector<CornerEvent> in_strips(SensorGeometry g, const HarrisParameters& p, EventSpan events, unsigned threads, std::size_t packet) {
  StripThreadedDetector d(g, p, threads);
  EXPECT_EQ(d.threads(), std::min<unsigned>(threads, g.width));
  std::vector<CornerEvent> out;
  for (std::size_t i = 0; i < events.size(); i += packet) d.process(events.subspan(i, std::min(packet, events.size() - i)), out);
  return out;
}

void expect_identical(const std::vector<CornerEvent>& got, const std::vector<CornerEvent>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  std::size_t differ = 0, first = got.size();
  for (std::size_t i = 0; i < got.size(); ++i)
    if (!(got[i] == want[i]) && differ++ == 0) first = i;
  EXPECT_EQ(differ, 0u) << what << ": first difference at event " << first;
}

// Runs d in chunks over events in packets, checking at each beside(k) that it is the next call,
// on the caller's thread, with chunks 0 .. k - 1 of the packet in `out` and equal to `want`.
// `out` is written over where it holds the packet before.
std::vector<CornerEvent> in_chunks(CornerDetector& d, const EventBuffer& events, std::size_t packet, std::size_t chunk,
                                   const std::vector<CornerEvent>& want, const std::string& what) {
  std::vector<CornerEvent> out(events.size()), room;
  const std::thread::id caller = std::this_thread::get_id();
  for (std::size_t i = 0; i <= events.size(); i += packet) {
    const EventSpan p = EventSpan(events).subspan(i, std::min(packet, events.size() - i));
    const std::size_t chunks = (p.size() + chunk - 1) / chunk;
    if (room.size() < p.size()) room.resize(p.size());
    const std::span<CornerEvent> r(room.data(), p.size());
    std::size_t next = 0;
    bool in_order = true, on_caller = true, corners_in = true;
    d.process_in_chunks(p, chunk, r, [&](std::size_t k) {
      in_order = in_order && k == next++;
      on_caller = on_caller && std::this_thread::get_id() == caller;
      const std::size_t ready = std::min(k * chunk, p.size());
      corners_in = corners_in && std::equal(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(ready), want.begin() + static_cast<std::ptrdiff_t>(i));
    });
    std::copy(r.begin(), r.end(), out.begin() + static_cast<std::ptrdiff_t>(i));
    EXPECT_EQ(next, chunks + 1) << what << ", packet at " << i;
    EXPECT_TRUE(in_order && on_caller && corners_in) << what << ", packet at " << i << ": in order " << in_order << ", on the caller "
                                                     << on_caller << ", chunks before k scored " << corners_in;
    if (p.empty()) break;
  }
  return out;
}

void expect_every_split_identical(SensorGeometry g, const HarrisParameters& p, const EventBuffer& events, const std::string& what,
                                  std::initializer_list<std::size_t> packets) {
  const auto want = one_thread(g, p, events);
  for (const unsigned threads : {1u, 2u, 3u, 5u, 8u}) {
    for (const std::size_t packet : packets)
      expect_identical(in_strips(g, p, events, threads, packet), want,
                       what + ", " + std::to_string(threads) + " threads, packets of " + std::to_string(packet));
    // And the whole input in chunks, the threads taking the strips' chunks.
    StripThreadedDetector d(g, p, threads);
    const std::string in = what + ", " + std::to_string(threads) + " threads, in chunks of 4096";
    expect_identical(in_chunks(d, events, events.size(), 4096, want, in), want, in);
  }
}

TEST(StripThreadedDetector, IdenticalToOneThreadOnSimulatedEventsForAnyThreadsAndPacketSize) {
  const EventBuffer events = test::simulated_events("test-hand-130", 0.1);
  ASSERT_GT(events.size(), 20000u);
  const EventBuffer head(events.begin(), events.begin() + 6000);
  const SensorGeometry g{304, 240};
  std::size_t corners = 0;
  for (const CornerEvent& c : one_thread(g, {}, events)) corners += c.corner;
  EXPECT_GT(corners, events.size() / 100) << "the comparison covers corner decisions too";
  expect_every_split_identical(g, {}, events, "simulated", {1000, events.size()});
  expect_every_split_identical(g, {}, head, "simulated head", {1});
}

TEST(StripThreadedDetector, IdenticalToOneThreadOnRealUzhEvents) {
  IMD_REQUIRE_DATA();
  auto reader = open_event_reader(test::data_file("uzh_event_camera_dataset/shapes_rotation/events.txt"));
  const SensorGeometry g = reader->info().geometry;
  EventBuffer events = test::read_all(*reader);
  events.resize(std::min<std::size_t>(events.size(), 200000));
  ASSERT_GE(events.size(), 30000u);
  expect_every_split_identical(g, {}, events, "uzh shapes_rotation", {1000, events.size()});
  const EventBuffer head(events.begin(), events.begin() + 6000);
  expect_every_split_identical(g, {}, head, "uzh head", {1});
}

// Both one-thread paths under the strips, each window size up to the halo's widest, both
// polarity modes; and a sensor narrower than the thread count, whose strips are one column.
TEST(StripThreadedDetector, IdenticalForOtherParametersAndNarrowSensors) {
  const SensorGeometry g{64, 48};
  const EventBuffer events = test::synthetic_events(30000, g, 5);
  for (const HarrisParameters& p : {HarrisParameters::paper(), HarrisParameters{.radius = 3, .window_events = 25, .sobel_size = 3},
                                    HarrisParameters{.radius = 7, .window_events = 60}, HarrisParameters{.split_polarity = true}}) {
    const std::string what = "l " + std::to_string(p.radius) + " q " + std::to_string(p.window_events) + " " + cpu_path(p);
    expect_every_split_identical(g, p, events, what, {1000, events.size()});
  }
  const SensorGeometry narrow{5, 40};
  const EventBuffer few = test::synthetic_events(5000, narrow, 9);
  const auto want = one_thread(narrow, {}, few);
  expect_identical(in_strips(narrow, {}, few, 8, few.size()), want, "5 columns, 8 threads asked");
}

TEST(StripThreadedDetector, InChunksRunsBesideInOrderOnTheCallingThreadOnceTheChunksBeforeAreScored) {
  // Packets large enough for the workers (65536, four chunks of 16384; 40000 in chunks of 1000)
  // and too small for them (1000), then an empty one: beside(k) is called for k = 0 .. chunks in
  // order, on the caller's thread, each with the chunks before it scored as on one thread.
  const EventBuffer events = test::simulated_events("test-hand-130", 0.2);
  ASSERT_GT(events.size(), 65536u);
  const SensorGeometry g{304, 240};
  const HarrisParameters p;
  const auto want = one_thread(g, p, events);
  for (const unsigned threads : {2u, 3u})
    for (const auto& [packet, chunk] : {std::pair<std::size_t, std::size_t>{65536, 16384}, {40000, 1000}, {1000, 300}}) {
      StripThreadedDetector d(g, p, threads);
      const std::string what = std::to_string(threads) + " threads, packets of " + std::to_string(packet) + " in chunks of " + std::to_string(chunk);
      expect_identical(in_chunks(d, events, packet, chunk, want, what), want, what);
    }
  // One thread runs beside and the chunks in turn.
  auto one = make_one_thread_cpu_detector(g, p);
  expect_identical(in_chunks(*one, events, 40000, 16384, want, "one thread"), want, "one thread");
  std::vector<CornerEvent> out(events.size());
  EXPECT_THROW(one->process_in_chunks(events, 0, out, [](std::size_t) {}), std::invalid_argument);
  StripThreadedDetector d(g, p, 2);
  EXPECT_THROW(d.process_in_chunks(events, 0, out, [](std::size_t) {}), std::invalid_argument);
  out.pop_back();
  EXPECT_THROW(d.process_in_chunks(events, 16384, out, [](std::size_t) {}), std::invalid_argument) << "room for one event less";
}

TEST(StripThreadedDetector, InChunksAnEventOutsideTheSensorOrAFailureBesideEndsTheCallAsOneThreadWould) {
  const SensorGeometry g{64, 48};
  EventBuffer events = test::synthetic_events(30000, g, 3);
  const auto want = one_thread(g, {}, EventSpan(events).first(21000));
  events[21000].x = 64;
  {
    // The chunks before the bad event, and the events of its chunk before it, are scored.
    StripThreadedDetector d(g, {}, 3);
    std::vector<CornerEvent> got(events.size());
    std::size_t calls = 0;
    EXPECT_THROW(d.process_in_chunks(events, 4096, got, [&](std::size_t) { ++calls; }), std::invalid_argument);
    EXPECT_EQ(calls, 7u) << "21000 events: chunks 0 .. 5, and beside(6) after them";
    got.resize(21000);
    expect_identical(got, want, "prefix before the bad event");
    // One thread: the chunks before the bad event's, and its events before it.
    auto one = make_one_thread_cpu_detector(g, {});
    std::vector<CornerEvent> one_got(events.size());
    EXPECT_THROW(one->process_in_chunks(events, 4096, one_got, [](std::size_t) {}), std::invalid_argument);
    one_got.resize(21000);
    expect_identical(one_got, want, "one thread, prefix before the bad event");
  }
  // Work beside that throws ends the call with its exception, once the packet's corners are all
  // found: the detector goes on as one thread would, on 2 threads and on one.
  const auto all = one_thread(g, {}, EventSpan(events).first(20000));
  auto one = make_one_thread_cpu_detector(g, {});
  StripThreadedDetector two(g, {}, 2);
  for (CornerDetector* d : {static_cast<CornerDetector*>(&two), static_cast<CornerDetector*>(one.get())}) {
    std::vector<CornerEvent> got(12000);
    std::size_t calls = 0;
    EXPECT_THROW(d->process_in_chunks(EventSpan(events).first(12000), 2048, got,
                                      [&](std::size_t k) {
                                        ++calls;
                                        if (k == 3) throw std::runtime_error("beside failed");
                                      }),
                 std::runtime_error);
    EXPECT_EQ(calls, 4u) << "no call after the one that threw";
    d->process(EventSpan(events).subspan(12000, 8000), got);
    expect_identical(got, all, std::to_string(d->threads()) + " threads, after beside threw");
  }
}

TEST(StripThreadedDetector, StripsAreBalancedByTheFirstPacketsColumns) {
  const SensorGeometry g{100, 10};
  // Three quarters of the events in columns 0..9, the rest spread over 10..99.
  EventBuffer events;
  for (int i = 0; i < 8000; ++i)
    events.push_back(make_event(i, static_cast<std::uint16_t>(i % 4 != 3 ? i % 10 : 10 + i % 90), static_cast<std::uint16_t>(i % 10), 1));
  StripThreadedDetector d(g, {}, 2);
  std::vector<CornerEvent> out;
  d.process(events, out);
  const std::vector<int> b = d.boundaries();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b.front(), 0);
  EXPECT_EQ(b.back(), 100);
  EXPECT_GT(b[1], 3);
  EXPECT_LT(b[1], 10) << "half the events lie left of the cut";
  expect_identical(out, one_thread(g, {}, events), "balanced strips");
}

// Events in a band 24 columns wide that sweeps across the sensor and back, so that strips cut
// by the first events' columns end up with all the events of later ones.
EventBuffer sweeping_band(std::size_t n, SensorGeometry g, std::uint32_t seed) {
  std::mt19937 rng(seed);
  EventBuffer events;
  events.reserve(n);
  const std::size_t span = g.width - 24;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t phase = i * 2 * span / n;  // 0 .. 2 span: there and back
    const std::size_t left = phase < span ? phase : 2 * span - phase;
    events.push_back(make_event(static_cast<std::int64_t>(i / 4), static_cast<std::uint16_t>(left + rng() % 24),
                                static_cast<std::uint16_t>(rng() % g.height), static_cast<std::uint8_t>(rng() & 1)));
  }
  return events;
}

// The strips follow the events: re-cut between packets, within one long call and between calls
// in chunks, each strip's surface handed over from the strips before, every score the
// one-thread path's. Both one-thread paths, both polarity modes.
TEST(StripThreadedDetector, StripsRecutAsTheEventsMoveGiveTheOneThreadScores) {
  const SensorGeometry g{160, 40};
  // Long enough for one call of several sub-runs (262,144 events each).
  const EventBuffer events = sweeping_band(1100000, g, 11);
  for (const HarrisParameters& p : {HarrisParameters{}, HarrisParameters{.split_polarity = true}, HarrisParameters{.radius = 3, .window_events = 25, .sobel_size = 3}}) {
    const auto want = one_thread(g, p, events);
    for (const unsigned threads : {2u, 3u}) {
      const std::string what = std::to_string(threads) + " threads, " + cpu_path(p) + (p.split_polarity ? ", split polarity" : "");
      for (const std::size_t packet : {std::size_t{1000}, std::size_t{8192}, events.size()}) {
        StripThreadedDetector d(g, p, threads);
        std::vector<CornerEvent> got;
        for (std::size_t i = 0; i < events.size(); i += packet) d.process(EventSpan(events).subspan(i, std::min(packet, events.size() - i)), got);
        EXPECT_GE(d.recuts(), 2u) << what << ", packets of " << packet << ": the band crosses the strips";
        expect_identical(got, want, what + ", packets of " + std::to_string(packet));
      }
      StripThreadedDetector d(g, p, threads);
      expect_identical(in_chunks(d, events, 65536, 16384, want, what + " in chunks"), want, what + " in chunks");
      EXPECT_GE(d.recuts(), 2u) << what << " in chunks";
    }
  }
}

// A strip keeps, for each event it applied since its surface was last in the stream's numbers,
// which event of the stream it was; past 2^20 of them it renumbers its surface. 2.4 M events
// cross that on each of two strips.
TEST(StripThreadedDetector, IdenticalToOneThreadPastTheStripsRenumbering) {
  const SensorGeometry g{64, 32};
  const EventBuffer events = test::synthetic_events(2400000, g, 13);
  const auto want = one_thread(g, {}, events);
  StripThreadedDetector d(g, {}, 2);
  std::vector<CornerEvent> got;
  for (std::size_t i = 0; i < events.size(); i += 100000) d.process(EventSpan(events).subspan(i, std::min<std::size_t>(100000, events.size() - i)), got);
  expect_identical(got, want, "2.4 M events on 2 strips");
}

// As on one thread, an event outside the sensor stops the packet there: the events before it
// are scored, the call throws.
// In a packet of one sub-run, and in a long call's second sub-run.
TEST(StripThreadedDetector, AnEventOutsideTheSensorScoresThoseBeforeItAndThrows) {
  const SensorGeometry g{64, 48};
  for (const auto& [size, bad] : {std::pair<std::size_t, std::size_t>{9000, 7000}, {300000, 280000}}) {
    EventBuffer events = test::synthetic_events(size, g, 3);
    events[bad].x = 64;
    StripThreadedDetector d(g, {}, 3);
    std::vector<CornerEvent> got;
    EXPECT_THROW(d.process(events, got), std::invalid_argument);
    const auto want = one_thread(g, {}, EventSpan(events).first(bad));
    expect_identical(got, want, "prefix before the bad event at " + std::to_string(bad));
  }
}

// The halo's events are applied without a score; what is scored is what the full pass gives.
TEST(CpuCornerDetector, ScoringASubsetGivesThoseEventsFullPassScores) {
  const SensorGeometry g{64, 48};
  const EventBuffer events = test::synthetic_events(20000, g, 7);
  std::vector<std::uint8_t> scored(events.size());
  for (std::size_t i = 0; i < events.size(); ++i) scored[i] = (i * 7919) % 3 == 0;
  std::vector<std::unique_ptr<CpuCornerDetector>> paths;
  paths.push_back(std::make_unique<CpuFastDetector>(g, HarrisParameters{}));
  if (CpuAvx512Detector::supported({})) paths.push_back(std::make_unique<CpuAvx512Detector>(g, HarrisParameters{}));
  const auto all = one_thread(g, {}, events);
  for (auto& d : paths) {
    std::vector<std::int64_t> got(events.size(), -1), want;
    d->score_subset(events, scored.data(), got.data());
    for (std::size_t i = 0; i < events.size(); ++i)
      if (scored[i]) want.push_back(all[i].score);
    got.resize(want.size());
    EXPECT_EQ(got, want) << "a third of the events scored";
  }
}

// A surface handed over: a detector that imports another's surface (in its own numbers, or
// renumbered keeping their order) scores what follows as the other does. The AVX-512 path with
// a short refresh period, so that old pixels are clamped and the order among them comes from
// the 64-bit surface.
TEST(CpuCornerDetector, AnImportedSurfaceScoresTheEventsAfterAsTheExportingDetector) {
  const SensorGeometry g{48, 40};
  const EventBuffer events = test::synthetic_events(30000, g, 17);
  const EventSpan before = EventSpan(events).first(12000), after = EventSpan(events).subspan(12000);
  for (const HarrisParameters& p : {HarrisParameters{}, HarrisParameters{.split_polarity = true}}) {
    struct Pair {
      std::string path;
      std::unique_ptr<CpuCornerDetector> exporting, importing;
    };
    std::vector<Pair> pairs;
    pairs.push_back({"portable", std::make_unique<CpuFastDetector>(g, p), std::make_unique<CpuFastDetector>(g, p)});
    if (CpuAvx512Detector::supported(p)) {
      pairs.push_back({"avx-512", std::make_unique<CpuAvx512Detector>(g, p), std::make_unique<CpuAvx512Detector>(g, p)});
      pairs.push_back({"avx-512, refresh period 64", std::make_unique<CpuAvx512Detector>(g, p, 64), std::make_unique<CpuAvx512Detector>(g, p, 64)});
    }
    for (auto& [path, exporting, importing] : pairs) {
      std::vector<CornerEvent> ignored, want, got;
      exporting->process(before, ignored);
      std::vector<std::uint64_t> numbers(static_cast<std::size_t>(g.width) * g.height * (p.split_polarity ? 2 : 1));
      exporting->export_columns(0, static_cast<int>(g.width), numbers.data());
      // Spread out, as a strip's are among the stream's: same order, gaps between.
      for (std::uint64_t& n : numbers)
        if (n != 0) n = 3 * n + 1000;
      importing->import_surface(numbers.data(), 3 * before.size() + 1000);
      exporting->process(after, want);
      importing->process(after, got);
      expect_identical(got, want, path + (p.split_polarity ? ", split polarity" : ", one plane"));
    }
  }
}

}  // namespace
}  // namespace imd
