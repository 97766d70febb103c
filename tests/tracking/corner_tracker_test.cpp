// The tracker on synthetic corner tracks with known velocities, jitter and noise events.

#include "tracking/corner_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <random>

#include <gtest/gtest.h>

namespace imd {
namespace {

struct Track {
  double x0, y0, vx, vy;  // px, px/s
  double start_s, end_s;
  double rate_hz;         // corner events per second
};

struct Labelled {
  CornerEvent event;
  int track;  // -1: noise
};

// Corner events of the tracks, each jittered by up to ±1 px, with uniform noise events, in time order.
std::vector<Labelled> synthesise(const std::vector<Track>& tracks, SensorGeometry g, double noise_hz, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0), unit(0.0, 1.0);
  std::vector<Labelled> out;
  const auto put = [&](double t, double x, double y, int track) {
    const long xi = std::lround(x), yi = std::lround(y);
    if (xi < 0 || yi < 0 || xi >= g.width || yi >= g.height) return;
    out.push_back({{make_event(static_cast<std::int64_t>(t * 1e6), static_cast<std::uint16_t>(xi), static_cast<std::uint16_t>(yi), 1), 0, true}, track});
  };
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const Track& tr = tracks[k];
    for (double t = tr.start_s; t < tr.end_s; t += 1.0 / tr.rate_hz) {
      const double dt = t - tr.start_s;
      put(t, tr.x0 + tr.vx * dt + jitter(rng), tr.y0 + tr.vy * dt + jitter(rng), static_cast<int>(k));
    }
  }
  const double end = std::max_element(tracks.begin(), tracks.end(), [](auto& a, auto& b) { return a.end_s < b.end_s; })->end_s;
  for (double t = 0; t < end; t += 1.0 / noise_hz) put(t, unit(rng) * g.width, unit(rng) * g.height, -1);
  std::stable_sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.event.event.t < b.event.event.t; });
  return out;
}

std::vector<CornerEvent> events_of(const std::vector<Labelled>& l) {
  std::vector<CornerEvent> e;
  for (const auto& x : l) e.push_back(x.event);
  return e;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(CornerTracker, VelocitiesOfJitteredTracksAmongNoiseAreWithinThreePercent) {
  const SensorGeometry g{304, 240};
  const std::vector<Track> tracks = {{20, 30, 120, -45, 0, 1.5, 150}, {250, 200, -60, -25, 0, 1.5, 100},
                                     {150, 40, 0, 35, 0.2, 1.5, 80}, {60, 180, 200, 10, 0.3, 1.0, 300}};
  const auto labelled = synthesise(tracks, g, 200, 1);
  CornerTracker tracker(g, TrackerParameters::paper());
  std::vector<FlowEvent> flow;
  tracker.process(events_of(labelled), flow);
  // Flow events are a subsequence of the input's corner events: walk both to label them.
  std::map<int, std::vector<double>> errors;
  std::size_t f = 0;
  for (const auto& l : labelled) {
    if (f == flow.size()) break;
    if (!(flow[f].event == l.event.event)) continue;
    if (l.track >= 0 && flow[f].cluster_events == 50) {  // a full FIFO
      const Track& tr = tracks[static_cast<std::size_t>(l.track)];
      errors[l.track].push_back(std::hypot(flow[f].vx - tr.vx, flow[f].vy - tr.vy) / std::hypot(tr.vx, tr.vy));
    }
    ++f;
  }
  EXPECT_EQ(f, flow.size());
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    ASSERT_GT(errors[static_cast<int>(k)].size(), 20u) << k;
    EXPECT_LT(median(errors[static_cast<int>(k)]), 0.03) << "track " << k;
  }
  EXPECT_EQ(tracker.statistics().corner_events, labelled.size());
}

TEST(CornerTracker, CrossingTracksStayInTheirOwnClusters) {
  // An X: one track crosses the other's path 150 ms after it passed the crossing point. 200 events
  // a second: dense enough for the defaults' 20 events within the 0.12 s fit span.
  const SensorGeometry g{200, 200};
  const std::vector<Track> tracks = {{20, 100, 100, 0, 0, 1.6, 200}, {100, 20, 0, 100, 0.15, 1.75, 200}};
  const auto labelled = synthesise(tracks, g, 1e-3, 2);
  CornerTracker tracker(g, TrackerParameters{});
  std::vector<FlowEvent> flow;
  tracker.process(events_of(labelled), flow);
  std::map<std::uint32_t, std::map<int, int>> members;  // cluster → track → flow events
  std::size_t f = 0;
  for (const auto& l : labelled)
    if (f < flow.size() && flow[f].event == l.event.event) ++members[flow[f++].cluster][l.track];
  int mixed = 0, total = 0;
  for (const auto& [cluster, by_track] : members) {
    int most = 0, all = 0;
    for (const auto& [track, n] : by_track) most = std::max(most, n), all += n;
    mixed += all - most;
    total += all;
  }
  EXPECT_GT(total, 300);
  EXPECT_LE(mixed, total / 100) << "flow events in a cluster of the other track";
}

