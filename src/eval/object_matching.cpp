#include "eval/object_matching.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "eval/window_detection.hpp"

namespace imd {

namespace {

PixelBox box_of(const RegionOfInterest& r) { return {r.x_min, r.y_min, r.x_max, r.y_max}; }
PixelBox box_of(const ObjectTrack& o) { return {o.x_min, o.y_min, o.x_max, o.y_max}; }

}  // namespace

ObjectMatching match_objects(const std::vector<ObjectBox>& truth, const std::vector<ObjectTrack>& tracks, double min_iou) {
  if (!(min_iou > 0 && min_iou <= 1)) throw std::invalid_argument("object matching: the IoU threshold must be in (0, 1]");
  ObjectMatching m;
  m.period_us = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 1; i < truth.size(); ++i)
    if (truth[i].box.t > truth[i - 1].box.t) m.period_us = std::min(m.period_us, truth[i].box.t - truth[i - 1].box.t);
  if (m.period_us == std::numeric_limits<std::int64_t>::max()) m.period_us = 10000;

  std::set<std::uint32_t> confirmed, matched_tracks;
  for (const ObjectTrack& o : tracks)
    if (o.state == TrackState::confirmed) confirmed.insert(o.id);
  std::map<std::uint32_t, ObjectMatchSummary> objects;
  std::map<std::uint32_t, std::uint32_t> last_track;  // per object, the track it was last matched to

  std::size_t row = 0;  // the first track row whose period's middle is not before the truth period
  const auto middle = [&](const ObjectTrack& o) { return o.t - m.period_us / 2; };
  for (std::size_t begin = 0; begin < truth.size();) {
    const std::int64_t t = truth[begin].box.t;
    std::size_t end = begin;
    while (end < truth.size() && truth[end].box.t == t) ++end;
    while (row < tracks.size() && middle(tracks[row]) < t) ++row;
    // The confirmed tracks of this period, each by its last row in it.
    std::map<std::uint32_t, const ObjectTrack*> candidates;
    for (std::size_t r = row; r < tracks.size() && middle(tracks[r]) < t + m.period_us; ++r)
      if (tracks[r].state == TrackState::confirmed) candidates[tracks[r].id] = &tracks[r];
    struct Pair {
      double iou;
      std::size_t object;
      std::uint32_t track;
    };
    std::vector<Pair> pairs;
    for (std::size_t i = begin; i < end; ++i)
      for (const auto& [id, o] : candidates)
        if (const double iou = intersection_over_union(box_of(truth[i].box), box_of(*o)); iou >= min_iou) pairs.push_back({iou, i, id});
    // Highest IoU first; ties by object, then track, so the result does not depend on the order of the input.
    std::sort(pairs.begin(), pairs.end(), [&](const Pair& a, const Pair& b) {
      if (a.iou != b.iou) return a.iou > b.iou;
      if (truth[a.object].id != truth[b.object].id) return truth[a.object].id < truth[b.object].id;
      return a.track < b.track;
    });
    std::vector<ObjectPeriodMatch> period(end - begin);
    std::set<std::uint32_t> taken;
    for (std::size_t i = begin; i < end; ++i) period[i - begin] = {t, truth[i].id, 0, 0, false};
    for (const Pair& p : pairs) {
      ObjectPeriodMatch& match = period[p.object - begin];
      if (match.track != 0 || taken.count(p.track)) continue;
      match.track = p.track, match.iou = p.iou;
      taken.insert(p.track);
    }
    for (ObjectPeriodMatch& match : period) {
      ObjectMatchSummary& s = objects[match.object];
      s.object = match.object;
      ++s.present_periods;
      if (match.track == 0) {
        ++s.misses;
      } else {
        ++s.matched_periods;
        matched_tracks.insert(match.track);
        const auto last = last_track.find(match.object);
        match.identity_switch = last != last_track.end() && last->second != match.track;
        s.identity_switches += match.identity_switch;
        last_track[match.object] = match.track;
      }
      m.periods.push_back(match);
    }
    begin = end;
  }
  for (auto& [id, s] : objects) {
    s.success_rate = s.present_periods ? static_cast<double>(s.matched_periods) / static_cast<double>(s.present_periods) : 0;
    m.present_periods += s.present_periods, m.matched_periods += s.matched_periods;
    m.misses += s.misses, m.identity_switches += s.identity_switches;
    m.objects.push_back(s);
  }
  m.success_rate = m.present_periods ? static_cast<double>(m.matched_periods) / static_cast<double>(m.present_periods) : 0;
  m.confirmed_tracks = confirmed.size();
  for (const std::uint32_t id : confirmed)
    if (!matched_tracks.count(id)) m.false_tracks.push_back(id);
  return m;
}

std::uint32_t ObjectMatching::track_for(std::uint32_t object, std::int64_t from, std::int64_t to) const {
  // periods is in time order: the last one before `to`, walking back to `from`.
  auto it = std::lower_bound(periods.begin(), periods.end(), to, [](const ObjectPeriodMatch& p, std::int64_t t) { return p.t < t; });
  while (it != periods.begin()) {
    --it;
    if (it->t < from) break;
    if (it->object == object && it->track != 0) return it->track;
  }
  return 0;
}

}  // namespace imd
