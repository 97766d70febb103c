#include "io/bag/ros_messages.hpp"

#include <cmath>
#include <cstring>
#include <numbers>

#include "events/time_arithmetic.hpp"
#include "io/format_error.hpp"

namespace imd {

namespace {

// Reads one payload field by field, in either encoding, checking each against what remains.
class PayloadReader {
 public:
  PayloadReader(std::span<const std::uint8_t> data, MessageEncoding encoding, const MessageSource& source, std::string type)
      : data_(data), source_(source), type_(std::move(type)), cdr_(encoding == MessageEncoding::cdr) {
    if (!cdr_) return;
    if (data_.size() < 4) fail("encapsulation header", "4 bytes of CDR encapsulation header, " + std::to_string(data_.size()) + " in the message");
    if (data_[0] != 0 || data_[1] > 1)
      fail("encapsulation header", "plain CDR (0x00 0x00 big-endian or 0x00 0x01 little-endian), found 0x" + hex(data_[0]) + " 0x" + hex(data_[1]));
    big_endian_ = data_[1] == 0;
    pos_ = origin_ = 4;
  }

  std::uint8_t u8(const char* field) { return static_cast<std::uint8_t>(integer(field, 1)); }
  std::uint16_t u16(const char* field) { return static_cast<std::uint16_t>(integer(field, 2)); }
  std::uint32_t u32(const char* field) { return static_cast<std::uint32_t>(integer(field, 4)); }
  std::uint64_t u64(const char* field) { return integer(field, 8); }
  bool boolean(const char* field) { return u8(field) != 0; }  // ROS: any non-zero byte is true
  double f64(const char* field) {
    const std::uint64_t bits = integer(field, 8);
    double v;
    std::memcpy(&v, &bits, 8);
    if (!std::isfinite(v)) fail(field, "a finite number, found " + std::to_string(v));
    return v;
  }
  // ROS 1 time: uint32 sec, uint32 nsec; CDR builtin_interfaces/Time: int32 sec, uint32 nanosec.
  std::int64_t time_ns(const char* field) {
    const std::uint32_t sec = u32(field);
    const std::uint32_t nsec = u32(field);
    if (nsec >= 1000000000u) fail(field, "nanoseconds below 1e9, found " + std::to_string(nsec));
    const std::int64_t s = cdr_ ? std::int64_t{static_cast<std::int32_t>(sec)} : std::int64_t{sec};
    return s * 1000000000 + nsec;
  }
  RosHeader header() {
    RosHeader h;
    if (!cdr_) h.seq = u32("header.seq");
    h.stamp_ns = time_ns("header.stamp");
    h.frame_id = string("header.frame_id");
    return h;
  }
  std::string string(const char* field) {
    const std::uint32_t n = u32(field);
    need(field, n);
    const char* chars = reinterpret_cast<const char*>(data_.data() + pos_);
    pos_ += n;
    if (!cdr_ || n == 0) return std::string(chars, n);
    if (chars[n - 1] != '\0') fail(field, "a CDR string ending in its NUL");
    return std::string(chars, n - 1);
  }
  // A sequence's count, checked against the bytes left: each element takes at least
  // `min_element_bytes`, so a huge count fails here instead of in an allocation.
  std::uint32_t count(const char* field, std::size_t min_element_bytes) {
    const std::uint32_t n = u32(field);
    if (std::uint64_t{n} * min_element_bytes > remaining())
      fail(field, std::to_string(n) + " elements of at least " + std::to_string(min_element_bytes) + " bytes, " +
                      std::to_string(remaining()) + " bytes left in the message");
    return n;
  }
  std::span<const std::uint8_t> bytes(const char* field) {
    const std::uint32_t n = count(field, 1);
    const auto s = data_.subspan(pos_, n);
    pos_ += n;
    return s;
  }
  // Doubles imd does not use, unchecked (drivers without an orientation may fill it with NaN).
  void skip_f64s(const char* field, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) integer(field, 8);
  }

  [[noreturn]] void fail(const std::string& field, const std::string& expected) const {
    throw FormatError::at_byte(source_.path, source_.offset, type_ + " field " + field + ": expected " + expected);
  }

