#include "prepare_pass.hpp"

#include <stdexcept>

namespace imd::vk {

void prepare_on_host(EventSpan batch, SensorGeometry geometry, bool split_polarity, const BatchPlace& place, PixelHistory& history,
                     std::uint32_t* packed, std::uint64_t* previous) {
  const std::size_t plane = static_cast<std::size_t>(geometry.width) * geometry.height;
  const auto pixel_of = [&](const Event& e) {
    return (split_polarity ? e.p * plane : 0) + static_cast<std::size_t>(e.y) * geometry.width + e.x;
  };
  for (std::size_t j = 0; j < batch.size(); ++j) {
    const Event& e = batch[j];
    if (!geometry.contains(e.x, e.y)) throw std::invalid_argument("event outside the sensor");
    const std::size_t pixel = pixel_of(e);
    previous[j] = history.last_sequence[pixel];
    history.last_sequence[pixel] = place.base_sequence + j + 1;
    packed[2 * j] = static_cast<std::uint32_t>(e.x) | (static_cast<std::uint32_t>(e.y) << 16);
    packed[2 * j + 1] = e.p & 1u;
  }
  // Walking back, the first event met at a pixel in each step is the step's last there.
  for (std::size_t j = batch.size(); j-- > 0;) {
    const std::size_t pixel = pixel_of(batch[j]);
    const std::uint64_t step = place.first_step + j / place.step_size;
    if (history.last_step[pixel] != step) {
      history.last_step[pixel] = step;
      packed[2 * j + 1] |= 2u;
    }
  }
}

}  // namespace imd::vk
