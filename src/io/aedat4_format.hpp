#pragma once
// iniVation AEDAT 4: "#!AER-DAT4.0\r\n", an int32 size and an IOHeader flatbuffer (compression,
// data-table position, an XML description of the streams), then packets of int32 stream id,
// int32 size and a size-prefixed flatbuffer, each compressed with LZ4 or ZSTD as the header
// says. Events come from one EVTS stream; IMU samples of the IMUS stream are collected on the
// way when asked for; frames, triggers and other streams are skipped without decompressing them.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "events/proprioception.hpp"
#include "io/binary_input.hpp"
#include "io/decoding_stream.hpp"
#include "io/event_validator.hpp"

namespace imd {

struct Aedat4Stream {
  std::string type;  // "EVTS", "IMUS", "FRME", "TRIG", ...
  std::optional<SensorGeometry> geometry;
};

class Aedat4Reader : public DecodingStream {
 public:
  // With collect_imu, IMU samples accumulate until take_imu(); without, IMU packets are skipped
  // and memory stays constant however long the recording.
  // `reorder_window_us`: how far back in time an event may be (io/event_validator.hpp); 0 strict.
  explicit Aedat4Reader(const std::string& path, std::optional<SensorGeometry> geometry = std::nullopt,
                        bool collect_imu = false, std::int64_t reorder_window_us = 0);

  // Moves the IMU samples decoded so far (in file order) to the end of `out`.
  void take_imu(std::vector<ImuSample>& out);

  double fraction_done() const override { return input_.fraction_done(); }

 protected:
  bool decode_more(EventBuffer& out) override;

 private:
  const std::vector<std::uint8_t>& decompress(std::uint64_t offset, std::size_t size);
  void decode_events(std::uint64_t offset, const std::vector<std::uint8_t>& buffer, EventBuffer& out);
  void decode_imu(std::uint64_t offset, const std::vector<std::uint8_t>& buffer);

  BinaryInput input_;
  std::int32_t compression_ = 0;
  std::uint64_t end_ = 0;  // where the packets end (the data table, or the end of the file)
  std::map<std::int32_t, Aedat4Stream> streams_;
  std::int32_t event_stream_ = -1;
  bool collect_imu_ = false;
  std::vector<std::uint8_t> packet_;
  std::vector<std::uint8_t> plain_;
  std::vector<std::uint64_t> aligned_;  // the packet being decoded, end-aligned
  std::vector<ImuSample> imu_;
  EventValidator validator_;
  std::int64_t last_imu_t_ = INT64_MIN;
};

// All IMU samples of an AEDAT 4 file (one pass over it).
std::vector<ImuSample> read_aedat4_imu(const std::string& path);

}  // namespace imd
