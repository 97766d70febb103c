#include "node_core/node_parameters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace imd {

const std::vector<OptionParameter> kOptionParameters{
    {"model", "--model"},     {"threshold", "--threshold"}, {"objects", "--objects"}, {"velocity", "--velocity"},
    {"backend", "--backend"}, {"threads", "--threads"},     {"preset", "--preset"},   {"max_wait", "--max-wait"},
    {"time_offset", "--time-offset"}, {"latency_budget", "--latency-budget"}};

std::vector<std::string> live_arguments(const ParameterLookup& lookup) {
  std::vector<std::string> args;
  for (const OptionParameter& p : kOptionParameters)
    if (const auto v = lookup(p.name)) {
      args.push_back(p.option);
      args.push_back(*v);
    }
  if (const auto more = lookup("options")) {
    std::istringstream words(*more);
    for (std::string w; words >> w;) args.push_back(w);
  }
  return args;
}

namespace {

double number(const ParameterLookup& lookup, const std::string& name, double fallback, double low) {
  const auto v = lookup(name);
  if (!v) return fallback;
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(*v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v->size() || !std::isfinite(x) || x < low)
    throw std::invalid_argument("parameter " + name + " = \"" + *v + "\": expected a number >= " + std::to_string(low));
  return x;
}

}  // namespace

NodeParameters node_parameters(const ParameterLookup& lookup) {
  NodeParameters p;
  const auto text = [&](const std::string& name, std::string& field) {
    if (const auto v = lookup(name)) field = *v;
  };
  text("events_topic", p.events_topic);
  text("imu_topic", p.imu_topic);
  text("joints_topic", p.joints_topic);
  text("frame_id", p.frame_id);
  const double width = number(lookup, "width", 0, 0), height = number(lookup, "height", 0, 0);
  if ((width > 0) != (height > 0)) throw std::invalid_argument("parameters width and height: give both, or neither");
  if (width > 65536 || height > 65536 || width != std::floor(width) || height != std::floor(height))
    throw std::invalid_argument("parameters width and height: whole numbers of pixels up to 65536");
  p.width = static_cast<std::uint32_t>(width);
  p.height = static_cast<std::uint32_t>(height);
  p.flush_after_s = number(lookup, "flush_after", p.flush_after_s, 0);
  p.status_period_s = number(lookup, "status_period", p.status_period_s, 0.001);
  p.marker_scale = number(lookup, "marker_scale", p.marker_scale, 1e-9);
  const double queue = number(lookup, "queue_size", p.queue_size, 1);
  if (queue != std::floor(queue) || queue > 1e7) throw std::invalid_argument("parameter queue_size: a whole number of messages");
  p.queue_size = static_cast<int>(queue);
  return p;
}

}  // namespace imd
