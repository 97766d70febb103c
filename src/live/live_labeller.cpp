#include "live/live_labeller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "pipeline/source_events.hpp"

namespace imd {

namespace {

constexpr auto kWindow = std::chrono::seconds(1);  // the rates' and latencies' window
// Motion samples that arrive before a stream's first events are kept this far back of the
// newest: far more than any stage looks back (the velocity history keeps 2 s).
constexpr std::int64_t kEarlyMotionUs = 10'000'000;

}  // namespace

LiveLabeller::LiveLabeller(LiveSettings settings)
    : settings_(std::move(settings)), next_model_(load_flow_predictor(settings_.model)),
      input_dimensions_(next_model_->input_dimensions()), source_(settings_.velocity) {
  settings_.estimator.validate();
  if (!(settings_.max_wait_s >= 0) || !std::isfinite(settings_.max_wait_s))
    throw std::invalid_argument("live labeller: the longest wait for motion must be a finite number of seconds >= 0");
}

void LiveLabeller::start_stream(SensorGeometry geometry) {
  vk::CornerBackend b = vk::open_corner_backend(settings_.backend, geometry, settings_.harris, settings_.batch, settings_.threads);
  backend_ = (b.name == "vulkan" ? "vulkan on " + b.device : b.name + " on " + std::to_string(b.threads) + " thread" + (b.threads > 1 ? "s" : "")) +
             ": " + (b.fallback_reason.empty() ? b.reason : "no Vulkan device (" + b.fallback_reason + ")");
  if (!next_model_) next_model_ = load_flow_predictor(settings_.model);
  pipeline_ = std::make_unique<IndependentMotionPipeline>(std::move(b.detector), geometry, settings_.tracker, std::move(next_model_),
                                                          settings_.classifier);
  if (settings_.objects) pipeline_->set_objects(settings_.objects->scaled_to(geometry, settings_.object_pixel_sizes_given));
  // As imd run: overlapped stages, labels handed out with their own packet (never deferred, which
  // would hold a chunk back until the next packet).
  pipeline_->set_overlap(settings_.overlap);
  pipeline_->set_latency_budget(settings_.latency_budget_s);
  geometry_ = geometry;
  for (VelocitySample& v : waiting_velocities_) pipeline_->push_velocity(std::move(v));
  waiting_velocities_.clear();
}

void LiveLabeller::add_events(EventSpan events, SensorGeometry geometry, LiveOutput& out, Clock::time_point arrival) {
  if (events.empty()) return;
  if (pipeline_ && !(geometry.width == geometry_.width && geometry.height == geometry_.height))
    throw std::invalid_argument("live labeller: a " + geometry.to_string() + " packet in a stream from a " + geometry_.to_string() + " sensor");
  std::int64_t last = have_events_ ? status_.newest_event_us : std::numeric_limits<std::int64_t>::min();
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    if (e.t < last)
      throw std::invalid_argument("live labeller: event " + std::to_string(i) + " of the packet at " + std::to_string(e.t) +
                                  " µs, before " + std::to_string(last) + " µs: events must come in time order");
    if (!geometry.contains(e.x, e.y))
      throw std::invalid_argument("live labeller: event " + std::to_string(i) + " at (" + std::to_string(e.x) + ", " + std::to_string(e.y) +
                                  ") outside the " + geometry.to_string() + " sensor");
    last = e.t;
  }
  if (!pipeline_) start_stream(geometry);
  held_.insert(held_.end(), events.begin(), events.end());
  have_events_ = true;
  status_.newest_event_us = last;
  status_.events_received += events.size();
  arrivals_.push_back({status_.events_received, arrival});
  received_marks_.push_back({arrival, static_cast<double>(events.size())});
  release(out, false);
}

