#include "cli/object_options.hpp"

#include "cli/given_option.hpp"
#include "cli/option_values.hpp"

namespace imd::cli {

bool ObjectArgs::enabled(bool paper) const {
  parameters.validate();
  return mode == "on" || (mode == "auto" && !paper);
}

ObjectPixelSizesGiven ObjectArgs::pixel_sizes_given() const {
  return {given(sub, "--cell"), given(sub, "--gate"), given(sub, "--max-growth")};
}

void add_object_options(CLI::App& sub, ObjectArgs& a) {
  a.sub = &sub;
  ObjectParameters& p = a.parameters;
  sub.add_option("--objects", a.mode,
                 "every event labelled and the moving objects tracked (event_labels.imdarr, event_objects.imdarr, objects.csv): "
                 "auto (default: on, off with --preset paper), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  sub.add_option("--evidence-z", p.z_threshold,
                 "an event is evidence of independent motion when its normal flow departs from the prediction by this many "
                 "standard deviations")
      ->check(number_within(0.001, 1000));
  sub.add_option("--evidence-sigma", p.sigma_px_s, "the normal flow's own noise in that test, px/s")
      ->check(number_within(0, 1e6, "px/s"));
  sub.add_option("--evidence-max-speed", p.max_normal_speed_px_s, "faster normal flows are no evidence (a flickering region), px/s")
      ->check(number_within(0.001, 1e9, "px/s"));
  sub.add_option("--evidence-span", p.normal_flow.span_s, "neighbour timestamps fitted for the normal flow, s back")
      ->check(number_within(1e-6, 10, "s"));
  sub.add_option("--burst-gap", p.normal_flow.burst_gap_s, "a pixel's events closer than this are one burst, whose first the normal flow keeps, s")
      ->check(number_within(0, 10, "s"));
  sub.add_option("--evidence-neighbours", p.normal_flow.min_neighbours,
                 "an event enters the local surface only when at least this many of its 8 neighbours fired within --evidence-correlation "
                 "(background activity fires alone)")
      ->check(integer_within(0, 8));
  sub.add_option("--evidence-correlation", p.normal_flow.correlation_s, "s")
      ->check(number_within(1e-6, 10, "s"));
  sub.add_option("--flow-label-weight", p.flow_label_weight, "evidence an independent flow event adds, in events")
      ->check(number_within(0, 1e6));
  sub.add_option("--fill-boxes", p.fill_boxes, "a confirmed track's events: all in its blobs' boxes (true, default) or in its cells");
  sub.add_option("--cell", p.cell_px, "the support grid's cell, px (default 8 on a sensor up to 455 px wide, k times that on one about k times 304 px wide: 16 at 640, 32 at 1280)")
      ->check(integer_within(1, 256));
  sub.add_option("--support-radius", p.support_radius_cells, "cells around a cell counted in its support")
      ->check(integer_within(0, 64));
  sub.add_option("--support-window", p.window_s, "evidence counted over this much time, s")
      ->check(number_within(0.005, 5, "s"));
  sub.add_option("--support-events", p.min_support, "evidence events a cell's neighbourhood needs to be part of an object")
      ->check(number_within(0, 1e9));
  sub.add_option("--support-fraction", p.min_fraction, "and the fraction of its events they must be")
      ->check(number_within(0, 1));
  sub.add_option("--cell-evidence", p.min_cell_evidence, "and the cell's own evidence events")
      ->check(number_within(0, 1e9));
  sub.add_option("--confirm", p.confirm_s, "a track is confirmed after this long supported, s")
      ->check(number_within(0, 3600, "s"));
  sub.add_option("--confirm-flow", p.confirm_flow_events, "and once this many independent flow events fell in it (0: none needed)")
      ->check(integer_within(0, 1000));
  sub.add_option("--confirm-flow-window", p.confirm_flow_window_s, "within this long, s")
      ->check(number_within(1e-6, 3600, "s"));
  sub.add_option("--hold", p.hold_s, "a confirmed track is lost after this long without an independent flow event in it, s")
      ->check(number_within(1e-6, 3600, "s"));
  sub.add_option("--reidentify", p.reidentify_s, "a new object where a confirmed one ended within this long takes its id, s")
      ->check(number_within(0, 3600, "s"));
  sub.add_option("--gap", p.gap_s, "support gaps a track bridges, s")
      ->check(number_within(0, 3600, "s"));
  sub.add_option("--coast", p.coast_s, "a confirmed track without support ends after this long, s")
      ->check(number_within(0, 3600, "s"));
  sub.add_option("--max-growth", p.max_growth_px_s, "a track's box grows by at most this beyond the gate, px/s (default 200 per 304 px of sensor width, as --cell)")
      ->check(number_within(0, 1e6, "px/s"));
  sub.add_option("--gate", p.gate_px, "a blob joins a track whose predicted box grown by this much it overlaps, px (default 8 per 304 px of sensor width, as --cell)")
      ->check(integer_within(0, 10000));
  sub.add_option("--label-delay", p.label_delay_s, "each event is labelled this long after it, by the tracks then, s")
      ->check(number_within(0, 10, "s"));
  sub.add_option("--report-period", p.report_s, "objects.csv's period, s")
      ->check(number_within(0.001, 3600, "s"));
}

}  // namespace imd::cli
