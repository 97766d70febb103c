#pragma once
// HDF5 event files in the DSEC layout: datasets events/x, events/y (uint16), events/t (µs from
// t_offset), events/p (0/1), the scalar t_offset (µs) and ms_to_idx (index of the first event of
// each millisecond). Read in hyperslab blocks, so memory stays constant. DSEC's sensor is
// 640x480, the size assumed when none is given.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/decoding_stream.hpp"
#include "io/event_validator.hpp"

namespace imd {

class DsecHdf5Reader : public DecodingStream {
 public:
  // `reorder_window_us`: how far back in time an event may be (io/event_validator.hpp); 0 strict.
  DsecHdf5Reader(const std::string& path, std::optional<SensorGeometry> geometry, std::int64_t reorder_window_us = 0);
  ~DsecHdf5Reader() override;
  std::uint64_t event_count() const { return count_; }
  double fraction_done() const override { return count_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(count_); }

 protected:
  bool decode_more(EventBuffer& out) override;

 private:
  std::int64_t file_ = -1;
  std::int64_t datasets_[4] = {-1, -1, -1, -1};  // x, y, t, p
  std::uint64_t count_ = 0;
  std::uint64_t done_ = 0;
  std::int64_t t_offset_ = 0;
  std::vector<std::uint16_t> x_, y_;
  std::vector<std::int64_t> t_;
  std::vector<std::uint8_t> p_;
  EventValidator validator_;
};

}  // namespace imd
