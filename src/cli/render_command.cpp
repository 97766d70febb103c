// imd render REC: event frames as PNG, so that a person can look at a recording.

#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "cli/read_options.hpp"
#include "events/stream_slicer.hpp"
#include "io/atomic_output.hpp"
#include "io/event_array_format.hpp"
#include "io/png_file.hpp"
#include "io/recording.hpp"

namespace imd::cli {

namespace {

struct RenderArgs {
  std::string recording, out, window = "10ms";
  unsigned every = 1;
  unsigned max_frames = 0;
  unsigned scale = 2;
  bool quiet = false;
};

struct Colour {
  std::uint8_t r, g, b;
};
// Background white; ON blue, OFF red; events the ground truth gives to the object green (ON)
// and orange (OFF).
constexpr Colour kBackground{255, 255, 255}, kOn{30, 80, 220}, kOff{210, 40, 40}, kObjectOn{0, 170, 60},
    kObjectOff{245, 150, 0};

void run_render(const RenderArgs& a) {
  const RecordingPaths rec{a.recording};
  const std::string events_path = std::filesystem::is_directory(a.recording) ? rec.events() : a.recording;
  auto stream = open_event_reader(events_path);
  std::unique_ptr<EventArrayReader<EventLabel>> labels;
  if (std::filesystem::is_directory(a.recording) && std::filesystem::exists(rec.labels()))
    labels = std::make_unique<EventArrayReader<EventLabel>>(rec.labels());
  const std::int64_t window = parse_duration_us(a.window);
  if (window <= 0) throw std::invalid_argument("--window must be positive");
  std::filesystem::create_directories(a.out);
  const SensorGeometry g = stream->info().geometry;
  const int w = static_cast<int>(g.width * a.scale), h = static_cast<int>(g.height * a.scale);
  StreamSlicer slicer(*stream);
  EventBuffer slice;
  std::vector<EventLabel> slice_labels;
  std::vector<std::uint8_t> rgb;
  nlohmann::json frames = nlohmann::json::array();
  Progress progress("render", a.quiet);
  std::uint64_t done = 0;
  for (unsigned k = 0; slicer.next_by_time(window, slice); ++k) {
    if (labels) {
      slice_labels.resize(slice.size());
      if (labels->read(slice_labels) != slice.size())
        throw std::runtime_error(rec.labels() + ": fewer labels than events");
    }
    done += slice.size();
    progress.update(done, stream->fraction_done());
    if (k % a.every != 0) continue;
    rgb.assign(static_cast<std::size_t>(w) * h * 3, 255);
    std::size_t object_events = 0;
    for (std::size_t i = 0; i < slice.size(); ++i) {
      const Event& e = slice[i];
      const bool object = labels && slice_labels[i] == EventLabel::object;
      object_events += object;
      const Colour c = object ? (e.p ? kObjectOn : kObjectOff) : (e.p ? kOn : kOff);
      for (unsigned dy = 0; dy < a.scale; ++dy)
        for (unsigned dx = 0; dx < a.scale; ++dx) {
          const std::size_t p = (static_cast<std::size_t>(e.y * a.scale + dy) * w + e.x * a.scale + dx) * 3;
          rgb[p] = c.r, rgb[p + 1] = c.g, rgb[p + 2] = c.b;
        }
    }
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05u.png", k);
    write_png_rgb(a.out + "/" + name, w, h, rgb);
    frames.push_back({{"file", name}, {"t_start_us", slicer.last_window_start()}, {"t_end_us", slicer.last_window_start() + window},
                      {"events", slice.size()}, {"object_events", object_events}});
    if (a.max_frames > 0 && frames.size() >= a.max_frames) break;
  }
  progress.finish();
  const nlohmann::json index = {{"recording", a.recording},
                                {"window_us", window},
                                {"colours", {{"background", "white"}, {"on", "blue"}, {"off", "red"},
                                             {"object_on", "green"}, {"object_off", "orange"}}},
                                {"frames", frames}};
  AtomicOutput out(a.out + "/frames.json");
  out.write(index.dump(2) + "\n");
  out.commit();
  if (!a.quiet) std::fprintf(stderr, "imd render: %zu frames in %s\n", frames.size(), a.out.c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub = app.add_subcommand("render", "event frames as PNG: ON blue, OFF red; with a simulator's labels, "
                                               "object events green (ON) and orange (OFF)");
  sub->add_option("REC", args->recording, "recording folder (or an event file)")->required()->check(CLI::ExistingPath);
  sub->add_option("--out", args->out, "folder for frame_NNNNN.png and frames.json")->required();
  sub->add_option("--window", args->window, "time per frame (10ms, 350ms, 2000us)");
  sub->add_option("--every", args->every, "write every Nth frame only")->check(CLI::PositiveNumber);
  sub->add_option("--max-frames", args->max_frames, "stop after this many frames (0: all)");
  sub->add_option("--scale", args->scale, "pixels per sensor pixel")->check(CLI::Range(1, 8));
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_render(*args); });
}

}  // namespace imd::cli
