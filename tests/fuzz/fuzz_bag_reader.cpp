// Fuzz target of the bag containers: the first byte picks the file's kind (ROS 1 .bag, .mcap or
// .db3), the rest is the file; it is opened, its topics listed and every message read.

#include <array>
#include <string>

#include "fuzz_input.hpp"
#include "io/bag/bag_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imd;
  if (size == 0) return 0;
  static const std::array<std::string, 3> kNames = {"input.bag", "input.mcap", "input.db3"};
  const std::string& name = kNames[data[0] % kNames.size()];
  return fuzz::expect_errors([&] {
    auto bag = open_bag(fuzz::as_file(data + 1, size - 1, name));
    std::string listing;
    for (const BagTopic& t : bag->topics()) listing += t.name + " " + t.type + "\n";
    BagMessage m;
    while (bag->next(m)) {
    }
  });
}
