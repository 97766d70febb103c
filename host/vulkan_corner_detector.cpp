#include "vulkan_corner_detector.hpp"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

#include "corner_flags_spv.h"
#include "harris_corners_spv.h"
#include "prepare_events_parallel_spv.h"
#include "prepare_events_spv.h"
#include "sort_keys_spv.h"

namespace imd::vk {

namespace {

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw std::runtime_error(std::string("Vulkan: ") + what + " failed (VkResult " + std::to_string(r) + ")");
}

constexpr std::uint32_t kWorkgroup = 64;

struct PushConstants {
  std::uint32_t width, height, split_polarity, weights_offset;
  std::int32_t k_numerator, k_denominator;
  std::uint32_t step_size;
  std::uint32_t step_first;  // set per step, when the command buffer is recorded
};

// On a CPU device a step of this many events keeps the walks short while the two dispatches and
// barriers per step (~30 µs each on lavapipe) stay a small share (bench_corners measures it).
constexpr std::size_t kCpuDeviceStep = 2048;
constexpr std::size_t kMaxSteps = 4096;  // per batch: each is recorded into the command buffers

// The serial prepare pass's events per dispatch: lavapipe ends an invocation's loops after 65535
// iterations in all (prepare_events.comp).
constexpr std::uint32_t kSerialChunk = 32768;
// The parallel prepare pass's workgroup and the sort's block in shared memory
// (prepare_events_parallel.comp, sort_keys.comp).
constexpr std::uint32_t kPrepareWorkgroup = 256;
constexpr std::uint32_t kSortBlock = 512;

struct BatchParameters {  // std430: uint64 then uint, padded to 16 bytes
  std::uint64_t base_sequence;
  std::uint32_t count;
  std::uint32_t padding;
};

VkShaderModule make_shader(VkDevice device, const std::uint32_t* words, std::size_t bytes) {
  VkShaderModuleCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  info.codeSize = bytes;
  info.pCode = words;
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule");
  return module;
}

// A layout of `count` storage buffers at bindings 0..count-1, and a pipeline layout with it and
// `push_bytes` of push constants.
void make_layouts(VkDevice device, std::uint32_t count, std::uint32_t push_bytes, VkDescriptorSetLayout& set, VkPipelineLayout& pipeline) {
  std::vector<VkDescriptorSetLayoutBinding> bindings(count);
  for (std::uint32_t b = 0; b < count; ++b)
    bindings[b] = {b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo layout{};
  layout.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  layout.bindingCount = count;
  layout.pBindings = bindings.data();
  check(vkCreateDescriptorSetLayout(device, &layout, nullptr, &set), "vkCreateDescriptorSetLayout");
  const VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
  VkPipelineLayoutCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  info.setLayoutCount = 1;
  info.pSetLayouts = &set;
  info.pushConstantRangeCount = 1;
  info.pPushConstantRanges = &push;
  check(vkCreatePipelineLayout(device, &info, nullptr, &pipeline), "vkCreatePipelineLayout");
}

VkPipeline make_pipeline(VkDevice device, VkShaderModule module, VkPipelineLayout layout,
                         const VkSpecializationInfo* specialization = nullptr) {
  VkComputePipelineCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
  info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = specialization;
  info.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline), "vkCreateComputePipelines");
  return pipeline;
}

// A pipeline of each pass of a shader whose PASS specialisation constant (id 0) selects it.
std::vector<VkPipeline> make_pass_pipelines(VkDevice device, VkShaderModule module, VkPipelineLayout layout, int passes) {
  std::vector<VkPipeline> pipelines;
  for (int pass = 0; pass < passes; ++pass) {
    const VkSpecializationMapEntry entry{0, 0, sizeof pass};
    const VkSpecializationInfo specialization{1, &entry, sizeof pass, &pass};
    pipelines.push_back(make_pipeline(device, module, layout, &specialization));
  }
  return pipelines;
}

