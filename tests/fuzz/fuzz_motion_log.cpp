// The robot's motion logs: the input as a joint encoder log and as an IMU log.

#include "fuzz_input.hpp"
#include "io/proprioception_logs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imd;
  const std::string path = fuzz::as_file(data, size, "log.txt");
  fuzz::expect_errors([&] { read_joint_log(path); });
  return fuzz::expect_errors([&] { read_imu_log(path); });
}
