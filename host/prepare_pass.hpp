#pragma once
// The pass over a batch that the Vulkan corner shader needs before it scores: each event packed
// as the shader reads it, linked to the previous event at its pixel (`previous`), and marked when
// it is its pixel's last of its step (that event alone writes the surface in the step's update).
// VulkanCornerDetector::process() runs it here, on the host; record() runs its shader forms,
// shaders/prepare_events.comp (serial) and prepare_events_parallel.comp, which give the same.

#include <cstdint>
#include <vector>

#include "events/event.hpp"
#include "events/sensor_geometry.hpp"

namespace imd::vk {

// What the pass carries from batch to batch, per surface pixel (both planes with split polarity).
struct PixelHistory {
  explicit PixelHistory(std::size_t pixels) : last_sequence(pixels, 0), last_step(pixels, ~std::uint64_t{0}) {}
  std::vector<std::uint64_t> last_sequence;  // the newest event's sequence number; 0: none yet
  // The step of the first of the pixel's events in the latest batch that had any; ~0: none yet.
  // (The pass walks each batch backwards; batches' step numbers never overlap, so only a
  // pixel's events within one batch compare equal.)
  std::vector<std::uint64_t> last_step;
};

// Where a batch lies in the stream.
struct BatchPlace {
  std::uint64_t base_sequence = 0;  // the sequence number of the event before the batch's first
  std::uint64_t first_step = 0;     // the number of the batch's first step
  std::size_t step_size = 1;        // events per step
};

// Runs the pass over `batch`: writes two words per event to `packed` (x | y << 16, then polarity
// | last-of-step << 1) and one sequence number per event to `previous`, and updates `history`.
// Throws std::invalid_argument for an event outside `geometry`, with `history` part-updated
// (the pipeline refuses such packets before any stage runs).
void prepare_on_host(EventSpan batch, SensorGeometry geometry, bool split_polarity, const BatchPlace& place, PixelHistory& history,
                     std::uint32_t* packed, std::uint64_t* previous);

}  // namespace imd::vk