TEST(CornerTracker, ClustersExpireAfterRefreshSeconds) {
  const SensorGeometry g{64, 64};
  CornerTracker tracker(g, TrackerParameters{});
  std::vector<FlowEvent> flow;
  const std::vector<CornerEvent> first = {{make_event(1000, 10, 10, 1), 0, true}, {make_event(2000, 40, 40, 1), 0, true}};
  tracker.process(first, flow);
  EXPECT_EQ(tracker.active_count(), 2u);
  tracker.advance_to(1000 + 1000000);  // exactly t_refresh after the first: not yet idle for longer
  EXPECT_EQ(tracker.active_count(), 2u);
  tracker.advance_to(1000 + 1000001);
  ASSERT_EQ(tracker.active_count(), 1u);
  EXPECT_EQ(tracker.active_clusters()[0].x, 40);
  // An event where the expired cluster was starts a new one.
  tracker.process(std::vector<CornerEvent>{{make_event(1001002, 10, 11, 1), 0, true}}, flow);
  EXPECT_EQ(tracker.statistics().clusters_created, 3u);
  EXPECT_EQ(tracker.statistics().clusters_expired, 1u);
  EXPECT_THROW(tracker.advance_to(5), std::invalid_argument);
}

TEST(CornerTracker, AClusterWhoseFifoTheTimeSpanEmptiedStaysOneClusterAndExpiresOnce) {
  TrackerParameters p;
  p.max_span_s = 0.1;
  CornerTracker tracker(SensorGeometry{64, 64}, p);
  std::vector<FlowEvent> flow;
  const auto at = [](std::int64_t t, std::uint16_t x) { return CornerEvent{make_event(t, x, 20, 1), 0, true}; };
  tracker.process(std::vector<CornerEvent>{at(0, 20), at(10000, 21)}, flow);
  // 0.3 s later (within t_refresh, beyond the span): the FIFO starts again, in the same cluster.
  tracker.process(std::vector<CornerEvent>{at(300000, 21), at(310000, 22)}, flow);
  ASSERT_EQ(tracker.active_count(), 1u);
  EXPECT_EQ(tracker.active_clusters()[0].events, 2);
  EXPECT_EQ(tracker.statistics().clusters_created, 1u);
  tracker.advance_to(310000 + 1000001);
  EXPECT_EQ(tracker.active_count(), 0u);
  EXPECT_TRUE(tracker.active_clusters().empty());
  // Nothing of it is left in the grid: an event there starts a new cluster.
  tracker.process(std::vector<CornerEvent>{at(1400000, 22)}, flow);
  EXPECT_EQ(tracker.active_count(), 1u);
  EXPECT_EQ(tracker.statistics().clusters_created, 2u);
  EXPECT_EQ(tracker.statistics().clusters_expired, 1u);
}

TEST(CornerTracker, JoinsByTheMostRecentEventOrTheCentroid) {
  const SensorGeometry g{64, 64};
  const std::vector<CornerEvent> walk = {{make_event(0, 10, 10, 1), 0, true}, {make_event(1000, 12, 10, 1), 0, true},
                                         {make_event(2000, 14, 10, 1), 0, true}, {make_event(3000, 17, 10, 1), 0, true}};
  std::vector<FlowEvent> flow;
  CornerTracker recent(g, TrackerParameters{});
  recent.process(walk, flow);
  EXPECT_EQ(recent.statistics().clusters_created, 1u);  // 3 px from the most recent event
  CornerTracker centroid(g, TrackerParameters{.to_centroid = true});
  centroid.process(walk, flow);
  EXPECT_EQ(centroid.statistics().clusters_created, 2u);  // 5 px from the centroid (12, 10): not < D
}

TEST(CornerTracker, InformativeClustersGiveFlowAndNonCornersAreSkipped) {
  const SensorGeometry g{64, 64};
  std::vector<CornerEvent> in;
  for (int i = 0; i < 20; ++i) {
    in.push_back({make_event(i * 10000, static_cast<std::uint16_t>(10 + i / 4), 20, 1), 0, true});
    in.push_back({make_event(i * 10000 + 1, 50, 50, 0), 0, false});
  }
  // Without the span's density rule, so that m alone decides when flow starts.
  CornerTracker tracker(g, TrackerParameters{.span_events = 0});
  std::vector<FlowEvent> flow;
  tracker.process(in, flow);
  EXPECT_EQ(flow.size(), 20u - 14u);  // from the 15th event on
  for (const FlowEvent& f : flow) {
    EXPECT_TRUE(std::isfinite(f.vx) && std::isfinite(f.vy));
    EXPECT_GE(f.cluster_events, 15u);
  }
  EXPECT_EQ(tracker.statistics().corner_events, 20u);
  EXPECT_THROW(CornerTracker(g, TrackerParameters{.informative_events = 60}), std::invalid_argument);
  EXPECT_THROW(CornerTracker(g, TrackerParameters{.max_distance_px = -1}), std::invalid_argument);
}