VkDescriptorSet make_set(VkDevice device, VkDescriptorPool pool, VkDescriptorSetLayout layout, const std::vector<VkBuffer>& buffers) {
  VkDescriptorSetAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  alloc.descriptorPool = pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  check(vkAllocateDescriptorSets(device, &alloc, &set), "vkAllocateDescriptorSets");
  std::vector<VkDescriptorBufferInfo> infos(buffers.size());
  std::vector<VkWriteDescriptorSet> writes(buffers.size());
  for (std::uint32_t b = 0; b < buffers.size(); ++b) {
    infos[b] = {buffers[b], 0, VK_WHOLE_SIZE};
    writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, b, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &infos[b], nullptr};
  }
  vkUpdateDescriptorSets(device, static_cast<std::uint32_t>(writes.size()), writes.data(), 0, nullptr);
  return set;
}

struct PreparePushConstants {
  std::uint32_t width, height, split_polarity, step_size;
  std::uint64_t first_step;
  std::uint32_t chunk_first, chunk_end;  // the serial pass's, set per dispatch
};

struct SortPushConstants {
  std::uint32_t stage, distance;
};

struct FlagsPushConstants {
  std::int64_t threshold;
  std::uint32_t count, padding;
};

void memory_barrier(VkCommandBuffer commands, VkPipelineStageFlags from_stages, VkAccessFlags from, VkPipelineStageFlags to_stages,
                    VkAccessFlags to) {
  const VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, from, to};
  vkCmdPipelineBarrier(commands, from_stages, to_stages, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}

// Records commands once, runs them and waits: the set-up fills.
template <typename Record>
void run_once(VkDevice device, VkQueue queue, VkCommandBuffer commands, VkFence fence, Record record) {
  VkCommandBufferBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(commands, &begin), "vkBeginCommandBuffer");
  record(commands);
  check(vkEndCommandBuffer(commands), "vkEndCommandBuffer");
  VkSubmitInfo submit_info{};
  submit_info.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  submit_info.commandBufferCount = 1;
  submit_info.pCommandBuffers = &commands;
  check(vkQueueSubmit(queue, 1, &submit_info, fence), "vkQueueSubmit");
  check(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  check(vkResetFences(device, 1, &fence), "vkResetFences");
}

}  // namespace

