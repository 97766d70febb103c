#pragma once
// Per-event arrays beside an event file (labels, true velocities): a 24-byte header, then one
// fixed-size element per event, in event order.
//
//   offset  size  field
//   0       8     magic "\x89IMDARR\n"
//   8       4     version (1)
//   12      4     element kind: 1 label (uint8), 2 image velocity (2 x float32, px/s),
//                 3 corner score (int64, the exact Harris score),
//                 6 flow event (56 bytes: the 16-byte event, vx, vy float32 px/s, cluster id,
//                   cluster size uint32, fit span float32 s, fit covariance var_vx, cov_vxvy,
//                   var_vy float32 (px/s)², 8 zero bytes): a flow file carries its events itself,
//                 7 labelled event (64 bytes: the flow event, Mahalanobis distance float32,
//                   independent uint32 0/1),
//                 8 object id (uint32: 0 none, else the object's number; events/object_id.hpp)
//               (kinds 4 and 5 were the 32- and 40-byte records of imd before the fit's span
//               and covariance; they are refused by name.)
//   16      8     element count
//   24      ...   elements

#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>

#include "events/flow_event.hpp"
#include "events/ground_truth.hpp"
#include "events/labelled_event.hpp"
#include "events/object_id.hpp"
#include "io/atomic_output.hpp"
#include "io/binary_input.hpp"
#include "io/format_error.hpp"

namespace imd {

inline constexpr std::array<char, 8> kArrayMagic = {'\x89', 'I', 'M', 'D', 'A', 'R', 'R', '\n'};  // the file's first 8 bytes
inline constexpr std::uint64_t kArrayHeaderSize = 24;  // bytes before the first element

// The header's element kind of each element type, and its name for messages.
template <typename T>
struct ArrayKind;
// Labels: kind 1.
template <>
struct ArrayKind<EventLabel> {
  static constexpr std::uint32_t code = 1;  // the header's element kind
  static constexpr const char* name = "labels";  // for messages
};
// True image velocities: kind 2.
template <>
struct ArrayKind<ImageVelocity> {
  static constexpr std::uint32_t code = 2;  // the header's element kind
  static constexpr const char* name = "image velocities";  // for messages
};

// Corner scores: kind 3.
template <>
struct ArrayKind<std::int64_t> {
  static constexpr std::uint32_t code = 3;  // the header's element kind
  static constexpr const char* name = "corner scores";  // for messages
};

// Flow events: kind 6.
template <>
struct ArrayKind<FlowEvent> {
  static constexpr std::uint32_t code = 6;  // the header's element kind
  static constexpr std::uint32_t old_code = 4;  // the 32-byte layout before the fit's span and covariance, refused by name
  static constexpr const char* name = "flow events";  // for messages
};

// Labelled events: kind 7.
template <>
struct ArrayKind<LabelledEvent> {
  static constexpr std::uint32_t code = 7;  // the header's element kind
  static constexpr std::uint32_t old_code = 5;  // the 40-byte layout before the fit's span and covariance, refused by name
  static constexpr const char* name = "labelled events";  // for messages
};

// Object ids: kind 8.
template <>
struct ArrayKind<ObjectId> {
  static constexpr std::uint32_t code = 8;  // the header's element kind
  static constexpr const char* name = "object ids";  // for messages
};

// Writes a per-event array file of T under a temporary name; commit() puts it in place.
template <typename T>
class EventArrayWriter {
 public:
  explicit EventArrayWriter(const std::string& path) : out_(path) { out_.write(header(0)); }  // nothing at `path` until commit()
  // Appends elements, in event order.
  void write(std::span<const T> elements) {
    out_.write(std::as_bytes(elements));
    count_ += elements.size();
  }
  // Writes the count into the header and renames the file into place.
  void commit() {
    out_.patch(0, header(count_));
    out_.commit();
  }
  std::uint64_t count() const { return count_; }  // elements written so far

 private:
  static std::array<std::byte, kArrayHeaderSize> header(std::uint64_t count) {
    std::array<std::byte, kArrayHeaderSize> h{};
    const std::uint32_t version = 1, kind = ArrayKind<T>::code;
    std::memcpy(h.data(), kArrayMagic.data(), 8);
    std::memcpy(h.data() + 8, &version, 4);
    std::memcpy(h.data() + 12, &kind, 4);
    std::memcpy(h.data() + 16, &count, 8);
    return h;
  }
  AtomicOutput out_;
  std::uint64_t count_ = 0;
};

// Reads a per-event array file of T in pieces, checking its header against T.
template <typename T>
class EventArrayReader {
 public:
  // Throws FormatError naming the file and byte when the header is not T's or the size disagrees.
  explicit EventArrayReader(const std::string& path) : input_(path) {
    std::array<std::byte, kArrayHeaderSize> h;
    input_.read_exact(h, "the 24-byte array header");
    if (std::memcmp(h.data(), kArrayMagic.data(), 8) != 0)
      throw FormatError::at_byte(path, 0, "not an imd per-event array (wrong magic)");
    if (load_le<std::uint32_t>(h.data() + 8) != 1) throw FormatError::at_byte(path, 8, "unsupported array version (expected 1)");
    const auto kind = load_le<std::uint32_t>(h.data() + 12);
    if constexpr (requires { ArrayKind<T>::old_code; })
      if (kind == ArrayKind<T>::old_code)
        throw FormatError::at_byte(path, 12, std::string(ArrayKind<T>::name) +
                                                 " in the layout before the fit's span and covariance (kind " + std::to_string(kind) +
                                                 "): write it again with this imd");
    if (kind != ArrayKind<T>::code)
      throw FormatError::at_byte(path, 12, "element kind " + std::to_string(kind) + ", expected " +
                                               std::to_string(ArrayKind<T>::code) + " (" + ArrayKind<T>::name + ")");
    count_ = load_le<std::uint64_t>(h.data() + 16);
    if (count_ > input_.remaining() / sizeof(T) || count_ * sizeof(T) != input_.remaining())
      throw FormatError::at_byte(path, 16, "header says " + std::to_string(count_) + " elements but " +
                                               std::to_string(input_.remaining()) + " bytes follow");
  }
  std::uint64_t count() const { return count_; }  // the elements in the file
  // Fills the front of `out`; returns how many (0 at the end).
  std::size_t read(std::span<T> out) {
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(out.size(), count_ - done_));
    if (n == 0) return 0;
    input_.read_exact(std::as_writable_bytes(out.first(n)), ArrayKind<T>::name);
    done_ += n;
    return n;
  }

 private:
  BinaryInput input_;
  std::uint64_t count_ = 0, done_ = 0;
};

}  // namespace imd
