// imd render REC: event frames as PNG, so that a person can look at a recording; with
// --labelled, the pipeline's output over them (the paper's Fig. 6): events black, flow events
// blue, those labelled independent motion red, each cluster's velocity an arrow.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "cli/bag_topic_options.hpp"
#include "cli/commands.hpp"
#include "cli/option_values.hpp"
#include "cli/progress.hpp"
#include "cli/read_options.hpp"
#include "cli/reorder_window_option.hpp"
#include "eval/frame_canvas.hpp"
#include "events/stream_slicer.hpp"
#include "io/atomic_output.hpp"
#include "io/event_array_format.hpp"
#include "io/object_tracks_file.hpp"
#include "io/output_folder.hpp"
#include "io/png_file.hpp"
#include "io/recording.hpp"

namespace imd::cli {

namespace {

struct RenderArgs {
  std::string recording, out, labelled, event_labels, objects, window = "10ms", events_topic;
  std::int64_t reorder_window_us = kDefaultReorderWindowUs;
  double arrow_seconds = 0.2;
  unsigned every = 1;
  unsigned max_frames = 0;
  unsigned scale = 2;
  bool quiet = false;
};

// Background white; ON blue, OFF red; events the ground truth gives to the object green (ON)
// and orange (OFF). Over labelled output: events black, ego-motion blue, independent red.
constexpr Colour kBackground{255, 255, 255}, kOn{30, 80, 220}, kOff{210, 40, 40}, kObjectOn{0, 170, 60},
    kObjectOff{245, 150, 0}, kEvent{40, 40, 40}, kEgoMotion{30, 90, 230}, kIndependent{230, 20, 20},
    kIndependentEvent{220, 0, 200}, kObjectBox{110, 0, 170};

// The labelled events of one frame's time window, read alongside the frames.
class LabelledWindows {
 public:
  explicit LabelledWindows(const std::string& path) : reader_(path) {}
  // The labelled events before t_end, after those of the previous call.
  const std::vector<LabelledEvent>& until(std::int64_t t_end) {
    window_.clear();
    while (true) {
      if (next_ == count_) {
        count_ = reader_.read(block_);
        next_ = 0;
        if (count_ == 0) return window_;
      }
      if (block_[next_].flow.event.t >= t_end) return window_;
      window_.push_back(block_[next_++]);
    }
  }