TEST(CornerTracker, LeavesCornerEventsNearTheSensorsEdgeUntracked) {
  const SensorGeometry g{64, 48};
  std::vector<CornerEvent> in;
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{4, 20}, {5, 20}, {58, 20}, {59, 20}, {30, 4}, {30, 43}, {30, 42}, {0, 0}})
    in.push_back({make_event(static_cast<std::int64_t>(in.size()) * 1000, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 1), 0, true});
  CornerTracker tracker(g, TrackerParameters{.border_px = 5});
  std::vector<FlowEvent> flow;
  tracker.process(in, flow);
  // Tracked: x 5..58, y 5..42 — (5, 20), (58, 20), (30, 42).
  EXPECT_EQ(tracker.statistics().corner_events, 3u);
  EXPECT_EQ(tracker.statistics().border_events, 5u);
  EXPECT_EQ(tracker.statistics().clusters_created, 3u);
}

}  // namespace
}  // namespace imd

namespace imd {
namespace {

// One corner that moves at (120, −40) px/s for 0.6 s, then at (−80, 60) px/s: events every
// 4 ms jittered by ±0.5 px, and every 10th event an outlier 4 px off the track.
struct TurningTrack {
  std::vector<CornerEvent> events;
  std::vector<bool> outlier;
  static constexpr double kTurn = 0.6, kEnd = 1.2;
  static ImageVelocity velocity_at(double t) { return t < kTurn ? ImageVelocity{120, -40} : ImageVelocity{-80, 60}; }
};

TurningTrack turning_track() {
  TurningTrack tr;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  double x = 60, y = 150;
  int i = 0;
  for (double t = 0; t < TurningTrack::kEnd; t += 0.004, ++i) {
    const ImageVelocity v = TurningTrack::velocity_at(t);
    x += v.vx * 0.004;
    y += v.vy * 0.004;
    const bool off = i % 10 == 5;
    const double ox = off ? 4.0 : 0.0;
    tr.events.push_back({make_event(static_cast<std::int64_t>(std::llround(t * 1e6)), static_cast<std::uint16_t>(std::lround(x + ox + jitter(rng))),
                                    static_cast<std::uint16_t>(std::lround(y + jitter(rng))), 1),
                         0, true});
    tr.outlier.push_back(off);
  }
  return tr;
}

// The velocity error of flow events of inliers in [from, to) s, relative to the true speed.
std::vector<double> relative_errors(const std::vector<FlowEvent>& flow, double from, double to) {
  std::vector<double> e;
  for (const FlowEvent& f : flow) {
    const double t = static_cast<double>(f.event.t) * 1e-6;
    if (t < from || t >= to) continue;
    const ImageVelocity v = TurningTrack::velocity_at(t);
    e.push_back(std::hypot(f.vx - v.vx, f.vy - v.vy) / std::hypot(v.vx, v.vy));
  }
  return e;
}

TEST(CornerTracker, FlowThatTracksFollowsAChangeOfVelocityAndLeavesOutliersOut) {
  const SensorGeometry g{304, 240};
  const TurningTrack tr = turning_track();
  CornerTracker tracking(g, TrackerParameters{});
  std::vector<FlowEvent> flow;
  tracking.process(tr.events, flow);
  // Outliers give no flow event: every flow event is an inlier's.
  std::size_t k = 0;
  for (const FlowEvent& f : flow) {
    while (k < tr.events.size() && !(tr.events[k].event == f.event)) ++k;
    ASSERT_LT(k, tr.events.size());
    EXPECT_FALSE(tr.outlier[k]) << "t " << f.event.t;
  }
  // The abrupt turn (200 px/s of change) leaves the prediction more than D behind within 24 ms,
  // before the run of outliers restarts the fit: at most one new cluster takes over.
  EXPECT_LE(tracking.statistics().clusters_created, 2u);
  // Steady motion before the turn and 0.1 s after it: within 5 % (the median) and 15 % (all).
  for (const auto& [from, to] : {std::pair{0.2, TurningTrack::kTurn}, std::pair{TurningTrack::kTurn + 0.1, TurningTrack::kEnd}}) {
    const std::vector<double> e = relative_errors(flow, from, to);
    ASSERT_GT(e.size(), 50u);
    EXPECT_LT(median(e), 0.05) << from;
    EXPECT_LT(*std::max_element(e.begin(), e.end()), 0.15) << from;
  }
  // The paper's rule fits its 50 events (0.2 s) across the turn: far off for a while after it.
  CornerTracker paper(g, TrackerParameters::paper());
  std::vector<FlowEvent> paper_flow;
  paper.process(tr.events, paper_flow);
  const std::vector<double> e = relative_errors(paper_flow, TurningTrack::kTurn + 0.02, TurningTrack::kTurn + 0.1);
  ASSERT_FALSE(e.empty());
  EXPECT_GT(median(e), 0.3);
}

TEST(CornerTracker, ADriftWithinTheOutlierDistanceRestartsTheFitAndJitterDoesNot) {
  // A corner along x on the pixel grid (an event each time it enters a new pixel) at 100 px/s,
  // then from t = 0.4 s at 140 px/s: after the change its events fall 0.29 px a pixel further
  // ahead of the old line, so for 7 events every one lies within the 2 px outlier distance
  // and joins the old fit. With a drift of 1 px their running mean leaves the line first and
  // the fit restarts from the last 4 events: flow within 1 % of 140 px/s comes sooner.
  const SensorGeometry g{400, 64};
  std::vector<CornerEvent> in;
  for (int x = 20, i = 0; x < 120; ++x, ++i) {
    const double t = x < 60 ? (x - 20) / 100.0 : 0.4 + (x - 60) / 140.0;
    in.push_back({make_event(std::llround(t * 1e6), static_cast<std::uint16_t>(x), 30, 1), 0, true});
  }
  const auto flow_of = [&](const std::vector<CornerEvent>& events, double drift_px) {
    TrackerParameters p;
    p.fit_span_s = 0.2;  // a fixed span, so that only the drift restarts the fit
    p.fit_travel_px = 0;
    p.drift_px = drift_px;
    p.span_events = 0;
    CornerTracker tracker(g, p);
    std::vector<FlowEvent> flow;
    tracker.process(events, flow);
    return flow;
  };
  const auto first_at_new_speed = [](const std::vector<FlowEvent>& flow) {
    for (const FlowEvent& f : flow)
      if (f.event.t > 400000 && std::abs(f.vx - 140) < 1.4) return f.event.t;
    return std::int64_t{-1};
  };
  const std::vector<FlowEvent> with = flow_of(in, 1.0), without = flow_of(in, 0);
  for (const FlowEvent& f : with) {
    if (f.event.t >= 400000) break;
    EXPECT_NEAR(f.vx, 100, 1e-3);  // exact before the change: no drift, no restart
  }
  const std::int64_t sooner = first_at_new_speed(with), later = first_at_new_speed(without);
  ASSERT_GT(sooner, 0);
  ASSERT_GT(later, 0);
  EXPECT_LT(sooner, later) << sooner << " against " << later;

  // Steady motion with jitter of ±0.5 px (alternating across the line, then along it): a
  // running mean of offsets within 0.5 px stays within 0.5 px of the line, so a drift of 1 px
  // never restarts the fit and the flow is the flow without it, event for event.
  std::vector<CornerEvent> jittered;
  for (int i = 0; i < 200; ++i) {
    const int y = 30 + (i % 2), x = 20 + i / 2;  // 0.5 px of jitter about y = 30.5
    jittered.push_back({make_event(i * 5000, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 1), 0, true});
  }
  const std::vector<FlowEvent> a = flow_of(jittered, 1.0), b = flow_of(jittered, 0);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].vx, b[i].vx) << i;
    EXPECT_EQ(a[i].vy, b[i].vy) << i;
  }
  EXPECT_EQ(TrackerParameters{}.drift_px, 0);
  EXPECT_EQ(TrackerParameters::paper().drift_px, 0);
  EXPECT_THROW(CornerTracker(g, TrackerParameters{.drift_px = -1}), std::invalid_argument);
  EXPECT_THROW(CornerTracker(g, TrackerParameters{.drift_weight = 0}), std::invalid_argument);
  EXPECT_THROW(CornerTracker(g, TrackerParameters{.drift_weight = 1.5}), std::invalid_argument);
}

