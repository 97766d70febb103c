#pragma once
// The '%' text header of Prophesee RAW and DAT files: key/value lines, optionally closed by
// "% end". Knows the encoding (evt 2.0 / 3.0) and the sensor size, which newer files state in a
// `format` or `geometry` line and older ones only imply through the camera plugin's name.

#include <map>
#include <optional>
#include <string>

#include "events/sensor_geometry.hpp"
#include "io/binary_input.hpp"

namespace imd {

struct PropheseeHeader {
  std::map<std::string, std::string> fields;  // "% key value..." → fields[key] = "value..."
  std::string encoding;                       // "EVT2", "EVT3", or empty
  std::optional<SensorGeometry> geometry;
};

// Reads the header lines at the start of `input`, leaving it at the first data byte.
PropheseeHeader read_prophesee_header(BinaryInput& input);

// The sensor size of a RAW file: the caller's override, else the header's; else an error.
SensorGeometry raw_file_geometry(const PropheseeHeader& header, std::optional<SensorGeometry> override,
                                 const std::string& path);

}  // namespace imd
