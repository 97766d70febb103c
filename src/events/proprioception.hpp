#pragma once
// The robot's own motion sensors, the second input of the pipeline beside events: joint encoder
// positions and IMU samples, both on the events' microsecond clock.

#include <array>
#include <cstdint>
#include <vector>

namespace imd {

// One encoder reading of all joints (degrees), e.g. the iCub head's six: neck pitch, roll, yaw;
// eyes tilt, version, vergence.
struct JointSample {
  std::int64_t t = 0;     // µs, the events' clock
  std::vector<double> q;  // one angle per joint, degrees
};

// One IMU reading; imd uses its gyroscope.
struct ImuSample {
  std::int64_t t = 0;                        // µs, the events' clock
  float temperature = 0;                     // °C (0 where the source has none)
  std::array<float, 3> accelerometer{};      // g
  std::array<float, 3> gyroscope{};          // °/s
  std::array<float, 3> magnetometer{};       // µT
};

}  // namespace imd
