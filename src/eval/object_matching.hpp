#pragma once
// Tracked objects against the true objects, period by period (CLEAR-MOT style counting).
//
// The truth is each object's box per period (objects.txt; roi.txt as object 1), the period the
// smallest gap between two of its times (10 ms when it has one time only). A track's row
// (objects.csv) describes the period that ends at its t_us; it is compared with the truth of the
// period holding that period's middle (t_us - period / 2). In each truth period the objects
// present and the confirmed tracks there are matched one to one, greedily by box IoU (highest
// first), a pair counting only at IoU >= 0.5. Then:
//
// - per object: its periods present, those matched (success rate = matched / present), the
//   others its misses, and its identity switches: periods where it is matched to another track
//   than the last time it was matched;
// - false tracks: distinct confirmed track ids never matched to any object.

#include <cstdint>
#include <vector>

#include "events/ground_truth.hpp"
#include "events/object_track.hpp"

namespace imd {

// One true object in one period.
struct ObjectPeriodMatch {
  std::int64_t t = 0;          // µs: the truth period's start (its box's time)
  std::uint32_t object = 0;    // the true object
  std::uint32_t track = 0;     // the confirmed track matched to it, 0 for none (a miss)
  double iou = 0;              // of the two boxes (0 for a miss)
  bool identity_switch = false;  // matched to another track than the last time it was matched
};

struct ObjectMatchSummary {
  std::uint32_t object = 0;
  std::uint64_t present_periods = 0, matched_periods = 0, misses = 0, identity_switches = 0;
  double success_rate = 0;  // matched_periods / present_periods
};

struct ObjectMatching {
  std::int64_t period_us = 0;               // the truth's period
  std::vector<ObjectPeriodMatch> periods;   // every true object's every period, in time order
  std::vector<ObjectMatchSummary> objects;  // per true object, by id
  std::uint64_t present_periods = 0, matched_periods = 0, misses = 0, identity_switches = 0;
  double success_rate = 0;                  // matched / present over every object
  std::uint64_t confirmed_tracks = 0;       // distinct track ids ever confirmed
  std::vector<std::uint32_t> false_tracks;  // of those, the ids never matched, ascending
  // The track matched to `object` in its latest matched period that starts in [from, to), or 0.
  std::uint32_t track_for(std::uint32_t object, std::int64_t from, std::int64_t to) const;
};

// Throws std::invalid_argument if min_iou is not in (0, 1]. `truth` in time order (as
// read_object_boxes gives it), `tracks` in time order (as read_object_tracks gives them).
ObjectMatching match_objects(const std::vector<ObjectBox>& truth, const std::vector<ObjectTrack>& tracks, double min_iou = 0.5);

}  // namespace imd
