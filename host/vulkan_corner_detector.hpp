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
#include "prepare_pass.hpp"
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

// How record() makes its pass over a batch before scoring (prepare_pass.hpp says what the pass
// gives; both forms give exactly that): serial, one invocation walking the batch in order, or
// parallel, the batch's events sorted by pixel on the device and each compared with its
// neighbours. Automatic: serial on a CPU device, where it is the faster (bench_device_prepare),
// parallel elsewhere.
enum class PreparePass : std::uint32_t { automatic = 0, serial = 1, parallel = 2 };

// The longest step on a CPU device: lavapipe ends a shader invocation's loops after 65,535
// iterations in all, and an event's walk back through a dense window can take as many as its
// step has events, so a longer step would leave scores silently wrong.
inline constexpr std::size_t kLongestCpuDeviceStep = 32768;

// How the Vulkan corner stage batches its work (none of it changes a score).
struct VulkanCornerOptions {
  std::size_t batch_size = 65536;  // events per upload: a transport unit, results do not depend on it
  std::size_t step_size = 0;       // events per surface update; 0: default_step_size; at most kLongestCpuDeviceStep on a CPU device
  std::uint32_t age_limit = kLargestAgeLimit;  // ages saturate here (tests lower it)
  ShaderWork work = ShaderWork::score;         // the floors are for bench_corners only
  PreparePass prepare = PreparePass::automatic;  // record()'s pass over a batch (tests and benches force one)
};

// The device-side interface's buffers, which the caller owns (as a GPU event-vision system's own
// stages do), each large enough for a batch: batch_size events.
struct CallerBuffers {
  VkBuffer events = VK_NULL_HANDLE;   // imd::Event records (16 bytes), read from offset 0
  VkBuffer scores = VK_NULL_HANDLE;   // one int64 score per event, written
  VkBuffer corners = VK_NULL_HANDLE;  // one uint32 per event, written: 1 for a corner, else 0
};

// The corner stage on a Vulkan device: the same scores as the CPU reference, event for event.
class VulkanCornerDetector : public CornerDetector {
 public:
  // The host interface: process() takes events from the host and returns their scores.
  VulkanCornerDetector(const VulkanContext& context, SensorGeometry geometry, const HarrisParameters& parameters,
                       const VulkanCornerOptions& options = {});
  // The device-side interface (record()) on the caller's buffers, for a caller whose events are
  // on the device already; typically with a context on the caller's own device (BorrowedDevice).
  // The buffers need STORAGE_BUFFER usage. process() is not available on such a detector.
  VulkanCornerDetector(const VulkanContext& context, SensorGeometry geometry, const HarrisParameters& parameters,
                       const CallerBuffers& buffers, const VulkanCornerOptions& options = {});
  // The step a device gets when none is asked for: short on CPU devices, the batch elsewhere.
  static std::size_t default_step_size(const VulkanContext& context, std::size_t batch_size);
  std::size_t step_size() const { return step_size_; }  // events per surface update, as chosen
  // The pass over a batch that record() makes, as chosen (serial or parallel); process() makes
  // it on the host.
  PreparePass prepare_pass() const { return prepare_pass_; }
  ~VulkanCornerDetector() override;
  VulkanCornerDetector(const VulkanCornerDetector&) = delete;
  VulkanCornerDetector& operator=(const VulkanCornerDetector&) = delete;

  void process(EventSpan events, std::vector<CornerEvent>& out) override;

  // Records into the caller's command buffer the corner stage for the first `count` (at most
  // batch_size) events of buffers.events: their scores and corner flags land in buffers.scores
  // and buffers.corners, exactly the CPU path's, continuing the surface of the batches recorded
  // before. Synchronisation, all recorded here: the commands wait for earlier transfer, compute
  // and host writes (so the caller's writes of the events are seen) and for the batch recorded
  // before; the scores and flags are visible to compute, transfer and host reads recorded or
  // done after it. Command buffers must run on the context's queue in the order they were
  // recorded, each exactly once. The caller may rewrite buffers.events once this batch's
  // commands have run (a later command in the same queue, or after its fence).
  void record(VkCommandBuffer commands, std::uint32_t count);
  // Events recorded so far that lay outside the sensor (each was scored at the nearest pixel
  // inside, a meaningless score): read once the caller's submissions have completed.
  std::uint64_t events_outside_sensor() const;

 private:
  struct DeviceSide;  // the record() path's pipelines, sets and device-resident host state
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
  PreparePass prepare_pass_;
  std::size_t pixels_;        // surface pixels, both planes with split polarity
  PixelHistory history_;      // the host's pass over each batch (process() only)
  std::uint64_t sequence_ = 0;
  std::uint64_t steps_begun_ = 0;
  std::array<std::uint32_t, 8> push_constants_{};  // the scoring pass's, step_first last
  std::unique_ptr<DeviceSide> device_side_;
};

}  // namespace imd::vk