VulkanCornerDetector::VulkanCornerDetector(const VulkanContext& context, SensorGeometry geometry,
                                           const HarrisParameters& parameters, const VulkanCornerOptions& options)
    : context_(context), geometry_(geometry), parameters_(parameters), tables_(HarrisTables::from(parameters)),
      batch_size_(options.batch_size),
      step_size_(options.step_size == 0 ? default_step_size(context, batch_size_) : std::min(options.step_size, batch_size_)),
      steps_((batch_size_ + step_size_ - 1) / std::max<std::size_t>(step_size_, 1)),
      prepare_pass_(options.prepare != PreparePass::automatic ? options.prepare
                    : context.description().type == "cpu" ? PreparePass::serial
                                                           : PreparePass::parallel),
      pixels_(static_cast<std::size_t>(geometry.width) * geometry.height * (parameters.split_polarity ? 2 : 1)),
      history_(0) {
  if (!geometry.valid() || geometry.width > 65535 || geometry.height > 65535)
    throw std::invalid_argument("impossible sensor size " + geometry.to_string());
  if (batch_size_ == 0 || batch_size_ > std::size_t{65535} * kWorkgroup)
    throw std::invalid_argument("batch size must be within 1.." + std::to_string(std::size_t{65535} * kWorkgroup));
  if (options.age_limit < 1 || options.age_limit > kLargestAgeLimit) throw std::invalid_argument("age limit must be within 1..2^32 - 2");
  if (context.description().type == "cpu" && step_size_ > kLongestCpuDeviceStep)
    throw std::invalid_argument("step of " + std::to_string(step_size_) + " events on a CPU Vulkan device (" + context.description().name +
                                "): at most " + std::to_string(kLongestCpuDeviceStep) +
                                ", since it ends a shader invocation's loops after 65,535 iterations");
  if (steps_ > kMaxSteps)
    throw std::invalid_argument("step of " + std::to_string(step_size_) + " events: a batch of " + std::to_string(batch_size_) +
                                " would take more than " + std::to_string(kMaxSteps) + " steps");
  const VkDevice device = context.device();
  history_ = PixelHistory(pixels_);

  surface_ = std::make_unique<Buffer>(context, pixels_ * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                      Buffer::Where::device_local);
  std::vector<std::int32_t> tables = tables_.kernel_x;
  tables.insert(tables.end(), tables_.kernel_y.begin(), tables_.kernel_y.end());
  const auto weights_offset = static_cast<std::uint32_t>(tables.size());
  tables.insert(tables.end(), tables_.weights.begin(), tables_.weights.end());
  table_buffer_ = std::make_unique<Buffer>(context, tables.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, Buffer::Where::host_visible);
  std::memcpy(table_buffer_->mapped(), tables.data(), tables.size() * 4);

  shader_ = make_shader(device, harris_corners_spv, sizeof harris_corners_spv);

  constexpr std::uint32_t kBindings = 6;  // events, surface, previous, scores, tables, batch
  make_layouts(device, kBindings, sizeof(PushConstants), set_layout_, pipeline_layout_);
  for (std::int32_t pass = 0; pass < 2; ++pass) {
    // PASS, RADIUS, SOBEL, Q (the shader's loops get constant trip counts), AGE_LIMIT, WORK.
    const std::array<std::uint32_t, 6> constants{static_cast<std::uint32_t>(pass), static_cast<std::uint32_t>(parameters.radius),
                                                 static_cast<std::uint32_t>(parameters.sobel_size),
                                                 static_cast<std::uint32_t>(parameters.window_events), options.age_limit,
                                                 static_cast<std::uint32_t>(options.work)};
    std::array<VkSpecializationMapEntry, 6> entries{};
    for (std::uint32_t k = 0; k < entries.size(); ++k) entries[k] = {k, k * 4, 4};
    VkSpecializationInfo specialization{static_cast<std::uint32_t>(entries.size()), entries.data(), sizeof constants, constants.data()};
    pipelines_[static_cast<std::size_t>(pass)] = make_pipeline(device, shader_, pipeline_layout_, &specialization);
  }

  VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, static_cast<std::uint32_t>(kBindings * slots_.size())};
  VkDescriptorPoolCreateInfo pool_info{};
  pool_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  pool_info.maxSets = static_cast<std::uint32_t>(slots_.size());
  pool_info.poolSizeCount = 1;
  pool_info.pPoolSizes = &pool_size;
  check(vkCreateDescriptorPool(device, &pool_info, nullptr, &pool_), "vkCreateDescriptorPool");
  VkCommandPoolCreateInfo command_pool_info{};
  command_pool_info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  command_pool_info.queueFamilyIndex = context.queue_family();
  check(vkCreateCommandPool(device, &command_pool_info, nullptr, &command_pool_), "vkCreateCommandPool");

  const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  for (Slot& slot : slots_) {
    slot.events = std::make_unique<Buffer>(context, batch_size_ * 8, storage, Buffer::Where::host_visible);
    slot.previous = std::make_unique<Buffer>(context, batch_size_ * 8, storage, Buffer::Where::host_visible);
    slot.scores = std::make_unique<Buffer>(context, batch_size_ * 8, storage, Buffer::Where::host_visible);
    slot.batch = std::make_unique<Buffer>(context, sizeof(BatchParameters), storage, Buffer::Where::host_visible);
    slot.indirect = std::make_unique<Buffer>(context, steps_ * sizeof(VkDispatchIndirectCommand), VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                                             Buffer::Where::host_visible);
    slot.descriptors = make_set(device, pool_, set_layout_,
                                {slot.events->handle(), surface_->handle(), slot.previous->handle(), slot.scores->handle(),
                                 table_buffer_->handle(), slot.batch->handle()});
    VkCommandBufferAllocateInfo cmd{};
    cmd.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    cmd.commandPool = command_pool_;
    cmd.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cmd.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(device, &cmd, &slot.commands), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fence{};
    fence.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    check(vkCreateFence(device, &fence, nullptr, &slot.fence), "vkCreateFence");
    slot.input.reserve(batch_size_);
  }
  // The surface starts empty (sequence 0 everywhere): one fill, then the slots' own recordings.
  run_once(device, context.queue(), slots_[0].commands, slots_[0].fence,
           [&](VkCommandBuffer c) { vkCmdFillBuffer(c, surface_->handle(), 0, VK_WHOLE_SIZE, 0); });
  check(vkResetCommandPool(device, command_pool_, 0), "vkResetCommandPool");
  const PushConstants constants{geometry.width,
                                geometry.height,
                                parameters.split_polarity ? 1u : 0u,
                                weights_offset,
                                static_cast<std::int32_t>(tables_.k_numerator),
                                static_cast<std::int32_t>(kKDenominator),
                                static_cast<std::uint32_t>(step_size_),
                                0};
  static_assert(sizeof constants == sizeof push_constants_);
  std::memcpy(push_constants_.data(), &constants, sizeof constants);
  VkCommandBufferBeginInfo reusable{};
  reusable.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  for (Slot& slot : slots_) {
    check(vkBeginCommandBuffer(slot.commands, &reusable), "vkBeginCommandBuffer");
    // Everything submitted before (the previous batch, the fill) is done with the surface.
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                            VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT};
    vkCmdPipelineBarrier(slot.commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &barrier, 0, nullptr, 0, nullptr);
    vkCmdBindDescriptorSets(slot.commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_, 0, 1, &slot.descriptors, 0, nullptr);
    vkCmdPushConstants(slot.commands, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof constants, &constants);
    // Per step: the surface takes the step's events, then they are scored; the next step's
    // update waits for the scoring's reads. Steps beyond a short batch dispatch no workgroups.
    VkMemoryBarrier surface_written{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT,
                                    VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT};
    VkMemoryBarrier surface_read{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_READ_BIT, VK_ACCESS_SHADER_WRITE_BIT};
    for (std::size_t k = 0; k < steps_; ++k) {
      if (k > 0)
        vkCmdPipelineBarrier(slot.commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                             &surface_read, 0, nullptr, 0, nullptr);
      const auto first = static_cast<std::uint32_t>(k * step_size_);
      vkCmdPushConstants(slot.commands, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, offsetof(PushConstants, step_first),
                         sizeof first, &first);
      const VkDeviceSize groups = k * sizeof(VkDispatchIndirectCommand);
      vkCmdBindPipeline(slot.commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_[0]);
      vkCmdDispatchIndirect(slot.commands, slot.indirect->handle(), groups);
      vkCmdPipelineBarrier(slot.commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                           &surface_written, 0, nullptr, 0, nullptr);
      vkCmdBindPipeline(slot.commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_[1]);
      vkCmdDispatchIndirect(slot.commands, slot.indirect->handle(), groups);
    }
    // Scores become visible to the host once the fence signals.
    VkMemoryBarrier to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT};
    vkCmdPipelineBarrier(slot.commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &to_host, 0,
                         nullptr, 0, nullptr);
    check(vkEndCommandBuffer(slot.commands), "vkEndCommandBuffer");
  }
}

