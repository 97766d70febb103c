#include "live/live_settings.hpp"

#include <stdexcept>

#include "cli/classifier_options.hpp"
#include "cli/harris_options.hpp"
#include "cli/object_options.hpp"
#include "cli/threads_option.hpp"
#include "cli/time_offset_option.hpp"
#include "cli/tracker_options.hpp"
#include "cli/velocity_options.hpp"

namespace imd {

LiveSettings parse_live_settings(const std::vector<std::string>& args) {
  // The same option helpers as imd run's (cli/run_command.cpp), on an app of their own.
  CLI::App app("imd live labeller");
  LiveSettings s;
  std::string backend = "auto", velocity = "auto", overlap = "on", time_offset;
  cli::HarrisArgs harris;
  cli::TrackerArgs tracker;
  cli::ClassifierArgs classifier;
  cli::ObjectArgs objects;
  app.add_option("--model", s.model, "a model folder from imd train")->required();
  app.add_option("--backend", backend, "corner stage: auto, vulkan or cpu")->check(CLI::IsMember({"auto", "vulkan", "cpu"}));
  cli::add_threads_option(app, s.threads);
  app.add_option("--overlap", overlap, "on, auto or off")->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--batch", s.batch, "events per Vulkan batch")->check(CLI::Range(std::size_t{1}, std::size_t{65535} * 64));
  app.add_option("--max-wait", s.max_wait_s, "longest an event waits for the motion log, s of event time")->check(CLI::Range(0.0, 3600.0));
  app.add_option("--latency-budget", s.latency_budget_s, "shed work past this latency from a packet's arrival, s; 0: never")
      ->check(CLI::Range(0.0, 10.0));
  cli::add_classifier_options(app, classifier);
  cli::add_object_options(app, objects);
  cli::add_velocity_options(app, velocity, s.estimator);
  cli::add_time_offset_option(app, time_offset);
  cli::add_tracker_options(app, tracker);
  cli::add_harris_options(app, harris);
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    app.parse(reversed);  // words it does not know throw
    s.backend = vk::parse_corner_backend(backend);
    s.overlap = overlap != "off";
    s.velocity = parse_velocity_source(velocity);
    s.estimator.validate();
    s.time_offset_us = cli::parse_time_offset_us(time_offset);
    s.harris = harris.resolved();
    s.tracker = tracker.resolved(harris.paper());
    s.classifier = classifier.resolved(harris.paper());
    if (objects.enabled(harris.paper())) s.objects = objects.parameters;
    s.object_pixel_sizes_given = objects.pixel_sizes_given();
  } catch (const CLI::Error& e) {
    throw std::invalid_argument(std::string("live labeller options: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("live labeller options: ") + e.what());
  }
  return s;
}

}  // namespace imd