 private:
  EventArrayReader<LabelledEvent> reader_;
  std::vector<LabelledEvent> block_ = std::vector<LabelledEvent>(1 << 14), window_;
  std::size_t next_ = 0, count_ = 0;
};

void run_render(const RenderArgs& a) {
  OutputFolder folder(a.out, "frames.json");
  const RecordingPaths rec{a.recording, {a.events_topic, {}, {}}, a.reorder_window_us};
  auto stream = open_recording_events(rec);
  std::unique_ptr<EventArrayReader<EventLabel>> labels;
  if (std::filesystem::is_directory(a.recording) && std::filesystem::exists(rec.labels()))
    labels = std::make_unique<EventArrayReader<EventLabel>>(rec.labels());
  const std::int64_t window = parse_duration_us(a.window);
  const SensorGeometry g = stream->info().geometry;
  std::unique_ptr<LabelledWindows> labelled;
  if (!a.labelled.empty()) labelled = std::make_unique<LabelledWindows>(a.labelled);
  std::unique_ptr<EventArrayReader<EventLabel>> event_labels;
  if (!a.event_labels.empty()) event_labels = std::make_unique<EventArrayReader<EventLabel>>(a.event_labels);
  // objects.csv's confirmed rows, drawn in the frame whose window holds their period's end.
  std::vector<ObjectTrack> tracks;
  if (!a.objects.empty()) tracks = read_object_tracks(a.objects);
  std::erase_if(tracks, [](const ObjectTrack& r) { return r.state != TrackState::confirmed; });
  std::size_t next_track = 0;
  std::vector<EventLabel> slice_event_labels;
  FrameCanvas canvas(static_cast<int>(g.width), static_cast<int>(g.height), static_cast<int>(a.scale));
  StreamSlicer slicer(*stream);
  EventBuffer slice;
  std::vector<EventLabel> slice_labels;
  std::unordered_map<std::uint32_t, const LabelledEvent*> newest_of_cluster;
  nlohmann::json frames = nlohmann::json::array();
  Progress progress("render", a.quiet);
  std::uint64_t done = 0;
  for (unsigned k = 0; slicer.next_by_time(window, slice); ++k) {
    if (labels) {
      slice_labels.resize(slice.size());
      if (labels->read(slice_labels) != slice.size())
        throw std::runtime_error(rec.labels() + ": fewer labels than events");
    }
    if (event_labels) {
      slice_event_labels.resize(slice.size());
      if (event_labels->read(slice_event_labels) != slice.size())
        throw std::runtime_error(a.event_labels + ": fewer labels than events (not from this recording?)");
    }
    done += slice.size();
    progress.update(done, stream->fraction_done());
    const std::int64_t t_start = slicer.last_window_start();
    const std::vector<LabelledEvent>* flow = labelled ? &labelled->until(t_start + window) : nullptr;
    const std::size_t first_track = next_track;
    while (next_track < tracks.size() && tracks[next_track].t <= t_start + window) ++next_track;
    if (k % a.every != 0) continue;
    canvas.clear(kBackground);
    std::size_t object_events = 0, independent_events = 0;
    for (std::size_t i = 0; i < slice.size(); ++i) {
      const Event& e = slice[i];
      const bool object = labels && slice_labels[i] == EventLabel::object;
      object_events += object;
      if (event_labels && slice_event_labels[i] == EventLabel::object) canvas.pixel(e.x, e.y, kIndependentEvent);
      else canvas.pixel(e.x, e.y, flow || event_labels ? kEvent : object ? (e.p ? kObjectOn : kObjectOff) : (e.p ? kOn : kOff));
    }
    nlohmann::json frame = {{"t_start_us", t_start}, {"t_end_us", t_start + window}, {"events", slice.size()}, {"object_events", object_events}};
    if (flow) {
      newest_of_cluster.clear();
      for (const LabelledEvent& l : *flow) {
        canvas.dot(l.flow.event.x, l.flow.event.y, l.independent ? 1 : 0, l.independent ? kIndependent : kEgoMotion);
        independent_events += l.independent;
        newest_of_cluster[l.flow.cluster] = &l;
      }
      for (const auto& [cluster, l] : newest_of_cluster) {
        const double x = l->flow.event.x, y = l->flow.event.y;
        canvas.arrow(x, y, x + l->flow.vx * a.arrow_seconds, y + l->flow.vy * a.arrow_seconds, l->independent ? kIndependent : kEgoMotion);
      }
      frame["flow_events"] = flow->size();
      frame["independent_events"] = independent_events;
      frame["clusters"] = newest_of_cluster.size();
    }
    nlohmann::json drawn = nlohmann::json::array();
    for (std::size_t i = first_track; i < next_track; ++i) {
      const ObjectTrack& r = tracks[i];
      if (r.t <= t_start) continue;
      canvas.rectangle(r.x_min, r.y_min, r.x_max, r.y_max, kObjectBox);
      canvas.number(r.x_min, std::max(0, r.y_min - 7), r.id, kObjectBox);
      drawn.push_back({{"id", r.id}, {"t_us", r.t}, {"box", {r.x_min, r.y_min, r.x_max, r.y_max}}, {"vx", r.vx}, {"vy", r.vy}});
    }
    if (!a.objects.empty()) frame["objects"] = drawn;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05u.png", k);
    write_png_rgb(folder.file(name), canvas.width(), canvas.height(), canvas.rgb());
    frame["file"] = name;
    frames.push_back(frame);
    if (a.max_frames > 0 && frames.size() >= a.max_frames) break;
  }
  progress.finish();
  const nlohmann::json index = {{"recording", a.recording},
                                {"window_us", window},
                                {"labelled", a.labelled},
                                {"colours", labelled ? nlohmann::json{{"background", "white"}, {"events", "black"}, {"ego_motion", "blue"},
                                                                      {"independent", "red"}, {"velocity", "arrows, px/s x arrow_seconds"}}
                                                     : nlohmann::json{{"background", "white"}, {"on", "blue"}, {"off", "red"},
                                                                      {"object_on", "green"}, {"object_off", "orange"}}},
                                {"arrow_seconds", a.arrow_seconds},
                                {"frames", frames}};
  write_file_atomically(folder.file("frames.json"), index.dump(2) + "\n");
  folder.commit();
  if (!a.quiet) std::fprintf(stderr, "imd render: %zu frames in %s\n", frames.size(), a.out.c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub = app.add_subcommand("render", "event frames as PNG: ON blue, OFF red; with a simulator's labels, "
                                               "object events green (ON) and orange (OFF); with --labelled, the pipeline's labels");
  sub->add_option("REC", args->recording, "recording folder (or an event file, or a ROS bag)")->required()->check(CLI::ExistingPath);
  add_events_topic_option(*sub, args->events_topic);
  add_reorder_window_option(*sub, args->reorder_window_us);
  sub->add_option("--out", args->out, "folder for frame_NNNNN.png and frames.json")->required();
  sub->add_option("--labelled", args->labelled, "labelled flow events of this recording (from imd run) drawn over the events")
      ->check(CLI::ExistingFile);
  sub->add_option("--event-labels", args->event_labels,
                  "every event's label (event_labels.imdarr from imd run): independent events drawn magenta, the others black")
      ->check(CLI::ExistingFile);
  sub->add_option("--objects", args->objects, "objects.csv from imd run: each confirmed object's box and id drawn in purple")
      ->check(CLI::ExistingFile);
  sub->add_option("--arrow-seconds", args->arrow_seconds, "velocity arrows show the motion over this time, s")
      ->check(number_within(0.001, 10, "s"));
  add_duration_option(*sub, "--window", args->window, "time per frame (10ms, 350ms, 2000us)", 100, 3600LL * 1000000);
  sub->add_option("--every", args->every, "write every Nth frame only")->check(integer_within(1, 1e6));
  sub->add_option("--max-frames", args->max_frames, "stop after this many frames (0: all)")->check(integer_within(0, 1e9));
  sub->add_option("--scale", args->scale, "pixels per sensor pixel")->check(integer_within(1, 8));
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_render(*args); });
}

}  // namespace imd::cli
