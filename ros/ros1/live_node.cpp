#include "ros1/live_node.hpp"

#include <charconv>
#include <stdexcept>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Float64MultiArray.h>
#include <visualization_msgs/MarkerArray.h>

namespace imd::ros1 {

namespace {

// µs of ROS time as a ros::Time (times before 1970 are not representable: 0).
ros::Time ros_time(std::int64_t t_us) {
  if (t_us < 0) return ros::Time(0, 0);
  return ros::Time(static_cast<std::uint32_t>(t_us / 1'000'000), static_cast<std::uint32_t>(t_us % 1'000'000) * 1000u);
}

std::string shortest(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

// A private parameter as text: numbers in their shortest exact form.
std::optional<std::string> parameter_text(const ros::NodeHandle& node, const std::string& name) {
  XmlRpc::XmlRpcValue v;
  if (!node.getParam(name, v)) return std::nullopt;
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeString: return static_cast<std::string>(v);
    case XmlRpc::XmlRpcValue::TypeInt: return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeBoolean: return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeDouble: return shortest(static_cast<double>(v));
    default: throw std::invalid_argument("parameter " + name + ": expected a string, a number or a boolean");
  }
}

}  // namespace

LiveNode::LiveNode(ros::NodeHandle node, ros::NodeHandle private_node) : node_(node), private_node_(private_node) {
  core_ = std::make_unique<LiveNodeCore>([&](const std::string& name) { return parameter_text(private_node_, name); });
  events_ = private_node_.advertise<sensor_msgs::PointCloud2>("independent_events", 1000);
  objects_ = private_node_.advertise<std_msgs::Float64MultiArray>("objects", 1000);
  markers_ = private_node_.advertise<visualization_msgs::MarkerArray>("object_markers", 10);
  status_ = private_node_.advertise<diagnostic_msgs::DiagnosticArray>("status", 10, true);  // latched: the newest for late subscribers
  // One subscription per input topic, whatever its type: the core reads the type's name.
  std::string inputs;
  for (const std::string& topic : core_->input_topics()) {
    const std::string resolved = node_.resolveName(topic);
    inputs += (inputs.empty() ? "" : ", ") + resolved;
    const boost::function<void(const topic_tools::ShapeShifter::ConstPtr&)> callback =
        [this, resolved](const topic_tools::ShapeShifter::ConstPtr& m) { on_message(m, resolved); };
    subscribers_.push_back(node_.subscribe<topic_tools::ShapeShifter>(resolved, static_cast<std::uint32_t>(core_->parameters().queue_size),
                                                                      callback, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
  }
  last_status_ = std::chrono::steady_clock::now();
  tick_ = node_.createWallTimer(ros::WallDuration(0.05), &LiveNode::on_tick, this);
  ROS_INFO("imd: model %s; listening to %s", core_->model().c_str(), inputs.c_str());
  publish_status();
}

void LiveNode::on_message(const topic_tools::ShapeShifter::ConstPtr& message, const std::string& topic) {
  const auto arrival = std::chrono::steady_clock::now();
  bytes_.resize(message->size());
  ros::serialization::OStream stream(bytes_.data(), static_cast<std::uint32_t>(bytes_.size()));
  message->write(stream);
  FeedResult r = FeedResult::used;
  try {
    r = core_->feed(message->getDataType(), bytes_.data(), bytes_.size(), false, topic, out_, arrival);
  } catch (const std::exception& e) {
    // Bad messages are dropped inside; anything else (a model folder gone at a new stream) ends the node.
    ROS_FATAL("imd: %s", e.what());
    ros::shutdown();
    return;
  }
  if (r == FeedResult::dropped || r == FeedResult::unknown_type) ROS_WARN_THROTTLE(5, "imd: dropped a message: %s", core_->error().c_str());
  if (r == FeedResult::restarted) ROS_INFO("imd: time went back on %s: the stream was finished and a new one begun", topic.c_str());
  if (!backend_logged_ && !core_->backend().empty()) {
    backend_logged_ = true;
    ROS_INFO("imd: corners on %s", core_->backend().c_str());
  }
  publish(out_);
}

void LiveNode::on_tick(const ros::WallTimerEvent&) {
  const auto now = std::chrono::steady_clock::now();
  if (core_->flush_due(now)) {
    try {
      core_->finish(out_);
    } catch (const std::exception& e) {
      ROS_FATAL("imd: %s", e.what());
      ros::shutdown();
      return;
    }
    publish(out_);
    publish_status();
    return;
  }
  if (now - last_status_ >= std::chrono::duration<double>(core_->parameters().status_period_s)) publish_status();
}

void LiveNode::publish(const NodeOutput& out) {
  const std::string& frame = core_->parameters().frame_id;
  if (out.points > 0) {
    sensor_msgs::PointCloud2 cloud;
    cloud.header.stamp = ros_time(out.stamp_us);
    cloud.header.frame_id = frame;
    cloud.height = 1;
    cloud.width = out.points;
    for (const PointFieldLayout& f : kIndependentEventFields) {
      sensor_msgs::PointField field;
      field.name = f.name;
      field.offset = f.offset;
      field.datatype = f.datatype;
      field.count = 1;
      cloud.fields.push_back(field);
    }
    cloud.is_bigendian = false;
    cloud.point_step = kIndependentEventPointStep;
    cloud.row_step = cloud.point_step * cloud.width;
    cloud.is_dense = true;
    cloud.data = out.point_data;
    events_.publish(cloud);
  }
  if (out.object_rows == 0) return;
  std_msgs::Float64MultiArray table;
  table.layout.dim.resize(2);
  table.layout.dim[0].label = "objects";
  table.layout.dim[0].size = out.object_rows;
  table.layout.dim[0].stride = static_cast<std::uint32_t>(out.objects.size());
  for (const char* c : kObjectColumns) table.layout.dim[1].label += (table.layout.dim[1].label.empty() ? "" : ",") + std::string(c);
  table.layout.dim[1].size = table.layout.dim[1].stride = static_cast<std::uint32_t>(kObjectColumns.size());
  table.data = out.objects;
  objects_.publish(table);
  // rviz: each confirmed track's box, velocity (the arrow covers 0.1 s of motion) and id, in the
  // image plane of frame_id: x right, y up (the image's rows go down), marker_scale m a pixel.
  const double s = core_->parameters().marker_scale;
  const auto point = [&](double u, double v) {
    geometry_msgs::Point p;
    p.x = u * s;
    p.y = -v * s;
    return p;
  };
  visualization_msgs::MarkerArray markers;
  for (const DisplayedObject& o : out.displayed) {
    visualization_msgs::Marker m;
    m.header.stamp = ros_time(o.t_us);
    m.header.frame_id = frame;
    m.id = static_cast<std::int32_t>(o.id & 0x7fffffffu);
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1;
    m.lifetime = ros::Duration(0.1);
    m.color.r = 1;
    m.color.a = 1;
    m.ns = "imd/boxes";
    m.type = visualization_msgs::Marker::LINE_STRIP;
    m.scale.x = s;
    m.points = {point(o.x_min, o.y_min), point(o.x_max + 1, o.y_min), point(o.x_max + 1, o.y_max + 1), point(o.x_min, o.y_max + 1),
                point(o.x_min, o.y_min)};
    markers.markers.push_back(m);
    m.ns = "imd/velocities";
    m.type = visualization_msgs::Marker::ARROW;
    m.points = {point(o.cx, o.cy), point(o.cx + 0.1 * o.vx, o.cy + 0.1 * o.vy)};
    m.scale.x = 2 * s;  // shaft diameter
    m.scale.y = 4 * s;  // head diameter
    markers.markers.push_back(m);
    m.ns = "imd/ids";
    m.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    m.points.clear();
    m.pose.position = point(o.x_min, o.y_min - 4);
    m.scale.x = m.scale.y = 0;
    m.scale.z = 8 * s;  // text height
    m.text = std::to_string(o.id);
    markers.markers.push_back(m);
  }
  if (!markers.markers.empty()) markers_.publish(markers);
}

void LiveNode::publish_status() {
  last_status_ = std::chrono::steady_clock::now();
  const NodeStatus s = core_->status(last_status_);
  diagnostic_msgs::DiagnosticStatus d;
  d.name = "imd live labeller";
  d.hardware_id = core_->backend();
  d.level = s.warning ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  d.message = s.message;
  for (const auto& [key, value] : s.values) {
    diagnostic_msgs::KeyValue kv;
    kv.key = key;
    kv.value = shortest(value);
    d.values.push_back(kv);
  }
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ros::Time::now();
  a.status.push_back(d);
  status_.publish(a);
}

}  // namespace imd::ros1