 private:
  static std::string hex(std::uint8_t b) {
    const char* d = "0123456789abcdef";
    return {d[b >> 4], d[b & 15]};
  }
  std::size_t remaining() const { return data_.size() - pos_; }
  void need(const char* field, std::uint64_t n) const {
    if (n > remaining())
      fail(field, std::to_string(n) + " more bytes, " + std::to_string(remaining()) + " left in the message of " +
                      std::to_string(data_.size()));
  }
  std::uint64_t integer(const char* field, std::size_t size) {
    if (cdr_) {
      const std::size_t misalign = (pos_ - origin_) % size;
      if (misalign != 0) {
        need(field, size - misalign);
        pos_ += size - misalign;
      }
    }
    need(field, size);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < size; ++i) {
      const std::size_t byte = big_endian_ ? size - 1 - i : i;
      v |= std::uint64_t{data_[pos_ + byte]} << (8 * i);
    }
    pos_ += size;
    return v;
  }

  std::span<const std::uint8_t> data_;
  const MessageSource& source_;
  std::string type_;
  bool cdr_;
  bool big_endian_ = false;
  std::size_t pos_ = 0;
  std::size_t origin_ = 0;  // alignment is counted from here (after the encapsulation header)
};

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kStandardGravity = 9.80665;  // m/s² per g

}  // namespace

std::int64_t ros_time_us(std::int64_t ns) { return floor_div(ns, 1000); }

EventArrayMessage decode_event_array(std::span<const std::uint8_t> payload, MessageEncoding encoding,
                                     const MessageSource& source, const std::string& type) {
  PayloadReader r(payload, encoding, source, type);
  EventArrayMessage m;
  m.header = r.header();
  m.height = r.u32("height");
  m.width = r.u32("width");
  // x, y, ts and polarity take 13 bytes packed (ROS 1); CDR adds padding.
  const std::uint32_t n = r.count("events", 13);
  m.events.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint16_t x = r.u16("events.x");
    const std::uint16_t y = r.u16("events.y");
    const std::int64_t t = ros_time_us(r.time_ns("events.ts"));
    const std::uint8_t p = r.boolean("events.polarity") ? 1 : 0;
    m.events.push_back(make_event(t, x, y, p));
  }
  return m;
}

EventPacketMessage decode_event_packet(std::span<const std::uint8_t> payload, MessageEncoding encoding,
                                       const MessageSource& source) {
  PayloadReader r(payload, encoding, source, kEventPacket);
  EventPacketMessage m;
  m.header = r.header();
  m.height = r.u32("height");
  m.width = r.u32("width");
  m.seq = r.u64("seq");
  m.time_base = r.u64("time_base");
  m.encoding = r.string("encoding");
  m.is_bigendian = r.boolean("is_bigendian");
  m.events = r.bytes("events");
  return m;
}

ImuSample decode_imu(std::span<const std::uint8_t> payload, MessageEncoding encoding, const MessageSource& source) {
  PayloadReader r(payload, encoding, source, kImu);
  ImuSample s;
  s.t = ros_time_us(r.header().stamp_ns);
  r.skip_f64s("orientation", 4);
  r.skip_f64s("orientation_covariance", 9);
  for (float& g : s.gyroscope) g = static_cast<float>(r.f64("angular_velocity") * kDegreesPerRadian);
  r.skip_f64s("angular_velocity_covariance", 9);
  for (float& a : s.accelerometer) a = static_cast<float>(r.f64("linear_acceleration") / kStandardGravity);
  r.skip_f64s("linear_acceleration_covariance", 9);
  return s;
}

JointStateMessage decode_joint_state(std::span<const std::uint8_t> payload, MessageEncoding encoding,
                                     const MessageSource& source) {
  PayloadReader r(payload, encoding, source, kJointState);
  JointStateMessage m;
  m.header = r.header();
  const std::uint32_t names = r.count("name", 4);
  m.names.reserve(names);
  for (std::uint32_t i = 0; i < names; ++i) m.names.push_back(r.string("name"));
  const std::uint32_t positions = r.count("position", 8);
  m.position.reserve(positions);
  for (std::uint32_t i = 0; i < positions; ++i) m.position.push_back(r.f64("position"));
  // velocity and effort: checked for length, not kept (imd differentiates the positions).
  for (const char* field : {"velocity", "effort"}) {
    const std::uint32_t n = r.count(field, 8);
    for (std::uint32_t i = 0; i < n; ++i) r.u64(field);
  }
  if (!m.names.empty() && m.names.size() != m.position.size())
    r.fail("position", std::to_string(m.names.size()) + " positions, one per name, found " + std::to_string(m.position.size()));
  return m;
}

}  // namespace imd
