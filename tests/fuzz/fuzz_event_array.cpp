// imd's per-event arrays: the input read as labels, image velocities, corner scores, flow
// events (.imdflow), labelled events (.imdlab) and object ids.

#include <vector>

#include "fuzz_input.hpp"
#include "io/event_array_format.hpp"

namespace {

template <typename T>
void read_as(const std::string& path) {
  imd::fuzz::expect_errors([&] {
    imd::EventArrayReader<T> reader(path);
    std::vector<T> block(1024);
    while (reader.read(block) != 0) {
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = imd::fuzz::as_file(data, size, "array.imdarr");
  read_as<imd::EventLabel>(path);
  read_as<imd::ImageVelocity>(path);
  read_as<std::int64_t>(path);
  read_as<imd::FlowEvent>(path);
  read_as<imd::LabelledEvent>(path);
  read_as<imd::ObjectId>(path);
  return 0;
}