TEST(CornerTracker, FlowEventsCarryTheirFitSpanAndCovariance) {
  const SensorGeometry g{304, 240};
  const TurningTrack tr = turning_track();
  TrackerParameters p;
  p.fit_span_s = 0.1;
  CornerTracker tracker(g, p);
  std::vector<FlowEvent> flow;
  tracker.process(tr.events, flow);
  ASSERT_FALSE(flow.empty());
  for (const FlowEvent& f : flow) {
    // The fit keeps the last 0.1 s, or at least fit_min_events events 4 ms apart (plus outliers left out).
    EXPECT_LE(f.span_s, 0.1 + 1e-6 + 0.004 * p.fit_min_events * 1.2) << f.event.t;
    EXPECT_GT(f.span_s, 0) << f.event.t;
    EXPECT_GT(f.var_vx, 0);
    EXPECT_GT(f.var_vy, 0);
    EXPECT_LE(f.cov_vxvy * f.cov_vxvy, f.var_vx * f.var_vy * (1 + 1e-5));
  }
}

TEST(CornerTracker, ASparseClusterGivesNoFlowUntilItHasSpanEventsWithinTheFitSpan) {
  // A corner moving at 100 px/s along x, exactly on the pixel grid (an event each time it enters
  // a new pixel, so the line fits without residual). At `rate` events per second the fit span of
  // 0.2 s holds 0.2 * rate + 1 events: a dense corner (100 Hz) gives flow from its 20th event on,
  // when 20 lie within the span; a sparse one (50 Hz: 11 within the span) gives none, and
  // without the rule (span_events 0) gives flow from its 15th event on (m), as the paper's rule.
  const SensorGeometry g{400, 64};
  const auto track = [](double rate_hz, int n) {
    std::vector<CornerEvent> in;
    for (int i = 0; i < n; ++i) {
      const auto t = static_cast<std::int64_t>(std::llround(i * 1e6 / rate_hz));
      in.push_back({make_event(t, static_cast<std::uint16_t>(20 + std::lround(100.0 * static_cast<double>(t) * 1e-6)), 30, 1), 0, true});
    }
    return in;
  };
  const auto flow_of = [&](const std::vector<CornerEvent>& in, int span_events) {
    TrackerParameters p;
    p.fit_span_s = 0.2;
    p.fit_travel_px = 0;  // the span stays 0.2 s (at 100 px/s the travel would keep it anyway)
    p.span_events = span_events;
    CornerTracker tracker(g, p);
    std::vector<FlowEvent> flow;
    tracker.process(in, flow);
    return flow;
  };
  ASSERT_EQ(TrackerParameters{}.span_events, 20);
  ASSERT_DOUBLE_EQ(TrackerParameters{}.fit_span_s, 0.12);
  const std::vector<FlowEvent> dense = flow_of(track(100, 40), 20);
  ASSERT_EQ(dense.size(), 40u - 19u);
  EXPECT_EQ(dense.front().event.t, 190000);
  for (const FlowEvent& f : dense) {
    EXPECT_NEAR(f.vx, 100, 1);
    EXPECT_NEAR(f.vy, 0, 1e-3);
    EXPECT_LE(f.span_s, 0.2 + 1e-6);
  }
  // Each flow event counts its fit's events within the span: event i (10 ms apart) has
  // min(i + 1, 21) of them.
  for (const FlowEvent& f : dense) EXPECT_EQ(f.fit_events, std::min<std::uint32_t>(static_cast<std::uint32_t>(f.event.t / 10000) + 1, 21)) << f.event.t;
  EXPECT_TRUE(flow_of(track(50, 40), 20).empty());
  EXPECT_EQ(flow_of(track(50, 40), 11).size(), 40u - 14u);  // 11 within the span: from the 15th event (m)
  const std::vector<FlowEvent> sparse = flow_of(track(50, 40), 0);
  ASSERT_EQ(sparse.size(), 40u - 14u);
  for (const FlowEvent& f : sparse) {
    EXPECT_NEAR(f.vx, 100, 1);
    EXPECT_EQ(f.fit_events, 11u);  // 0.2 s at 50 Hz, both ends in
  }
  // The paper's rule has no fit span, and no such rule.
  EXPECT_EQ(TrackerParameters::paper().span_events, 0);
  EXPECT_THROW(CornerTracker(g, TrackerParameters{.span_events = 51}), std::invalid_argument);
}

