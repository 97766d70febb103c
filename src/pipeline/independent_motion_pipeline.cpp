#include "pipeline/independent_motion_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

namespace imd {

namespace {

// Packets of at least two chunks are overlapped. A chunk's corners take about a millisecond on
// two cores, well above the cost of handing a chunk between the threads.
constexpr std::size_t kOverlapChunkEvents = 16384;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

IndependentMotionPipeline::IndependentMotionPipeline(std::unique_ptr<CornerDetector> corners, SensorGeometry geometry,
                                                     const TrackerParameters& tracker, std::unique_ptr<FlowPredictor> model,
                                                     const ClassifierOptions& classifier)
    : geometry_(geometry), corners_(std::move(corners)), tracker_(geometry, tracker), model_(std::move(model)),
      classifier_(model_ ? *model_ : throw std::invalid_argument("pipeline: no ego-motion model"), classifier) {
  if (!corners_) throw std::invalid_argument("pipeline: no corner detector");
  // A model's flow field is a function of the pixel on the sensor it was trained on; on another
  // sensor it predicts nonsense without a sign of it.
  if (const SensorGeometry trained = model_->sensor(); trained.valid() && !(trained == geometry))
    throw std::invalid_argument("the model was trained on a " + trained.to_string() + " sensor, these events are from a " +
                                geometry.to_string() + " one: train a model on this camera (imd train)");
}

void IndependentMotionPipeline::push_velocity(VelocitySample s) {
  if (static_cast<int>(s.v.size()) != model_->input_dimensions())
    throw std::invalid_argument("pipeline: a velocity sample of " + std::to_string(s.v.size()) + " values, the model takes " +
                                std::to_string(model_->input_dimensions()));
  schedule_.push(std::move(s));
}

void IndependentMotionPipeline::set_deferred(bool on) {
  if (on && flow_hook_) throw std::logic_error("pipeline: labels cannot be deferred with a flow hook");
  if (on && shedder_) throw std::logic_error("pipeline: labels cannot be deferred in live mode (a latency budget)");
  deferred_ = on;
}

void IndependentMotionPipeline::set_flow_hook(std::function<void(std::span<FlowEvent>)> hook) {
  if (hook && deferred_) throw std::logic_error("pipeline: a flow hook cannot run on deferred labels");
  flow_hook_ = std::move(hook);
}

void IndependentMotionPipeline::set_latency_budget(double budget_s) {
  if (budget_s == 0) {
    shedder_.reset();
    return;
  }
  if (deferred_) throw std::logic_error("pipeline: live mode (a latency budget) cannot run on deferred labels");
  shedder_.emplace(budget_s);
}

void IndependentMotionPipeline::set_objects(const ObjectParameters& parameters) {
  if (statistics_.events > 0) throw std::logic_error("pipeline: the object stage must be set before the first packet");
  objects_.emplace(geometry_, parameters);
}

void IndependentMotionPipeline::process(EventSpan events, std::vector<LabelledEvent>& out) {
  if (objects_) throw std::logic_error("pipeline: with the object stage on, process(events, PipelineOutput&) takes its labels");
  PipelineOutput o;
  o.flow.swap(out);
  process(events, o);
  out.swap(o.flow);
}

void IndependentMotionPipeline::check_inside(EventSpan events) const {
  if (std::any_of(events.begin(), events.end(), [&](const Event& e) { return !geometry_.contains(e.x, e.y); }))
    throw std::invalid_argument("pipeline: an event outside the " + geometry_.to_string() + " sensor");
}

void IndependentMotionPipeline::process(EventSpan events, PipelineOutput& out, std::chrono::steady_clock::time_point handed_over) {
  if (!shedder_) return process(events, out);
  const auto start = std::chrono::steady_clock::now();
  shedder_->arrived(events.size(), std::chrono::duration<double>(handed_over.time_since_epoch()).count());
  // Since the last run the caller wrote the last one's labels and took this packet: when this
  // one was there already, all of that time was the caller's work.
  if (live_runs_ > 0 && handed_over <= last_run_end_)
    shedder_->caller_time(last_run_events_, std::chrono::duration<double>(start - last_run_end_).count());
  const ShedLevel level = shedder_->level_for(events.size(), std::chrono::duration<double>(start - handed_over).count());
  if (level == ShedLevel::full) process(events, out);
  else shed(events, level, out);
  last_run_end_ = std::chrono::steady_clock::now();
  last_run_events_ = events.size();
  ++live_runs_;
  shedder_->measured(level, events.size(), std::chrono::duration<double>(last_run_end_ - start).count());
}

void IndependentMotionPipeline::shed(EventSpan events, ShedLevel level, PipelineOutput& out) {
  check_inside(events);
  const auto start = std::chrono::steady_clock::now();
  const ShedWork work = LoadShedder::work(level);
  const std::size_t first = out.flow.size();
  std::swap(corner_events_, previous_corner_events_);
  corner_events_.clear();
  corner_events_.reserve(events.size());
  for (const Event& e : events) corner_events_.push_back({e, 0, false});
  corner_events_ready_ = corner_events_.size();
  std::uint64_t scored = 0;
  if (work.corner_every > 0) {
    // The subsample is every k-th event of the stream: here from the first whose number is a multiple of k.
    const std::size_t every = work.corner_every, offset = (every - shed_counter_ % every) % every;
    sampled_.clear();
    for (std::size_t i = offset; i < events.size(); i += every) sampled_.push_back(events[i]);
    const auto corners_start = std::chrono::steady_clock::now();
    sampled_corners_.clear();
    corners_->process(sampled_, sampled_corners_);
    statistics_.corner_seconds += seconds_since(corners_start);
    for (std::size_t j = 0; j < sampled_corners_.size(); ++j) corner_events_[offset + j * every] = sampled_corners_[j];
    scored = sampled_.size();
    run_downstream(corner_events_, out, work.fit_every);
  } else {
    schedule_.run(
        corner_events_,
        [&](std::span<const CornerEvent> run) {
          if (objects_) objects_->pass(run, out.events, out.objects);
        },
        [&](const VelocitySample& v) { apply(v); });
  }
  shed_counter_ += events.size();
  statistics_.events += events.size();
  statistics_.shed_events += events.size() - scored;
  statistics_.thinned_events += work.fit_every > 1 ? events.size() : 0;
  statistics_.passed_events += work.fit_every == 0 ? events.size() : 0;
  ++statistics_.shed_packets;
  statistics_.shed_seconds += seconds_since(start);
  count_labels(out, first);
  out.shed_level = level;
  out.shed_events += events.size() - scored;
}

void IndependentMotionPipeline::process(EventSpan events, PipelineOutput& out) {
  check_inside(events);
  // The held-back chunk lies in the last packet's corner events: they are kept aside until it is run.
  std::swap(corner_events_, previous_corner_events_);
  corner_events_ready_ = 0;
  const std::size_t first = out.flow.size();
  if (overlap_ && events.size() >= 2 * kOverlapChunkEvents) {
    process_overlapped(events, out);
  } else {
    run_held_back(out);
    const auto start = std::chrono::steady_clock::now();
    corner_events_.clear();
    corners_->process(events, corner_events_);
    corner_events_ready_ = corner_events_.size();
    statistics_.corner_seconds += seconds_since(start);
    run_downstream(corner_events_, out);
  }
  statistics_.events += events.size();
  count_labels(out, first);
}

void IndependentMotionPipeline::count_labels(const PipelineOutput& out, std::size_t first) {
  statistics_.corner_events = tracker_.statistics().corner_events;
  statistics_.flow_events = tracker_.statistics().flow_events;
  for (std::size_t i = first; i < out.flow.size(); ++i) statistics_.independent_events += out.flow[i].independent;
}

void IndependentMotionPipeline::run_held_back(PipelineOutput& out) {
  if (held_back_.empty()) return;
  run_downstream(std::exchange(held_back_, {}), out);
}

// Chunk k + 1's corners are found while this thread runs chunk k downstream: beside the corner
// stage's own threads where it has them, else on a second worker. The corner stage sees the
// chunks in order, so its output is the whole packet's.
void IndependentMotionPipeline::process_overlapped(EventSpan events, PipelineOutput& out) {
  const std::size_t chunks = (events.size() + kOverlapChunkEvents - 1) / kOverlapChunkEvents;
  const auto chunk = [&](std::size_t k) {
    return events.subspan(k * kOverlapChunkEvents, std::min(kOverlapChunkEvents, events.size() - k * kOverlapChunkEvents));
  };
  // Chunk k downstream, once its corners are in corner_events_; the last one held back if deferred.
  const auto downstream = [&](std::size_t k) {
    const auto corners = std::span<const CornerEvent>(corner_events_).subspan(k * kOverlapChunkEvents, chunk(k).size());
    if (k + 1 == chunks && deferred_) held_back_ = corners;  // the buffer is kept aside by the next packet
    else run_downstream(corners, out);
  };
  if (corners_->threads() > 1) {
    // Grown, never cleared: the corner stage writes every event's record.
    if (corner_events_.size() < events.size()) corner_events_.resize(events.size());
    double downstream_seconds = 0;
    const auto start = std::chrono::steady_clock::now();
    const std::span<CornerEvent> corners(corner_events_.data(), events.size());
    corners_->process_in_chunks(events, kOverlapChunkEvents, corners, [&](std::size_t k) {
      const auto downstream_start = std::chrono::steady_clock::now();
      if (k == 0) {
        run_held_back(out);  // beside the first chunk's corners
      } else {
        corner_events_ready_ = std::min(k * kOverlapChunkEvents, events.size());  // later chunks are being written
        downstream(k - 1);
      }
      downstream_seconds += seconds_since(downstream_start);
    });
    corner_events_ready_ = events.size();
    statistics_.corner_seconds += seconds_since(start) - downstream_seconds;
    return;
  }
  // A one-thread corner stage finds every chunk's corners on the second worker, so that its
  // surface stays in that core's cache, into a buffer of its own: corner_events_ is read here meanwhile.
  if (!overlap_workers_) overlap_workers_ = std::make_unique<WorkerPool>(2);
  corner_events_.clear();
  corner_events_.reserve(events.size());
  const auto find_corners = [&](std::size_t k, const std::function<void()>& beside) {
    std::vector<CornerEvent>& c = chunk_corners_[k % 2];
    c.clear();
    double corner_seconds = 0;
    overlap_workers_->run([&](unsigned worker) {
      if (worker == 1) {
        const auto start = std::chrono::steady_clock::now();
        corners_->process(chunk(k), c);
        corner_seconds = seconds_since(start);
      } else {
        beside();
      }
    });
    statistics_.corner_seconds += corner_seconds;
  };
  find_corners(0, [&] { run_held_back(out); });
  for (std::size_t k = 0; k < chunks; ++k) {
    const std::vector<CornerEvent>& ready = chunk_corners_[k % 2];
    corner_events_.insert(corner_events_.end(), ready.begin(), ready.end());
    corner_events_ready_ = corner_events_.size();
    if (k + 1 < chunks) find_corners(k + 1, [&] { downstream(k); });
    else downstream(k);
  }
}

void IndependentMotionPipeline::run_downstream(std::span<const CornerEvent> corners, PipelineOutput& out, std::uint32_t fit_every) {
  schedule_.run(
      corners,
      [&](std::span<const CornerEvent> run) {
        flow_.clear();
        auto start = std::chrono::steady_clock::now();
        tracker_.process(run, flow_);
        statistics_.tracking_seconds += seconds_since(start);
        if (flow_hook_) flow_hook_(flow_);
        start = std::chrono::steady_clock::now();
        const std::size_t first = out.flow.size();
        classifier_.process(flow_, out.flow);
        statistics_.classification_seconds += seconds_since(start);
        if (objects_) {
          start = std::chrono::steady_clock::now();
          objects_->process(run, std::span<const LabelledEvent>(out.flow).subspan(first), out.events, out.objects, fit_every);
          statistics_.object_seconds += seconds_since(start);
        }
      },
      [&](const VelocitySample& v) { apply(v); });
}

void IndependentMotionPipeline::finish(std::vector<LabelledEvent>& out) {
  if (objects_) throw std::logic_error("pipeline: with the object stage on, finish(PipelineOutput&) takes its labels");
  PipelineOutput o;
  o.flow.swap(out);
  finish(o);
  out.swap(o.flow);
}

void IndependentMotionPipeline::finish(PipelineOutput& out) {
  const std::size_t first = out.flow.size();
  run_held_back(out);
  count_labels(out, first);
  schedule_.finish([&](const VelocitySample& v) { apply(v); });
  if (objects_) objects_->finish(out.events, out.objects);
}

void IndependentMotionPipeline::finish() {
  if (objects_) throw std::logic_error("pipeline: with the object stage on, finish(PipelineOutput&) takes the last objects");
  if (!held_back_.empty()) throw std::logic_error("pipeline: labels are held back (set_deferred); finish(out) takes them");
  schedule_.finish([&](const VelocitySample& v) { apply(v); });
}

void IndependentMotionPipeline::apply(const VelocitySample& v) {
  ++statistics_.velocity_samples;
  tracker_.advance_to(v.t);
  const auto start = std::chrono::steady_clock::now();
  classifier_.push_velocity(v);
  statistics_.classification_seconds += seconds_since(start);
  if (objects_) {
    const auto objects_start = std::chrono::steady_clock::now();
    objects_->set_prediction(model_->field(v.v));
    statistics_.object_seconds += seconds_since(objects_start);
  }
}

}  // namespace imd