void LiveLabeller::add_joints(const JointSample& logged, LiveOutput& out) {
  // On the events' clock, as imd run moves a log (recording_velocities).
  JointSample sample = logged;
  sample.t += settings_.time_offset_us;
  if (source_ == VelocitySourceKind::gyro) {
    ++status_.motion_ignored;
    return;
  }
  if (static_cast<int>(sample.q.size()) != input_dimensions_)
    throw std::invalid_argument("live labeller: a joint sample of " + std::to_string(sample.q.size()) + " angles, the model in " +
                                settings_.model + " takes " + std::to_string(input_dimensions_));
  if (have_motion_ && sample.t <= status_.newest_motion_us)
    throw std::invalid_argument("live labeller: a joint sample at " + std::to_string(sample.t) + " µs does not follow " +
                                std::to_string(status_.newest_motion_us) + " µs");
  if (!estimator_) estimator_.emplace(input_dimensions_, settings_.estimator);
  add_velocity({sample.t, estimator_->add(sample.t, sample.q)}, VelocitySourceKind::encoders, out);
}

void LiveLabeller::add_imu(const ImuSample& logged, LiveOutput& out) {
  ImuSample sample = logged;
  sample.t += settings_.time_offset_us;
  if (source_ == VelocitySourceKind::encoders) {
    ++status_.motion_ignored;
    return;
  }
  if (input_dimensions_ != 3)
    throw std::invalid_argument("live labeller: a gyroscope gives 3 values, the model in " + settings_.model + " takes " +
                                std::to_string(input_dimensions_));
  if (have_motion_ && sample.t <= status_.newest_motion_us)
    throw std::invalid_argument("live labeller: an IMU sample at " + std::to_string(sample.t) + " µs does not follow " +
                                std::to_string(status_.newest_motion_us) + " µs");
  // The same values as imd run's gyro_velocities.
  add_velocity({sample.t, {sample.gyroscope[0], sample.gyroscope[1], sample.gyroscope[2]}}, VelocitySourceKind::gyro, out);
}

void LiveLabeller::add_velocity(VelocitySample v, VelocitySourceKind kind, LiveOutput& out) {
  source_ = kind;  // automatic becomes the first kind that arrives
  have_motion_ = true;
  status_.newest_motion_us = v.t;
  ++status_.motion_samples;
  // A sample older than events already run (they went ahead of the log, max_wait_s) applies
  // from the newest of them on: the stages cannot go back in time.
  if (processed_any_) v.t = std::max(v.t, processed_until_us_);
  if (pipeline_) {
    pipeline_->push_velocity(std::move(v));
  } else {
    waiting_velocities_.push_back(std::move(v));
    while (waiting_velocities_.front().t < status_.newest_motion_us - kEarlyMotionUs) waiting_velocities_.pop_front();
  }
  release(out, false);
}

void LiveLabeller::release(LiveOutput& out, bool everything) {
  if (held_.empty()) return;
  std::size_t n = held_.size();
  if (!everything) {
    const auto ends_at = [&](std::int64_t t) {
      return static_cast<std::size_t>(
          std::upper_bound(held_.begin(), held_.end(), t, [](std::int64_t v, const Event& e) { return v < e.t; }) - held_.begin());
    };
    // Every sample at or before an event's time has arrived once one at or after it has (they
    // come in time order): the pipeline then interleaves them as imd run does.
    const std::size_t covered = have_motion_ ? ends_at(status_.newest_motion_us) : 0;
    const auto wait_us = static_cast<std::int64_t>(std::llround(settings_.max_wait_s * 1e6));
    const std::size_t overdue = ends_at(status_.newest_event_us - wait_us);
    n = std::max(covered, overdue);
    status_.events_ahead_of_motion += n - covered;
  }
  if (n == 0) return;
  processed_any_ = true;
  processed_until_us_ = held_[n - 1].t;
  run(EventSpan(held_.data(), n), out);
  held_.erase(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(n));
}