TEST(CornerTracker, DenseFitsOnlyGiveTheFlowEventsThatCountThatManyFitEvents) {
  // --span-events k changes what is given, not how clusters track: its flow events are those of
  // a run without the rule (span_events 0) that count at least k fit events within the span,
  // field for field. Jittered tracks of 80-400 Hz among noise, the defaults otherwise.
  const SensorGeometry g{304, 240};
  const std::vector<Track> tracks = {{20, 30, 120, -45, 0, 1.5, 400}, {250, 200, -60, -25, 0, 1.5, 250},
                                     {150, 40, 0, 35, 0.2, 1.5, 80}, {60, 180, 200, 10, 0.3, 1.0, 300}};
  const auto in = events_of(synthesise(tracks, g, 200, 7));
  const auto flow_of = [&](int span_events) {
    TrackerParameters p;
    p.span_events = span_events;
    CornerTracker tracker(g, p);
    std::vector<FlowEvent> flow;
    tracker.process(in, flow);
    return flow;
  };
  const std::vector<FlowEvent> all = flow_of(0);
  for (int k : {20, 30, 45}) {
    std::vector<FlowEvent> enough;
    std::copy_if(all.begin(), all.end(), std::back_inserter(enough), [&](const FlowEvent& f) { return f.fit_events >= static_cast<std::uint32_t>(k); });
    const std::vector<FlowEvent> dense = flow_of(k);
    ASSERT_FALSE(dense.empty()) << k;
    EXPECT_LT(dense.size(), all.size()) << k;
    EXPECT_EQ(dense, enough) << k;
  }
  // Without a fit span the count is the whole fit's, at most the FIFO.
  TrackerParameters paper = TrackerParameters::paper();
  CornerTracker tracker(g, paper);
  std::vector<FlowEvent> flow;
  tracker.process(in, flow);
  ASSERT_FALSE(flow.empty());
  for (const FlowEvent& f : flow) {
    EXPECT_EQ(f.fit_events, f.cluster_events);  // every FIFO event is in the paper's fit
    EXPECT_LE(f.fit_events, static_cast<std::uint32_t>(paper.fifo_events));
  }
}

