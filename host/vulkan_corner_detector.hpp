#pragma once
// The corner stage on a Vulkan device: events go up in batches, the surface stays on the device,
// and every event gets exactly the score the CPU reference gives it (the batch is only a
// transport unit). Pipelines, buffers and command buffers are made once; two batch slots let the
// host prepare batch k+1 while the device computes batch k.
//
// The device works through a batch in steps: each step updates the surface once, then scores its
// events, each walking back from the surface to its own moment. A walk is as long as the number of
// the step's later events at a window pixel, so on a CPU device (lavapipe), whose SIMD lanes wait
// for the longest walk, short steps pay; a real GPU wants the whole batch in one step.

#include <array>
#include <memory>
#include <vector>

#include "corners/corner_detector.hpp"
#include "corners/harris_parameters.hpp"
#include "events/sensor_geometry.hpp"
#include "vulkan_buffer.hpp"
#include "vulkan_context.hpp"

namespace imd::vk {

// What the device computes per event: the score, or, for bench_corners' floors only, nothing past
// reading the event (the host's work, transfers and dispatches alone) or the window's ages. The
// floors' outputs are not scores.
enum class ShaderWork : std::uint32_t { score = 0, none = 1, window = 2 };

// The device keeps ages (events since a pixel fired) in 32 bits, saturated at the age limit, and
// decides the rare window whose patch reaches into saturated ages on 64-bit sequence numbers.
// The largest limit lies below the never-fired mark; only tests lower it, to exercise that path.
inline constexpr std::uint32_t kLargestAgeLimit = 0xFFFFFFFEu;

struct VulkanCornerOptions {
  std::size_t batch_size = 65536;  // events per upload: a transport unit, results do not depend on it
  std::size_t step_size = 0;       // events per surface update; 0: default_step_size
  std::uint32_t age_limit = kLargestAgeLimit;
  ShaderWork work = ShaderWork::score;
};

class VulkanCornerDetector : public CornerDetector {
 public:
  VulkanCornerDetector(const VulkanContext& context, SensorGeometry geometry, const HarrisParameters& parameters,
                       const VulkanCornerOptions& options = {});
  // The step a device gets when none is asked for: short on CPU devices, the batch elsewhere.
  static std::size_t default_step_size(const VulkanContext& context, std::size_t batch_size);
  std::size_t step_size() const { return step_size_; }
  ~VulkanCornerDetector() override;
  VulkanCornerDetector(const VulkanCornerDetector&) = delete;
  VulkanCornerDetector& operator=(const VulkanCornerDetector&) = delete;

  void process(EventSpan events, std::vector<CornerEvent>& out) override;

 private:
  struct Slot {
    std::unique_ptr<Buffer> events, previous, scores, batch, indirect;
    VkDescriptorSet descriptors = VK_NULL_HANDLE;
    VkCommandBuffer commands = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    EventBuffer input;  // the batch's events, for the output records
    bool busy = false;
  };
  void prepare(Slot& slot, EventSpan batch);
  void submit(Slot& slot);
  void collect(Slot& slot, std::vector<CornerEvent>& out);

  const VulkanContext& context_;
  SensorGeometry geometry_;
  HarrisParameters parameters_;
  HarrisTables tables_;
  std::size_t batch_size_;
  std::size_t step_size_;
  std::size_t steps_;  // per batch, at most
  std::unique_ptr<Buffer> surface_, table_buffer_;
  VkShaderModule shader_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout pipeline_layout_ = VK_NULL_HANDLE;
  std::array<VkPipeline, 2> pipelines_{};
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  std::array<Slot, 2> slots_;
  std::size_t next_slot_ = 0;
  // The host's pass over each batch: the sequence number of the newest event at each pixel
  // (for the `previous` links) and the step that last touched it (for the last-at-pixel marks).
  std::vector<std::uint64_t> last_sequence_;
  std::vector<std::uint64_t> last_step_;
  std::uint64_t sequence_ = 0;
  std::uint64_t steps_begun_ = 0;
};

}  // namespace imd::vk
