// One fuzz target per event format: the input as a file of that format (IMD_FUZZ_FORMAT, set by
// CMake), read to its end by the reader imd opens for it.

#include "events/event.hpp"
#include "fuzz_input.hpp"
#include "io/event_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imd;
  return fuzz::expect_errors([&] {
    ReadOptions o;
    o.format = parse_format_name(IMD_FUZZ_FORMAT);
    // Text and YARP carry no sensor size of their own, so they get one.
    if (*o.format == EventFormat::yarp || *o.format == EventFormat::text) o.geometry = SensorGeometry{640, 480};
    auto reader = open_event_reader(fuzz::as_file(data, size, "input"), o);
    EventBuffer block(4096);
    while (reader->read(block) != 0) {
    }
  });
}