TEST(CornerTracker, AFitTravelLengthensASlowClustersFitSpanToThatTravel) {
  // Corners on the pixel grid (an event each time one enters a new pixel, so the line fits
  // without residual) along x at 200, 100, 20 and 10 px/s, 40 px each. With a fit travel of
  // 12 px, a fit span of 0.1 s and a longest of 0.8 s, the fit comes to span the last 12 px
  // within those bounds: 0.1 s (the span; 12 px take 0.06 s), 0.12 s, 0.6 s and 0.8 s (the
  // longest; 12 px take 1.2 s). Without it, the fit span, or the fit's minimum of 8 events
  // where they take longer: 0.1, 0.1, 0.35 and 0.7 s.
  const SensorGeometry g{400, 64};
  const auto track = [](double speed_px_s) {
    std::vector<CornerEvent> in;
    for (int i = 0; i <= 40; ++i) in.push_back({make_event(std::llround(i * 1e6 / speed_px_s), static_cast<std::uint16_t>(20 + i), 30, 1), 0, true});
    return in;
  };
  const auto flow_of = [&](double speed_px_s, double travel_px) {
    TrackerParameters p;
    p.fit_span_s = 0.1;
    p.fit_travel_px = travel_px;
    p.fit_span_max_s = 0.8;
    p.span_events = 0;
    CornerTracker tracker(g, p);
    std::vector<FlowEvent> flow;
    tracker.process(track(speed_px_s), flow);
    return flow;
  };
  const struct {
    double speed, with_travel, without;
  } cases[] = {{200, 0.1, 0.1}, {100, 0.12, 0.1}, {20, 0.6, 0.35}, {10, 0.8, 0.7}};
  for (const auto& c : cases) {
    for (const double travel : {12.0, 0.0}) {
      const std::vector<FlowEvent> flow = flow_of(c.speed, travel);
      const double span = travel > 0 ? c.with_travel : c.without;
      ASSERT_FALSE(flow.empty()) << c.speed;
      for (const FlowEvent& f : flow) {
        EXPECT_NEAR(f.vx, c.speed, 1e-3 * c.speed);
        // A span that lengthens fills with new events: never beyond its length, and there at the end.
        EXPECT_LE(f.span_s, span + 1e-6) << c.speed << " px/s, travel " << travel << " at x = " << f.event.x;
      }
      EXPECT_NEAR(flow.back().span_s, span, 1e-6) << c.speed << " px/s, travel " << travel;
    }
  }
  EXPECT_EQ(TrackerParameters::paper().fit_travel_px, 0);
  EXPECT_EQ(TrackerParameters{}.fit_travel_px, 12);
  EXPECT_THROW(CornerTracker(g, TrackerParameters{.fit_travel_px = -1}), std::invalid_argument);
  EXPECT_NO_THROW(CornerTracker(g, TrackerParameters{.fit_span_s = 0, .fit_travel_px = 6}));  // the whole FIFO: no span to lengthen
  EXPECT_THROW(CornerTracker(g, TrackerParameters{.fit_span_s = 0.2, .fit_travel_px = 6, .fit_span_max_s = 0.1}), std::invalid_argument);
  EXPECT_THROW(CornerTracker(g, TrackerParameters{.fit_span_max_s = -1}), std::invalid_argument);
}

