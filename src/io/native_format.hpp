#pragma once
// imd's own event file: a 32-byte header, then 16-byte little-endian records that are exactly
// the in-memory Event, so reading is one fread per block plus validation.
//
//   offset  size  field
//   0       8     magic "\x89IMDEVT\n"
//   8       4     version (1)
//   12      4     record size (16)
//   16      4     sensor width
//   20      4     sensor height
//   24      8     event count
//   32      16·N  records: int64 t (µs), uint16 x, uint16 y, uint8 p (0/1), 3 zero bytes

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "events/event_stream.hpp"
#include "io/atomic_output.hpp"
#include "io/binary_input.hpp"
#include "io/event_validator.hpp"
#include "io/event_writer.hpp"

namespace imd {

inline constexpr std::array<char, 8> kNativeMagic = {'\x89', 'I', 'M', 'D', 'E', 'V', 'T', '\n'};
inline constexpr std::uint32_t kNativeVersion = 1;
inline constexpr std::uint64_t kNativeHeaderSize = 32;

class NativeReader : public EventStream {
 public:
  // `reorder_window_us`: how far back in time an event may be (io/event_validator.hpp); 0 strict.
  explicit NativeReader(const std::string& path, std::int64_t reorder_window_us = 0);
  const StreamInfo& info() const override { return info_; }
  std::size_t read(std::span<Event> out) override;
  double fraction_done() const override { return input_.fraction_done(); }
  std::uint64_t event_count() const { return count_; }

 private:
  BinaryInput input_;
  StreamInfo info_;
  std::uint64_t count_ = 0;
  std::uint64_t done_ = 0;
  EventValidator validator_;
};

class NativeWriter : public EventWriter {
 public:
  NativeWriter(const std::string& path, SensorGeometry geometry);
  void write(EventSpan events) override;
  void commit() override;

 private:
  AtomicOutput out_;
  SensorGeometry geometry_;
  std::uint64_t count_ = 0;
  EventValidator validator_;
};

}  // namespace imd
