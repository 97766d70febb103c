// The ego-motion-compensated time image (Mitrokhin et al., IROS 2018), the field's usual dense
// baseline, run on a recording as a peer of `imd run`: for each 10 ms window of events, the flow
// the ego-motion model predicts for the robot's velocity warps the events of the span centred on
// the window (120 ms) back to the span's start, and the window's events in the blob where the
// warped events' mean time departs from its neighbourhood's are labelled independent motion
// (time_image.hpp). One label per input event, in input order.
//
//   build/bin/time_image_baseline REC --model MODEL --out DIR [--window 10ms] [--span 120ms] [--threshold 0.28]
//       [--radius 7] [--min-count 3] [--dilate 4] [--min-blob 150] [--max-blobs 1] [--velocity auto] [--quiet]
//
// Writes DIR/event_labels.imdarr (per-event labels, kind 1: 1 independent, 0 not) and
// DIR/run.json (the parameters, the counts, the time taken; per-event precision, recall and F1
// against a simulated recording's labels.imdarr where it has one). Nothing appears under those
// names until it is complete. Exit status 1 on bad input (with a message), 2 on a usage error.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "egomotion/flow_predictor.hpp"
#include "egomotion/velocity_history.hpp"
#include "io/atomic_output.hpp"
#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "io/recording.hpp"
#include "pipeline/recording_velocities.hpp"
#include "time_image.hpp"

namespace {

using namespace imd;

bool progress_shown = false;  // a progress line is open on stderr

struct Args {
  std::string recording, model, out, window = "10ms", span = "120ms", velocity = "auto";
  bench::TimeImageParameters p;
  bool quiet = false;
};

// "10ms", "0.01s", "10000us", "10000" (µs) → µs; throws std::invalid_argument.
std::int64_t parse_duration_us(const std::string& text, const std::string& option) {
  struct Unit {
    const char* suffix;
    double us;
  };
  for (const Unit u : {Unit{"us", 1.0}, Unit{"ms", 1e3}, Unit{"s", 1e6}, Unit{"", 1.0}}) {
    const std::string s = u.suffix;
    if (text.size() <= s.size() || text.compare(text.size() - s.size(), s.size(), s) != 0) continue;
    const std::string number = text.substr(0, text.size() - s.size());
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(number, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != number.size() || !std::isfinite(value)) break;
    return static_cast<std::int64_t>(std::llround(value * u.us));
  }
  throw std::invalid_argument(option + ": \"" + text + "\" is not a duration (e.g. 10ms, 0.01s, 10000us)");
}

// Per-event precision and recall against labels.imdarr, read alongside the events.
class Truth {
 public:
  explicit Truth(const std::string& path) : path_(path), reader_(path) {}
  std::uint64_t count() const { return reader_.count(); }
  void add(std::span<const std::uint8_t> labels) {
    block_.resize(labels.size());
    if (reader_.read(block_) != labels.size()) throw std::runtime_error(path_ + ": ends before the events");
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const bool object = block_[i] == EventLabel::object;
      object_ += object;
      true_positive_ += object && labels[i];
      false_positive_ += !object && labels[i];
    }
  }
  nlohmann::json summary() const {
    const double labelled = static_cast<double>(true_positive_ + false_positive_);
    const double precision = labelled > 0 ? static_cast<double>(true_positive_) / labelled : 0.0;
    const double recall = object_ > 0 ? static_cast<double>(true_positive_) / static_cast<double>(object_) : 0.0;
    return {{"labels", path_},
            {"object_events", object_},
            {"precision", precision},
            {"recall", recall},
            {"f1", precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0.0}};
  }

 private:
  std::string path_;
  EventArrayReader<EventLabel> reader_;
  std::vector<EventLabel> block_;
  std::uint64_t object_ = 0, true_positive_ = 0, false_positive_ = 0;
};

