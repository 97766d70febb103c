#include "node_core/live_node_core.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <map>
#include <span>
#include <stdexcept>

#include "io/format_error.hpp"
#include "live/live_labeller.hpp"
#include "node_core/message_feeder.hpp"

namespace imd {

namespace {

// Little-endian, whatever the host (the cloud says is_bigendian = false).
template <typename T>
void put(std::uint8_t* at, T value) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  std::memcpy(at, bytes, sizeof(T));
}

}  // namespace

void NodeOutput::clear() {
  points = object_rows = 0;
  stamp_us = 0;
  point_data.clear();
  objects.clear();
  displayed.clear();
}

struct LiveNodeCore::Output {
  LiveOutput live;
};

LiveNodeCore::LiveNodeCore(const ParameterLookup& lookup)
    : parameters_(node_parameters(lookup)),
      labeller_(std::make_unique<LiveLabeller>(parse_live_settings(live_arguments(lookup)))),
      output_(std::make_unique<Output>()), last_input_(Clock::now()) {
  std::optional<SensorGeometry> geometry;
  if (parameters_.width > 0) geometry = SensorGeometry{parameters_.width, parameters_.height};
  feeder_ = std::make_unique<MessageFeeder>(*labeller_, geometry);
}

LiveNodeCore::~LiveNodeCore() = default;

std::vector<std::string> LiveNodeCore::input_topics() const {
  std::vector<std::string> topics{parameters_.events_topic};
  const VelocitySourceKind velocity = labeller_->settings().velocity;
  if (velocity != VelocitySourceKind::gyro) topics.push_back(parameters_.joints_topic);
  if (velocity != VelocitySourceKind::encoders) topics.push_back(parameters_.imu_topic);
  return topics;
}

const std::string& LiveNodeCore::model() const { return labeller_->settings().model; }
const std::string& LiveNodeCore::backend() const { return labeller_->backend(); }
bool LiveNodeCore::pending() const { return labeller_->pending(); }

bool LiveNodeCore::flush_due(Clock::time_point now) const {
  return parameters_.flush_after_s > 0 && labeller_->pending() && now - last_input_ > std::chrono::duration<double>(parameters_.flush_after_s);
}

FeedResult LiveNodeCore::feed(const std::string& type, const std::uint8_t* data, std::size_t size, bool cdr, const std::string& topic,
                              NodeOutput& out, Clock::time_point arrival) {
  last_input_ = arrival;
  output_->live.clear();
  FeedResult r = FeedResult::dropped;
  try {
    r = feeder_->feed(type, std::span<const std::uint8_t>(data, size), cdr ? MessageEncoding::cdr : MessageEncoding::ros1, topic,
                      output_->live, arrival);
    if (r == FeedResult::dropped) error_ = feeder_->error();
    if (r == FeedResult::unknown_type) error_ = topic + " carries " + type + ", which imd does not read";
  } catch (const FormatError& e) {
    error_ = e.what();
  }
  dropped_ += r == FeedResult::dropped || r == FeedResult::unknown_type;
  restarts_ += r == FeedResult::restarted;
  convert(out);
  return r;
}

void LiveNodeCore::finish(NodeOutput& out) {
  output_->live.clear();
  labeller_->finish(output_->live);
  convert(out);
}

void LiveNodeCore::convert(NodeOutput& out) {
  out.clear();
  const LiveOutput& live = output_->live;
  out.points = static_cast<std::uint32_t>(live.independent.size());
  published_points_ += live.independent.size();
  if (!live.independent.empty()) {
    out.stamp_us = live.independent.front().t;
    out.point_data.assign(live.independent.size() * kIndependentEventPointStep, 0);
    for (std::size_t i = 0; i < live.independent.size(); ++i) {
      const IndependentEvent& e = live.independent[i];
      std::uint8_t* p = out.point_data.data() + i * kIndependentEventPointStep;
      put<double>(p + 0, static_cast<double>(e.t - out.stamp_us) * 1e-6);
      put<std::uint16_t>(p + 8, e.x);
      put<std::uint16_t>(p + 10, e.y);
      put<float>(p + 12, e.distance);
      put<std::uint32_t>(p + 16, e.object);
      put<std::uint8_t>(p + 20, e.p);
    }
  }
  out.object_rows = static_cast<std::uint32_t>(live.objects.size());
  out.objects.reserve(live.objects.size() * kObjectColumns.size());
  std::map<std::uint32_t, const ObjectTrack*> newest;  // rows come in time order: the last one stays
  for (const ObjectTrack& o : live.objects) {
    for (const double v : {static_cast<double>(o.t), static_cast<double>(o.id), static_cast<double>(static_cast<int>(o.state)),
                           static_cast<double>(o.x_min), static_cast<double>(o.y_min), static_cast<double>(o.x_max),
                           static_cast<double>(o.y_max), static_cast<double>(o.cx), static_cast<double>(o.cy), static_cast<double>(o.vx),
                           static_cast<double>(o.vy), static_cast<double>(o.events), static_cast<double>(o.confidence)})
      out.objects.push_back(v);
    newest[o.id] = &o;
  }
  for (const auto& [id, o] : newest)
    if (o->state == TrackState::confirmed) out.displayed.push_back({o->t, o->id, o->x_min, o->y_min, o->x_max, o->y_max, o->cx, o->cy, o->vx, o->vy});
}

NodeStatus LiveNodeCore::status(Clock::time_point now) {
  const LiveStatus s = labeller_->status(now);
  NodeStatus n;
  n.warning = s.events_ahead_of_motion > 0 || s.events_shed > 0 || dropped_ > 0;
  n.message = s.events_received == 0            ? "waiting for events"
              : s.events_ahead_of_motion > 0 ? "some events ran ahead of the motion log (max_wait)"
                                             : "labelling";
  if (s.events_shed > 0) n.message += "; work shed under the latency budget (latency_budget)";
  if (dropped_ > 0) n.message += "; messages dropped, the last: " + error_;
  n.values = {{"input_rate_ev_s", s.input_rate},
              {"processed_rate_ev_s", s.processed_rate},
              {"latency_s", s.latency_s},
              {"latency_mean_s", s.latency_mean_s},
              {"latency_max_s", s.latency_max_s},
              {"events_shed", static_cast<double>(s.events_shed)},
              {"events_shed_whole", static_cast<double>(s.events_shed_whole)},
              {"events_received", static_cast<double>(s.events_received)},
              {"events_processed", static_cast<double>(s.events_processed)},
              {"events_labelled", static_cast<double>(s.events_labelled)},
              {"events_held", static_cast<double>(s.events_held)},
              {"events_ahead_of_motion", static_cast<double>(s.events_ahead_of_motion)},
              {"independent_events", static_cast<double>(published_points_)},
              {"motion_samples", static_cast<double>(s.motion_samples)},
              {"motion_ignored", static_cast<double>(s.motion_ignored)},
              {"newest_event_us", static_cast<double>(s.newest_event_us)},
              {"newest_motion_us", static_cast<double>(s.newest_motion_us)},
              {"streams_finished", static_cast<double>(s.streams)},
              {"restarts", static_cast<double>(restarts_)},
              {"messages", static_cast<double>(feeder_->messages())},
              {"messages_dropped", static_cast<double>(dropped_)}};
  return n;
}

}  // namespace imd