void LiveLabeller::run(EventSpan events, LiveOutput& out) {
  pipeline_output_.clear();
  // Under a latency budget, the latency runs from the arrival of the oldest packet among these
  // events (without one, the pipeline takes no notice of it).
  const auto oldest = std::find_if(arrivals_.begin(), arrivals_.end(), [&](const Arrival& a) { return a.end > status_.events_processed; });
  pipeline_->process(events, pipeline_output_, oldest != arrivals_.end() ? oldest->at : Clock::now());
  out.shed_events += pipeline_output_.shed_events;
  status_.events_shed += pipeline_output_.shed_events;
  if (pipeline_output_.shed_level == ShedLevel::whole) status_.events_shed_whole += pipeline_output_.shed_events;
  // The object stage labels each event 30 ms later; its flow distance waits for it here.
  if (settings_.objects) {
    const std::uint64_t first = status_.events_processed;
    for_each_source(pipeline_->corner_events(), std::span<const LabelledEvent>(pipeline_output_.flow),
                    [](const LabelledEvent& l) { return l.flow.event; },
                    [&](std::size_t i, const LabelledEvent& l) { distances_.push_back({first + i, l.distance}); });
  }
  status_.events_processed += events.size();
  processed_marks_.push_back({Clock::now(), static_cast<double>(events.size())});
  collect(pipeline_output_, out);
}

void LiveLabeller::collect(PipelineOutput& o, LiveOutput& out) {
  const std::size_t first = out.independent.size();
  if (!settings_.objects) {
    // Corner labels only (--objects off): a flow event's label is final at once.
    for (const LabelledEvent& l : o.flow)
      if (l.independent) out.independent.push_back({l.flow.event.t, l.flow.event.x, l.flow.event.y, l.flow.event.p, l.distance, 0});
    status_.events_labelled = status_.events_processed;
  } else {
    for (const SegmentedEvent& s : o.events) {
      const std::uint64_t index = status_.events_labelled++;
      while (!distances_.empty() && distances_.front().index < index) distances_.pop_front();
      if (!s.independent) continue;
      float distance = std::numeric_limits<float>::quiet_NaN();
      if (!distances_.empty() && distances_.front().index == index) distance = distances_.front().distance;
      out.independent.push_back({s.event.t, s.event.x, s.event.y, s.event.p, distance, static_cast<std::uint32_t>(s.object)});
    }
    while (!distances_.empty() && distances_.front().index < status_.events_labelled) distances_.pop_front();
    out.objects.insert(out.objects.end(), o.objects.begin(), o.objects.end());
  }
  status_.independent_events += out.independent.size() - first;
  const Clock::time_point now = Clock::now();
  while (!arrivals_.empty() && arrivals_.front().end <= status_.events_labelled) {
    status_.latency_s = std::chrono::duration<double>(now - arrivals_.front().at).count();
    latency_marks_.push_back({now, status_.latency_s});
    arrivals_.pop_front();
  }
}

void LiveLabeller::finish(LiveOutput& out) {
  release(out, true);
  if (pipeline_) {
    pipeline_output_.clear();
    pipeline_->finish(pipeline_output_);
    collect(pipeline_output_, out);
    pipeline_.reset();
    ++status_.streams;
  }
  // A new stream: its times may start anywhere.
  estimator_.reset();
  waiting_velocities_.clear();
  distances_.clear();
  have_motion_ = have_events_ = processed_any_ = false;
  if (!next_model_) next_model_ = load_flow_predictor(settings_.model);
}

LiveStatus LiveLabeller::status(Clock::time_point now) {
  const auto in_window = [&](std::deque<Mark>& marks) {
    while (!marks.empty() && marks.front().at < now - kWindow) marks.pop_front();
  };
  in_window(received_marks_);
  in_window(processed_marks_);
  in_window(latency_marks_);
  const double window_s = std::chrono::duration<double>(kWindow).count();
  status_.input_rate = status_.processed_rate = 0;
  for (const Mark& m : received_marks_) status_.input_rate += m.value / window_s;
  for (const Mark& m : processed_marks_) status_.processed_rate += m.value / window_s;
  status_.latency_mean_s = status_.latency_max_s = 0;
  for (const Mark& m : latency_marks_) {
    status_.latency_mean_s += m.value / static_cast<double>(latency_marks_.size());
    status_.latency_max_s = std::max(status_.latency_max_s, m.value);
  }
  status_.events_held = held_.size();
  return status_;
}

}  // namespace imd