std::size_t VulkanCornerDetector::default_step_size(const VulkanContext& context, std::size_t batch_size) {
  return context.description().type == "cpu" ? std::min(batch_size, kCpuDeviceStep) : batch_size;
}

struct VulkanCornerDetector::DeviceSide {
  VkDevice device;
  CallerBuffers caller;
  std::unique_ptr<Buffer> packed, previous, batch, last_sequence, last_step, status;
  std::unique_ptr<Buffer> keys;  // the parallel pass's sorted (pixel, index) keys
  std::vector<VkShaderModule> shaders;
  VkDescriptorSetLayout prepare_set_layout = VK_NULL_HANDLE, sort_set_layout = VK_NULL_HANDLE, flags_set_layout = VK_NULL_HANDLE;
  VkPipelineLayout prepare_layout = VK_NULL_HANDLE, sort_layout = VK_NULL_HANDLE, flags_layout = VK_NULL_HANDLE;
  // The serial pass's two pipelines (links, marks) or the parallel pass's three (keys, links,
  // carried state).
  std::vector<VkPipeline> prepare;
  std::vector<VkPipeline> sort;  // sort_keys.comp's three passes (the parallel pass only)
  VkPipeline flags = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet prepare_set = VK_NULL_HANDLE, sort_set = VK_NULL_HANDLE, score_set = VK_NULL_HANDLE, flags_set = VK_NULL_HANDLE;

