// The object logs: the input read as imd run's objects.csv (tracks) and as a simulated
// recording's objects.txt (each object's box over time).

#include "fuzz_input.hpp"
#include "io/object_tracks_file.hpp"
#include "io/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imd;
  const std::string path = fuzz::as_file(data, size, "objects.csv");
  fuzz::expect_errors([&] { read_object_tracks(path); });
  return fuzz::expect_errors([&] { read_object_boxes(path); });
}
