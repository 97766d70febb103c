#pragma once
// A ROS node without the ROS: what a ROS 1 (ros/ros1) or ROS 2 wrapper calls, in C++17 (their
// generated message headers do not compile as C++20, imd's own headers need it, so this is the
// boundary). Serialised messages in, as a generic subscription hands them over (the bytes and
// the type's name); imd's decoders (io/bag/ros_messages.hpp) read them into a LiveLabeller
// (live/live_labeller.hpp); out come the payloads of what the node publishes:
//
//   independent events: a sensor_msgs/PointCloud2 of one row, a point per event, 24 bytes,
//   little-endian (kIndependentEventFields):
//     t          FLOAT64 @0    seconds after header.stamp, which is the first point's time in
//                              µs of ROS time (so round(t * 1e6) is an event's µs offset, exactly)
//     x, y       UINT16 @8, @10  pixel column and row
//     distance   FLOAT32 @12   the Mahalanobis distance of the event's flow; NaN for the object
//                              stage's events that are not flow events
//     object_id  UINT32 @16    the track's id (objects.csv's); 0 with the object stage off
//     polarity   UINT8 @20     1 ON, 0 OFF; then 3 bytes of padding
//   objects: objects.csv's rows as a std_msgs/Float64MultiArray table, one row per track per
//     report period, columns kObjectColumns (state 0 tentative, 1 confirmed, 2 lost); every
//     value is exact in a float64.
//   displayed objects: each confirmed track's newest box and velocity, for rviz markers.
//   status: counters, rates and latencies (LiveStatus) as key/value pairs.
//
// Clocks, as imd puts a bag on one (io/bag/bag_event_stream.hpp): an EventArray's events at
// their own ts, an EventPacket's on the sensor's clock plus one offset fixed by the stream's
// first packet with events, motion at its header.stamp; all µs of ROS time, rounded down.

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "node_core/node_parameters.hpp"

namespace imd {

class LiveLabeller;
class MessageFeeder;

// One PointCloud2 field: its name, byte offset and sensor_msgs/PointField datatype code.
struct PointFieldLayout {
  const char* name;       // the field's name
  std::uint32_t offset;   // bytes from the point's start
  std::uint8_t datatype;  // PointField's code: 2 UINT8, 4 UINT16, 6 UINT32, 7 FLOAT32, 8 FLOAT64
};
// The independent events' fields, in order.
inline constexpr std::array<PointFieldLayout, 6> kIndependentEventFields{{
    {"t", 0, 8}, {"x", 8, 4}, {"y", 10, 4}, {"distance", 12, 7}, {"object_id", 16, 6}, {"polarity", 20, 2}}};
inline constexpr std::uint32_t kIndependentEventPointStep = 24;  // bytes per point
// The objects table's columns, in order (objects.csv's header).
inline constexpr std::array<const char*, 13> kObjectColumns{
    "t_us", "id", "state", "x_min", "y_min", "x_max", "y_max", "cx", "cy", "vx", "vy", "events", "confidence"};

// A confirmed track as a display draws it now.
struct DisplayedObject {
  std::int64_t t_us = 0;     // the end of its newest report period
  std::uint32_t id = 0;      // the track
  int x_min = 0, y_min = 0, x_max = 0, y_max = 0;  // the box, inclusive pixels
  float cx = 0, cy = 0;      // centroid, px
  float vx = 0, vy = 0;      // velocity, px/s
};

// What one call gives to publish.
struct NodeOutput {
  std::uint32_t points = 0;              // independent events
  std::int64_t stamp_us = 0;             // the first one's time: the cloud's header.stamp
  std::vector<std::uint8_t> point_data;  // kIndependentEventPointStep bytes per point
  std::uint32_t object_rows = 0;         // rows of `objects`
  std::vector<double> objects;           // kObjectColumns.size() values per row
  std::vector<DisplayedObject> displayed;  // in id order
  // Empties it.
  void clear();
};

// The status as key/value pairs.
struct NodeStatus {
  bool warning = false;  // events ran ahead of the motion log, or messages were dropped
  std::string message;   // one line
  std::vector<std::pair<std::string, double>> values;  // rates (ev/s), latencies (s), counters
};

// What happened to one message.
enum class FeedResult {
  used,         // decoded and handed to the labeller
  restarted,    // its time went back by more than a second (a bag played again): the stream was
                // finished, and the message began a new one
  dropped,      // refused (bad bytes, out of order, wrong size or joints): error() says why
  unknown_type  // not a type imd takes
};

// The node's work, given its parameters by name.
class LiveNodeCore {
 public:
  using Clock = std::chrono::steady_clock;  // arrivals, for the latency
  // Reads the parameters through `lookup`; throws std::invalid_argument for a bad one and
  // whatever loading the model throws.
  explicit LiveNodeCore(const ParameterLookup& lookup);
  ~LiveNodeCore();
  LiveNodeCore(const LiveNodeCore&) = delete;
  LiveNodeCore& operator=(const LiveNodeCore&) = delete;

  const NodeParameters& parameters() const { return parameters_; }  // the node's own
  // The topics to subscribe to: the events', then the motion's (both with velocity auto).
  std::vector<std::string> input_topics() const;
  const std::string& model() const;  // the model folder

  // One serialised ROS 1 message (cdr: a ROS 2 one) of type `type` ("pkg/Type" or
  // "pkg/msg/Type") from `topic`; what it decides into `out` (cleared first).
  FeedResult feed(const std::string& type, const std::uint8_t* data, std::size_t size, bool cdr, const std::string& topic,
                  NodeOutput& out, Clock::time_point arrival = Clock::now());
  const std::string& error() const { return error_; }  // why the last message was dropped
  // Events whose labels are not yet out.
  bool pending() const;
  // Whether the stream should be finished now: events pending and no input for flush_after.
  bool flush_due(Clock::time_point now = Clock::now()) const;
  // Finishes the stream (every held event run and labelled, the last objects); into `out`.
  void finish(NodeOutput& out);
  // The corner stage in use, once the first events came ("avx-512 on 2 threads: ...").
  const std::string& backend() const;
  NodeStatus status(Clock::time_point now = Clock::now());

 private:
  void convert(NodeOutput& out);

  NodeParameters parameters_;
  std::unique_ptr<LiveLabeller> labeller_;
  std::unique_ptr<MessageFeeder> feeder_;
  struct Output;
  std::unique_ptr<Output> output_;  // the labeller's output, reused
  Clock::time_point last_input_;
  std::string error_;
  std::uint64_t dropped_ = 0, restarts_ = 0, published_points_ = 0;
};

}  // namespace imd
