#pragma once
// The object stage's parameters, with imd's defaults (chosen on the tuning seeds: docs/method.md).

#include "events/sensor_geometry.hpp"
#include "objects/normal_flow.hpp"

namespace imd {

// Which of the object stage's sizes in pixels a user set (ObjectParameters::scaled_to keeps those).
struct ObjectPixelSizesGiven {
  bool cell = false;    // --cell
  bool gate = false;    // --gate
  bool growth = false;  // --max-growth
};

struct ObjectParameters {
  NormalFlowParameters normal_flow;
  // An event is evidence of independent motion when its normal flow departs from the ego-motion
  // prediction projected on the same direction by at least z_threshold standard deviations
  // (the prediction's covariance along the direction plus sigma_px_s²).
  double z_threshold = 2.2;
  double sigma_px_s = 10;
  // A normal flow faster than this is no evidence: a flat surface is a whole region firing at
  // once (a flickering lamp), not motion.
  double max_normal_speed_px_s = 3000;
  // Evidence an independent flow event adds at its pixel, in events (the corner labels' vote).
  double flow_label_weight = 0;
  // Support is counted on a grid of cells this wide, over the cells within support_radius_cells
  // of a cell and the last window_s, in bins of bin_s.
  int cell_px = 8;
  int support_radius_cells = 2;
  double window_s = 0.03;
  double bin_s = 0.005;
  // A cell is part of a moving object when its neighbourhood holds at least min_support evidence
  // events, at least min_fraction of its events, and the cell itself at least min_cell_evidence.
  double min_support = 40;
  double min_fraction = 0.1;
  double min_cell_evidence = 1;
  // A confirmed track's events are those in its blobs' cells (false) or anywhere in their
  // bounding boxes (true: the object's inner, textureless or slower parts too).
  bool fill_boxes = true;
  // Every refresh_s the cells are regrouped into blobs and the tracks updated.
  double refresh_s = 0.002;
  // A track is confirmed once supported for confirm_s with no gap longer than gap_s; a confirmed
  // track without support coasts (lost) for coast_s, then ends.
  double confirm_s = 0.02;
  // and once at least this many independent flow events (the corner level's precise labels)
  // have fallen in its cells within the last confirm_flow_window_s: stray evidence on the
  // background lasts too, the corner labels rarely.
  int confirm_flow_events = 3;
  double confirm_flow_window_s = 0.05;
  // A confirmed track whose cells have had no independent flow event for this long is lost (a
  // paused object's region, or a blob that has drifted onto the background).
  double hold_s = 0.05;
  double gap_s = 0.006;
  double coast_s = 0.05;
  // A track confirmed mostly where a confirmed track ended within this long takes its id (an
  // object that paused); its tentative rows had another.
  double reidentify_s = 1.5;
  // A track's box grows by at most this (beyond the gate) as blobs join it.
  double max_growth_px_s = 200;
  // A blob joins a track whose predicted box, grown by this margin, it overlaps.
  int gate_px = 8;
  // An event is labelled this long after it, by the tracks then (bounded delay for labels that
  // see the support after them too).
  double label_delay_s = 0.03;
  // objects.csv's period.
  double report_s = 0.01;

  // Throws std::invalid_argument naming the first impossible parameter.
  void validate() const;
  // The sizes in pixels above (cell_px, gate_px, max_growth_px_s) are set for the 304-pixel-wide
  // ATIS. A sensor k times as wide with the same field of view sees objects k times as many
  // pixels across, so these become k times as large, k = round(width / 304) and at least 1 (a
  // DAVIS 346 or a 240-wide DVS keeps them). Each of the three that `given` marks stays as set.
  ObjectParameters scaled_to(SensorGeometry geometry, ObjectPixelSizesGiven given = {}) const;
};

}  // namespace imd