void run(Args a) {
  a.p.window_us = parse_duration_us(a.window, "--window");
  a.p.span_us = parse_duration_us(a.span, "--span");
  a.p.validate();
  const RecordingPaths paths{a.recording};
  const std::unique_ptr<FlowPredictor> model = load_flow_predictor(a.model);
  const RecordingVelocities velocities = recording_velocities(paths, parse_velocity_source(a.velocity), AdaptiveWindowParameters{});
  if (velocities.samples.empty()) throw std::runtime_error(a.recording + ": no velocity samples (" + velocities.source + ")");
  if (static_cast<int>(velocities.samples.front().v.size()) != model->input_dimensions())
    throw std::runtime_error(a.recording + ": " + std::to_string(velocities.samples.front().v.size()) + " velocity values (" +
                             velocities.source + "), the model in " + a.model + " takes " + std::to_string(model->input_dimensions()));
  const std::unique_ptr<EventStream> events = open_event_reader(paths.events());
  const SensorGeometry g = events->info().geometry;
  if (model->report().contains("sensor")) {
    const SensorGeometry trained{model->report()["sensor"].value("width", 0u), model->report()["sensor"].value("height", 0u)};
    if (trained != g)
      throw std::runtime_error(a.model + ": a model of a " + trained.to_string() + " sensor, the events of " + a.recording + " are " +
                               g.to_string());
  }
  std::unique_ptr<Truth> truth;
  if (std::filesystem::exists(paths.labels())) truth = std::make_unique<Truth>(paths.labels());

  bench::TimeImageSegmenter segmenter(g, a.p);
  VelocityHistory history(std::max(2.0, 4.0 * static_cast<double>(a.p.span_us) * 1e-6));
  std::size_t next_sample = 0;
  std::filesystem::create_directories(a.out);
  EventArrayWriter<EventLabel> writer(a.out + "/event_labels.imdarr");
  // The events from the oldest any later span needs on; those before `next` are labelled.
  std::vector<Event> buffer;
  std::size_t next = 0;
  std::vector<std::uint8_t> labels;
  std::uint64_t total = 0, independent = 0, windows = 0;
  const std::int64_t w = a.p.window_us, lead = (a.p.span_us - w) / 2;  // a span reaches `lead` µs before its window
  // Labels every window whose span has all its events (all of them at the end), each with the
  // flow for the robot's velocity averaged over its span.
  const auto label_windows = [&](bool end, std::int64_t newest) {
    while (next < buffer.size()) {
      // The window of the oldest unlabelled event, on the grid of multiples of the window (imd eval's).
      const std::int64_t t = buffer[next].t;
      const std::int64_t t0 = t - ((t % w) + w) % w, t1 = t0 + w;
      const std::int64_t s0 = t0 - lead, s1 = s0 + a.p.span_us;
      if (!end && newest < s1) return;
      while (next_sample < velocities.samples.size() && velocities.samples[next_sample].t <= s1) history.push(velocities.samples[next_sample++]);
      if (history.empty()) history.push(velocities.samples.front());  // before the first sample the first holds
      const auto by_time = [](const Event& e, std::int64_t x) { return e.t < x; };
      const auto first = static_cast<std::size_t>(std::lower_bound(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(next), s0, by_time) - buffer.begin());
      const auto last = static_cast<std::size_t>(std::lower_bound(buffer.begin() + static_cast<std::ptrdiff_t>(next), buffer.end(), s1, by_time) - buffer.begin());
      const auto stop = static_cast<std::size_t>(std::lower_bound(buffer.begin() + static_cast<std::ptrdiff_t>(next), buffer.end(), t1, by_time) - buffer.begin());
      segmenter.build(std::span<const Event>(buffer).subspan(first, last - first), s0, model->field(history.average(s0, s1)));
      labels.resize(stop - next);
      for (std::size_t i = next; i < stop; ++i) independent += labels[i - next] = segmenter.label(i - first);
      if (truth) truth->add(labels);
      writer.write(std::span<const EventLabel>(reinterpret_cast<const EventLabel*>(labels.data()), labels.size()));
      next = stop;
      ++windows;
      // Events before the next window's span are needed no more (they are all labelled).
      const auto keep = std::lower_bound(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(next), s0 + w, by_time);
      if (keep - buffer.begin() > static_cast<std::ptrdiff_t>(buffer.size() / 2)) {
        next -= static_cast<std::size_t>(keep - buffer.begin());
        buffer.erase(buffer.begin(), keep);
      }
    }
  };
  const auto start = std::chrono::steady_clock::now();
  const bool show_progress = !a.quiet && isatty(STDERR_FILENO);  // progress on a terminal only
  auto last_progress = start;
  std::vector<Event> block(1 << 16);
  while (const std::size_t n = events->read(block)) {
    for (std::size_t i = 0; i < n; ++i) {
      label_windows(false, block[i].t);
      buffer.push_back(block[i]);
    }
    total += n;
    if (show_progress && std::chrono::steady_clock::now() - last_progress > std::chrono::milliseconds(200)) {
      last_progress = std::chrono::steady_clock::now();
      std::fprintf(stderr, "\rtime_image_baseline: %5.1f %%", 100 * events->fraction_done());
      progress_shown = true;
    }
  }
  label_windows(true, 0);
  if (truth && truth->count() != total)
    throw std::runtime_error(paths.labels() + ": " + std::to_string(truth->count()) + " labels for " + std::to_string(total) + " events");
  writer.commit();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json j = {{"program", "time_image_baseline"},
                      {"method", "ego-motion-compensated time image (Mitrokhin et al., IROS 2018), flow from the ego-motion model"},
                      {"recording", a.recording},
                      {"model", a.model},
                      {"model_kind", model->kind()},
                      {"velocity_source", velocities.source},
                      {"labels", a.out + "/event_labels.imdarr"},
                      {"parameters",
                       {{"window_us", a.p.window_us},
                        {"span_us", a.p.span_us},
                        {"threshold", a.p.threshold},
                        {"radius", a.p.radius},
                        {"min_count", a.p.min_count},
                        {"dilate", a.p.dilate},
                        {"min_blob", a.p.min_blob},
                        {"max_blobs", a.p.max_blobs}}},
                      {"events", total},
                      {"independent_events", independent},
                      {"windows", windows},
                      {"windows_with_blob", segmenter.images_with_blob()},
                      {"seconds", seconds},
                      {"mev_per_s", static_cast<double>(total) / std::max(seconds, 1e-9) / 1e6}};
  if (truth) j["truth"] = truth->summary();
  write_file_atomically(a.out + "/run.json", j.dump(2) + "\n");
  if (!a.quiet) {
    std::fprintf(stderr, "%stime_image_baseline: %llu events, %llu labelled independent in %llu of %llu windows; %.2f M ev/s\n",
                 progress_shown ? "\r" : "", static_cast<unsigned long long>(total), static_cast<unsigned long long>(independent),
                 static_cast<unsigned long long>(segmenter.images_with_blob()), static_cast<unsigned long long>(windows),
                 j["mev_per_s"].get<double>());
    if (truth)
      std::fprintf(stderr, "  per event: precision %.1f %%, recall %.1f %%, F1 %.3f\n", 100 * j["truth"]["precision"].get<double>(),
                   100 * j["truth"]["recall"].get<double>(), j["truth"]["f1"].get<double>());
    std::fprintf(stderr, "  wrote %s/event_labels.imdarr and %s/run.json\n", a.out.c_str(), a.out.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"time_image_baseline: the ego-motion-compensated time image (Mitrokhin et al., IROS 2018) on a recording,\n"
               "with the ego-motion flow from an `imd train` model; labels every event independent (1) or not (0)"};
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("time_image_baseline: usage error: ") + e.what() + " (--help lists the options)\n";
  });
  Args a;
  app.add_option("REC", a.recording, "a recording folder: events plus joints.txt or imu.txt")->required()->check(CLI::ExistingDirectory);
  app.add_option("--model", a.model, "a model folder from imd train (the ego-motion flow)")->required();
  app.add_option("--out", a.out, "folder for event_labels.imdarr (one label per event) and run.json")->required();
  app.add_option("--window", a.window, "events are labelled this long a window at a time (10ms, 0.01s, 10000us)")->capture_default_str();
  app.add_option("--span", a.span, "each window from the time image of this long a span centred on it (at least --window)")->capture_default_str();
  app.add_option("--threshold", a.p.threshold, "|rho| by which a pixel's mean time departs from its neighbourhood's, as a fraction of the span")->capture_default_str();
  app.add_option("--radius", a.p.radius, "r: the neighbourhood is (2r+1)^2 pixels")->capture_default_str();
  app.add_option("--min-count", a.p.min_count, "events a pixel needs to take part")->capture_default_str();
  app.add_option("--dilate", a.p.dilate, "candidates this near join one blob, px")->capture_default_str();
  app.add_option("--min-blob", a.p.min_blob, "candidate pixels a kept blob has at least")->capture_default_str();
  app.add_option("--max-blobs", a.p.max_blobs, "blobs kept per time image, the largest first")->capture_default_str();
  app.add_option("--velocity", a.velocity, "velocity source: auto (encoders if present), encoders or gyro")
      ->check(CLI::IsMember({"auto", "encoders", "gyro"}));
  app.add_flag("--quiet", a.quiet, "no progress or summary on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  try {
    run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%stime_image_baseline: error: %s\n", progress_shown ? "\n" : "", e.what());
    return 1;
  }
  return 0;
}