TEST(CornerTracker, AFitTheTravelLengthenedRestartsWhenItsRecentEventsDisagree) {
  // Corners on the pixel grid (an event each time one enters a new pixel, so each stretch of the
  // track fits a line without residual): 40 px/s for 1 s, then 20 px/s from column 60. With a fit
  // span of 0.2 s and a fit travel of 12 px the fit spans 0.3 s at 40 px/s and 0.6 s at 20, so
  // after the change it holds faster events for 0.3 s and more.
  const SensorGeometry g{400, 64};
  constexpr std::int64_t kChange = 1000000, kSlowStep = 50000;
  std::vector<CornerEvent> in;
  for (int i = 0; i <= 40; ++i) in.push_back({make_event(i * 25000, static_cast<std::uint16_t>(20 + i), 30, 1), 0, true});
  for (int j = 1; j <= 20; ++j) in.push_back({make_event(kChange + j * kSlowStep, static_cast<std::uint16_t>(60 + j), 30, 1), 0, true});
  const auto flow_of = [&](double agreement) {
    TrackerParameters p;
    p.fit_span_s = 0.2;
    p.fit_min_events = 4;
    p.fit_travel_px = 12;
    p.fit_span_max_s = 0.8;
    p.fit_agreement = agreement;
    p.span_events = 0;
    p.outlier_px = 0;  // only the agreement test restarts the fit
    CornerTracker tracker(g, p);
    std::vector<FlowEvent> flow;
    tracker.process(in, flow);
    return flow;
  };
  const std::vector<FlowEvent> agreeing = flow_of(3), lengthened = flow_of(0);
  // From the fifth slow event on, the events within the fit span are 5 slow ones 50 ms apart on one
  // line: their velocity is 20 px/s, with the fit's standard deviation at its quantisation floor,
  // sqrt((1/12 px²) / ((n - 2) var t)) = sqrt(1 / (12 · 3 · 0.005 s²)). A fit that passes the test
  // is within 3 of those of 20 px/s.
  const double bound = 3 * std::sqrt(1.0 / (12 * 3 * 0.005));
  double worst_agreeing = 0, worst_lengthened = 0;
  bool restarted = false;
  for (const FlowEvent& f : agreeing) {
    if (f.event.t <= kChange) {
      EXPECT_NEAR(f.vx, 40, 1e-3 * 40) << "at t = " << f.event.t;  // one line: nothing to disagree with
      continue;
    }
    if (f.event.t >= kChange + 3 * kSlowStep) worst_agreeing = std::max(worst_agreeing, std::abs(f.vx - 20.0));
    restarted |= f.event.t <= kChange + 4 * kSlowStep && f.span_s <= 0.2 + 1e-6;
    if (f.event.t >= kChange + 5 * kSlowStep) {
      EXPECT_LE(std::abs(f.vx - 20.0), bound) << "at t = " << f.event.t;
    }
    if (f.event.t >= kChange + 12 * kSlowStep) {
      EXPECT_NEAR(f.vx, 20, 1e-3 * 20) << "at t = " << f.event.t;  // only slow events left
    }
  }
  EXPECT_TRUE(restarted) << "the fit should have restarted within the fit span after the change";
  EXPECT_NEAR(agreeing.back().span_s, 0.6, 1e-6);  // 12 px at 20 px/s: the travel, once they agree
  // Without the test the fit keeps its lengthened span over the change, and trails it farther
  // (both from the third slow event, where the restart has happened).
  for (const FlowEvent& f : lengthened)
    if (f.event.t > kChange) {
      EXPECT_GE(f.span_s, 0.3 - 1e-6) << "at t = " << f.event.t;
      if (f.event.t >= kChange + 3 * kSlowStep) worst_lengthened = std::max(worst_lengthened, std::abs(f.vx - 20.0));
    }
  EXPECT_LT(worst_agreeing, 0.5 * worst_lengthened);
  EXPECT_EQ(TrackerParameters{}.fit_agreement, 4);
  EXPECT_EQ(TrackerParameters::paper().fit_agreement, 0);
  EXPECT_THROW(CornerTracker(g, TrackerParameters{.fit_agreement = -1}), std::invalid_argument);
}