  ~DeviceSide() {
    if (pool) vkDestroyDescriptorPool(device, pool, nullptr);
    for (VkPipeline p : prepare) vkDestroyPipeline(device, p, nullptr);
    for (VkPipeline p : sort) vkDestroyPipeline(device, p, nullptr);
    if (flags) vkDestroyPipeline(device, flags, nullptr);
    for (VkPipelineLayout l : {prepare_layout, sort_layout, flags_layout})
      if (l) vkDestroyPipelineLayout(device, l, nullptr);
    for (VkDescriptorSetLayout l : {prepare_set_layout, sort_set_layout, flags_set_layout})
      if (l) vkDestroyDescriptorSetLayout(device, l, nullptr);
    for (VkShaderModule m : shaders) vkDestroyShaderModule(device, m, nullptr);
  }
  VkShaderModule shader(const std::uint32_t* words, std::size_t bytes) { return shaders.emplace_back(make_shader(device, words, bytes)); }
};

VulkanCornerDetector::VulkanCornerDetector(const VulkanContext& context, SensorGeometry geometry, const HarrisParameters& parameters,
                                           const CallerBuffers& buffers, const VulkanCornerOptions& options)
    : VulkanCornerDetector(context, geometry, parameters, options) {
  if (!buffers.events || !buffers.scores || !buffers.corners) throw std::invalid_argument("caller buffers: a null VkBuffer");
  const VkDevice device = context.device();
  device_side_ = std::make_unique<DeviceSide>();
  DeviceSide& d = *device_side_;
  d.device = device;
  d.caller = buffers;
  const bool parallel = prepare_pass_ == PreparePass::parallel;
  const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  d.packed = std::make_unique<Buffer>(context, batch_size_ * 8, storage, Buffer::Where::device_local);
  d.previous = std::make_unique<Buffer>(context, batch_size_ * 8, storage, Buffer::Where::device_local);
  d.batch = std::make_unique<Buffer>(context, sizeof(BatchParameters), storage, Buffer::Where::device_local);
  d.last_sequence = std::make_unique<Buffer>(context, pixels_ * 8, storage, Buffer::Where::device_local);
  d.last_step = std::make_unique<Buffer>(context, pixels_ * 8, storage, Buffer::Where::device_local);
  d.status = std::make_unique<Buffer>(context, 4, storage, Buffer::Where::host_visible);
  std::memset(d.status->mapped(), 0, 4);
  std::vector<VkBuffer> prepare_buffers{buffers.events,         d.packed->handle(), d.previous->handle(), d.last_sequence->handle(),
                                        d.last_step->handle(), d.batch->handle(),  d.status->handle()};
  if (parallel) {
    d.keys = std::make_unique<Buffer>(context, std::max<std::size_t>(kSortBlock, std::bit_ceil(batch_size_)) * 8, storage,
                                      Buffer::Where::device_local);
    prepare_buffers.push_back(d.keys->handle());
  }
  const auto prepare_bindings = static_cast<std::uint32_t>(prepare_buffers.size());
  make_layouts(device, prepare_bindings, sizeof(PreparePushConstants), d.prepare_set_layout, d.prepare_layout);
  make_layouts(device, 2, sizeof(FlagsPushConstants), d.flags_set_layout, d.flags_layout);
  if (parallel) {
    make_layouts(device, 1, sizeof(SortPushConstants), d.sort_set_layout, d.sort_layout);
    d.prepare = make_pass_pipelines(device, d.shader(prepare_events_parallel_spv, sizeof prepare_events_parallel_spv), d.prepare_layout, 3);
    d.sort = make_pass_pipelines(device, d.shader(sort_keys_spv, sizeof sort_keys_spv), d.sort_layout, 3);
  } else {
    d.prepare = make_pass_pipelines(device, d.shader(prepare_events_spv, sizeof prepare_events_spv), d.prepare_layout, 2);
  }
  d.flags = make_pipeline(device, d.shader(corner_flags_spv, sizeof corner_flags_spv), d.flags_layout);
  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, prepare_bindings + 1 + 6 + 2};
  VkDescriptorPoolCreateInfo pool_info{};
  pool_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  pool_info.maxSets = 4;
  pool_info.poolSizeCount = 1;
  pool_info.pPoolSizes = &size;
  check(vkCreateDescriptorPool(device, &pool_info, nullptr, &d.pool), "vkCreateDescriptorPool");
  d.prepare_set = make_set(device, d.pool, d.prepare_set_layout, prepare_buffers);
  if (parallel) d.sort_set = make_set(device, d.pool, d.sort_set_layout, {d.keys->handle()});
  d.score_set = make_set(device, d.pool, set_layout_,
                         {d.packed->handle(), surface_->handle(), d.previous->handle(), buffers.scores, table_buffer_->handle(),
                          d.batch->handle()});
  d.flags_set = make_set(device, d.pool, d.flags_set_layout, {buffers.scores, buffers.corners});
  // What the host path keeps per pixel starts as it does there: never fired, no step.
  VkCommandBufferAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  alloc.commandPool = command_pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer init = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(device, &alloc, &init), "vkAllocateCommandBuffers");
  run_once(device, context.queue(), init, slots_[0].fence, [&](VkCommandBuffer c) {
    vkCmdFillBuffer(c, d.last_sequence->handle(), 0, VK_WHOLE_SIZE, 0);
    vkCmdFillBuffer(c, d.last_step->handle(), 0, VK_WHOLE_SIZE, 0xFFFFFFFFu);
  });
  vkFreeCommandBuffers(device, command_pool_, 1, &init);
}

void VulkanCornerDetector::record(VkCommandBuffer commands, std::uint32_t count) {
  if (!device_side_) throw std::logic_error("record() needs a corner detector made on the caller's buffers");
  if (count > batch_size_)
    throw std::invalid_argument("record: " + std::to_string(count) + " events, the batch size is " + std::to_string(batch_size_));
  if (count == 0) return;
  const DeviceSide& d = *device_side_;
  const BatchParameters batch{sequence_, count, 0};
  PreparePushConstants prepare{geometry_.width, geometry_.height, parameters_.split_polarity ? 1u : 0u,
                               static_cast<std::uint32_t>(step_size_), steps_begun_, 0, count};
  sequence_ += count;
  steps_begun_ += steps_;
  const VkPipelineStageFlags compute = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, transfer = VK_PIPELINE_STAGE_TRANSFER_BIT;
  // The caller's writes of the events, and the batch before, which read what this one rewrites.
  memory_barrier(commands, compute | transfer | VK_PIPELINE_STAGE_HOST_BIT,
                 VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_HOST_WRITE_BIT, compute | transfer,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT);
  vkCmdUpdateBuffer(commands, d.batch->handle(), 0, sizeof batch, &batch);
  memory_barrier(commands, transfer, VK_ACCESS_TRANSFER_WRITE_BIT, compute, VK_ACCESS_SHADER_READ_BIT);
  vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.prepare_layout, 0, 1, &d.prepare_set, 0, nullptr);
  vkCmdPushConstants(commands, d.prepare_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof prepare, &prepare);
  const auto shader_written = [&] {
    memory_barrier(commands, compute, VK_ACCESS_SHADER_WRITE_BIT, compute, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
  };
  if (prepare_pass_ == PreparePass::serial) {
    // Forward through the chunks in order, then back through them last to first.
    const std::uint32_t chunks = (count + kSerialChunk - 1) / kSerialChunk;
    for (std::uint32_t k = 0; k < 2 * chunks; ++k) {
      const std::uint32_t chunk = k < chunks ? k : 2 * chunks - 1 - k;
      if (k > 0) shader_written();
      if (k == 0 || k == chunks) vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.prepare[k < chunks ? 0 : 1]);
      prepare.chunk_first = chunk * kSerialChunk;
      prepare.chunk_end = std::min(count, prepare.chunk_first + kSerialChunk);
      vkCmdPushConstants(commands, d.prepare_layout, VK_SHADER_STAGE_COMPUTE_BIT, offsetof(PreparePushConstants, chunk_first),
                         2 * sizeof(std::uint32_t), &prepare.chunk_first);
      vkCmdDispatch(commands, 1, 1, 1);
    }
  } else {
    // Keys for a power-of-two run, sorted, then links and marks, then the carried state.
    const std::uint32_t run = std::max(kSortBlock, std::bit_ceil(count)), blocks = run / kSortBlock;
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.prepare[0]);
    vkCmdDispatch(commands, run / kPrepareWorkgroup, 1, 1);
    shader_written();
    vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.sort_layout, 0, 1, &d.sort_set, 0, nullptr);
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.sort[0]);
    vkCmdDispatch(commands, blocks, 1, 1);
    for (std::uint32_t stage = 2 * kSortBlock; stage <= run; stage *= 2) {
      for (std::uint32_t distance = stage / 2; distance >= kSortBlock; distance /= 2) {
        shader_written();
        const SortPushConstants wide{stage, distance};
        vkCmdPushConstants(commands, d.sort_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof wide, &wide);
        vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.sort[1]);
        vkCmdDispatch(commands, blocks, 1, 1);
      }
      shader_written();
      vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.sort[2]);
      vkCmdDispatch(commands, blocks, 1, 1);
    }
    shader_written();
    vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.prepare_layout, 0, 1, &d.prepare_set, 0, nullptr);
    vkCmdPushConstants(commands, d.prepare_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof prepare, &prepare);
    const std::uint32_t groups = (count + kPrepareWorkgroup - 1) / kPrepareWorkgroup;
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.prepare[1]);
    vkCmdDispatch(commands, groups, 1, 1);
    shader_written();
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.prepare[2]);
    vkCmdDispatch(commands, groups, 1, 1);
  }
  shader_written();
  // The steps, as the host path records them (vkCmdDispatch: the counts are known now).
  vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_, 0, 1, &d.score_set, 0, nullptr);
  vkCmdPushConstants(commands, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push_constants_, push_constants_.data());
  for (std::size_t first = 0; first < count; first += step_size_) {
    if (first > 0) memory_barrier(commands, compute, VK_ACCESS_SHADER_READ_BIT, compute, VK_ACCESS_SHADER_WRITE_BIT);
    const auto step_first = static_cast<std::uint32_t>(first);
    vkCmdPushConstants(commands, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, offsetof(PushConstants, step_first), sizeof step_first,
                       &step_first);
    const auto groups = static_cast<std::uint32_t>((std::min<std::size_t>(step_size_, count - first) + kWorkgroup - 1) / kWorkgroup);
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_[0]);
    vkCmdDispatch(commands, groups, 1, 1);
    memory_barrier(commands, compute, VK_ACCESS_SHADER_WRITE_BIT, compute, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_[1]);
    vkCmdDispatch(commands, groups, 1, 1);
  }
  memory_barrier(commands, compute, VK_ACCESS_SHADER_WRITE_BIT, compute, VK_ACCESS_SHADER_READ_BIT);
  const FlagsPushConstants flags{tables_.threshold, count, 0};
  vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.flags);
  vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_COMPUTE, d.flags_layout, 0, 1, &d.flags_set, 0, nullptr);
  vkCmdPushConstants(commands, d.flags_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof flags, &flags);
  vkCmdDispatch(commands, (count + kWorkgroup - 1) / kWorkgroup, 1, 1);
  // For whatever the caller does next with the scores and flags.
  memory_barrier(commands, compute, VK_ACCESS_SHADER_WRITE_BIT, compute | transfer | VK_PIPELINE_STAGE_HOST_BIT,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_HOST_READ_BIT);
}