TEST(CornerTracker, AJitteredSteadyTrackKeepsTheSpanItsTravelGivesUnderTheAgreementTest) {
  // 20 px/s along x on the pixel grid, y jittering between two rows: the recent events' line and
  // the whole fit's agree within their spread, so the fit keeps spanning 12 px (0.6 s) as it
  // does without the test, and the velocity stays 20 px/s.
  const SensorGeometry g{400, 64};
  std::vector<CornerEvent> in;
  for (int i = 0; i <= 60; ++i)
    for (int k = 0; k < 2; ++k)
      in.push_back({make_event(i * 50000 + k * 25000, static_cast<std::uint16_t>(20 + i), static_cast<std::uint16_t>(30 + (i + k) % 2), 1), 0, true});
  for (const double agreement : {3.0, 0.0}) {
    TrackerParameters p;
    p.fit_travel_px = 12;
    p.fit_span_max_s = 0.8;
    p.fit_agreement = agreement;
    CornerTracker tracker(g, p);
    std::vector<FlowEvent> flow;
    tracker.process(in, flow);
    ASSERT_FALSE(flow.empty());
    EXPECT_NEAR(flow.back().span_s, 0.6, 0.026) << "agreement " << agreement;  // within one event's time of 0.6 s
    EXPECT_NEAR(flow.back().vx, 20, 0.5) << "agreement " << agreement;
  }
}

TEST(CornerTracker, PredictedPositionsKeepACornerThatOutrunsTheDistanceInOneCluster) {
  // An event every 16 ms of a corner accelerating from 200 to 400 px/s: from 3.2 to 6.4 px between
  // events, beyond D = 5 px once faster than 312 px/s.
  const SensorGeometry g{400, 240};
  std::vector<CornerEvent> events;
  double x = 10;
  for (double t = 0; t < 1.0 && x < 390; t += 0.016) {
    x += (200 + 200 * t) * 0.016;
    events.push_back({make_event(static_cast<std::int64_t>(std::llround(t * 1e6)), static_cast<std::uint16_t>(std::lround(x)), 120, 1), 0, true});
  }
  const auto clusters_after = [&](const TrackerParameters& p) {
    CornerTracker tracker(g, p);
    std::vector<FlowEvent> flow;
    tracker.process(events, flow);
    return tracker.statistics().clusters_created;
  };
  EXPECT_EQ(clusters_after(TrackerParameters{}), 1u);
  EXPECT_GT(clusters_after(TrackerParameters::paper()), 10u);  // by the last event: one cluster per event once too fast
}

}  // namespace
}  // namespace imd

namespace imd {
namespace {

TEST(CornerTracker, AClusterItsLineCarriesOutOfReachTakesNoMoreEventsAndExpiresOnce) {
  // A corner moving at +200 px/s, an event every 5 ms for 0.2 s (from x = 20 to 59), then none.
  const SensorGeometry g{200, 100};
  std::vector<CornerEvent> track;
  for (int i = 0; i < 40; ++i) track.push_back({make_event(i * 5000, static_cast<std::uint16_t>(20 + i), 50, 1), 0, true});
  const std::int64_t last = track.back().event.t;
  const auto at = [](std::int64_t t, std::uint16_t x) { return std::vector<CornerEvent>{{make_event(t, x, 50, 1), 0, true}}; };
  std::vector<FlowEvent> flow;
  {
    // 40 ms on, 8 px along its line (beyond D, within 2D of its last position): an event there
    // joins it.
    CornerTracker tracker(g, TrackerParameters{});
    tracker.process(track, flow);
    ASSERT_EQ(tracker.active_count(), 1u);
    ASSERT_TRUE(tracker.active_clusters()[0].velocity);
    tracker.process(at(last + 40000, 67), flow);
    EXPECT_EQ(tracker.statistics().clusters_created, 1u);
  }
  CornerTracker tracker(g, TrackerParameters{});
  tracker.process(track, flow);
  // 100 ms on, its line is 20 px on: neither where it was last nor where its line is joins it.
  tracker.process(at(last + 100000, 59), flow);
  EXPECT_EQ(tracker.statistics().clusters_created, 2u);
  tracker.process(at(last + 100000, 79), flow);
  EXPECT_EQ(tracker.statistics().clusters_created, 3u);
  // Nor later, when it is farther still; it stays alive until t_refresh, and expires once.
  tracker.process(at(last + 400000, 110), flow);
  EXPECT_EQ(tracker.statistics().clusters_created, 4u);
  EXPECT_EQ(tracker.active_count(), 4u);
  tracker.advance_to(last + 1000001);
  EXPECT_EQ(tracker.active_count(), 3u);
  EXPECT_EQ(tracker.statistics().clusters_expired, 1u);
  tracker.advance_to(last + 1400001);
  EXPECT_EQ(tracker.active_count(), 0u);
  EXPECT_EQ(tracker.statistics().clusters_expired, 4u);
  // Nothing of them is left in the grids: an event where the first was starts a new cluster.
  tracker.process(at(last + 1500000, 59), flow);
  EXPECT_EQ(tracker.statistics().clusters_created, 5u);
  EXPECT_EQ(tracker.active_count(), 1u);
}

}  // namespace
}  // namespace imd