std::uint64_t VulkanCornerDetector::events_outside_sensor() const {
  return device_side_ ? *static_cast<const std::uint32_t*>(device_side_->status->mapped()) : 0;
}

VulkanCornerDetector::~VulkanCornerDetector() {
  const VkDevice device = context_.device();
  vkDeviceWaitIdle(device);
  for (Slot& slot : slots_)
    if (slot.fence) vkDestroyFence(device, slot.fence, nullptr);
  if (command_pool_) vkDestroyCommandPool(device, command_pool_, nullptr);
  if (pool_) vkDestroyDescriptorPool(device, pool_, nullptr);
  for (VkPipeline p : pipelines_)
    if (p) vkDestroyPipeline(device, p, nullptr);
  if (pipeline_layout_) vkDestroyPipelineLayout(device, pipeline_layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(device, set_layout_, nullptr);
  if (shader_) vkDestroyShaderModule(device, shader_, nullptr);
}

void VulkanCornerDetector::prepare(Slot& slot, EventSpan batch) {
  const std::uint64_t base = sequence_;
  const std::uint64_t first_step = steps_begun_;
  steps_begun_ += steps_;
  slot.input.assign(batch.begin(), batch.end());
  prepare_on_host(batch, geometry_, parameters_.split_polarity, {base, first_step, step_size_}, history_,
                  static_cast<std::uint32_t*>(slot.events->mapped()), static_cast<std::uint64_t*>(slot.previous->mapped()));
  sequence_ += batch.size();
  const BatchParameters parameters{base, static_cast<std::uint32_t>(batch.size()), 0};
  std::memcpy(slot.batch->mapped(), &parameters, sizeof parameters);
  auto* groups = static_cast<VkDispatchIndirectCommand*>(slot.indirect->mapped());
  for (std::size_t k = 0; k < steps_; ++k) {
    const std::size_t first = k * step_size_, events = first < batch.size() ? std::min(step_size_, batch.size() - first) : 0;
    groups[k] = {static_cast<std::uint32_t>((events + kWorkgroup - 1) / kWorkgroup), 1, 1};
  }
}

void VulkanCornerDetector::submit(Slot& slot) {
  VkSubmitInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  info.commandBufferCount = 1;
  info.pCommandBuffers = &slot.commands;
  check(vkQueueSubmit(context_.queue(), 1, &info, slot.fence), "vkQueueSubmit");
  slot.busy = true;
}

void VulkanCornerDetector::collect(Slot& slot, std::vector<CornerEvent>& out) {
  check(vkWaitForFences(context_.device(), 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  check(vkResetFences(context_.device(), 1, &slot.fence), "vkResetFences");
  slot.busy = false;
  const auto* scores = static_cast<const std::int64_t*>(slot.scores->mapped());
  for (std::size_t j = 0; j < slot.input.size(); ++j) out.push_back({slot.input[j], scores[j], scores[j] > tables_.threshold});
}

void VulkanCornerDetector::process(EventSpan events, std::vector<CornerEvent>& out) {
  if (device_side_) throw std::logic_error("a corner detector on the caller's buffers takes its events through record()");
  for (std::size_t start = 0; start < events.size(); start += batch_size_) {
    Slot& slot = slots_[next_slot_];
    next_slot_ = (next_slot_ + 1) % slots_.size();
    if (slot.busy) collect(slot, out);  // the batch before the previous one
    prepare(slot, events.subspan(start, std::min(batch_size_, events.size() - start)));
    submit(slot);
  }
  // Hand out what is still on the device, oldest first.
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    Slot& slot = slots_[(next_slot_ + k) % slots_.size()];
    if (slot.busy) collect(slot, out);
  }
}

}  // namespace imd::vk
