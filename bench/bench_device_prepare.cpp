// The device-side interface's pass over a batch (VulkanCornerOptions::prepare): serial (one
// invocation) against parallel (sorted by pixel), interleaved round by round, each with its
// ratio to the serial pass of the same run; and the host's form of the pass (prepare_on_host,
// what process() runs per batch) in ns per event.
//
// A run records every batch of the input into one command buffer, as a GPU pipeline would:
// copied from a staging buffer into the stage's input, then record(). Two groups:
//   "pass": ShaderWork::none and one step per batch, so the pass is nearly all the work (the
//           scoring shader still reads each event);
//   "record": the whole corner stage, scores and flags, with the device's default step.
//
//   build/bin/bench_device_prepare [--data DIR] [--seconds S] [--batch N] [--rounds R] [--json FILE]

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_harness.hpp"
#include "io/event_files.hpp"
#include "io/native_format.hpp"
#include "io/recording.hpp"
#include "prepare_pass.hpp"
#include "sim/simulator.hpp"
#include "vulkan_buffer.hpp"
#include "vulkan_corner_detector.hpp"

namespace {

using namespace imd;

struct Input {
  std::string name;
  SensorGeometry geometry;
  EventBuffer events;
};

EventBuffer read_all(EventStream& r) {
  EventBuffer all, block(1 << 16);
  while (const std::size_t n = r.read(block)) all.insert(all.end(), block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n));
  return all;
}

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw std::runtime_error(std::string(what) + " failed (VkResult " + std::to_string(r) + ")");
}

// The caller's side of one candidate: its buffers, a detector on them, a command buffer and a fence.
class DeviceRun {
 public:
  DeviceRun(const vk::VulkanContext& context, const Input& input, const vk::VulkanCornerOptions& options)
      : context_(context), input_(input), batch_(options.batch_size) {
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    const std::size_t bytes = input.events.size() * sizeof(Event);
    vk::Buffer staging(context, bytes, usage, vk::Buffer::Where::host_visible);
    std::memcpy(staging.mapped(), input.events.data(), bytes);
    all_ = std::make_unique<vk::Buffer>(context, bytes, usage, vk::Buffer::Where::device_local);
    events_ = std::make_unique<vk::Buffer>(context, batch_ * sizeof(Event), usage, vk::Buffer::Where::device_local);
    scores_ = std::make_unique<vk::Buffer>(context, batch_ * 8, usage, vk::Buffer::Where::device_local);
    corners_ = std::make_unique<vk::Buffer>(context, batch_ * 4, usage, vk::Buffer::Where::device_local);
    detector_ = std::make_unique<vk::VulkanCornerDetector>(context, input.geometry, HarrisParameters{},
                                                           vk::CallerBuffers{events_->handle(), scores_->handle(), corners_->handle()}, options);
    VkCommandPoolCreateInfo pool{};
    pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = context.queue_family();
    check(vkCreateCommandPool(context.device(), &pool, nullptr, &pool_), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo alloc{};
    alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    alloc.commandPool = pool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(context.device(), &alloc, &commands_), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fence{};
    fence.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    check(vkCreateFence(context.device(), &fence, nullptr, &fence_), "vkCreateFence");
    // The input lies in device memory, as a GPU pipeline's events would: uploaded once, untimed.
    begin();
    const VkBufferCopy upload{0, 0, bytes};
    vkCmdCopyBuffer(commands_, staging.handle(), all_->handle(), 1, &upload);
    submit_and_wait();
  }
  ~DeviceRun() {
    detector_.reset();
    vkDestroyFence(context_.device(), fence_, nullptr);
    vkDestroyCommandPool(context_.device(), pool_, nullptr);
  }
  DeviceRun(const DeviceRun&) = delete;
  DeviceRun& operator=(const DeviceRun&) = delete;

  // Every batch of the input, recorded and submitted at once; returns the events scored.
  std::uint64_t run() {
    begin();
    const std::size_t total = input_.events.size();
    for (std::size_t done = 0; done < total; done += batch_) {
      const std::size_t n = std::min(batch_, total - done);
      // The previous batch's record() read the input: the copy over it waits (a caller's barrier).
      const VkMemoryBarrier reuse{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_READ_BIT, VK_ACCESS_TRANSFER_WRITE_BIT};
      vkCmdPipelineBarrier(commands_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &reuse, 0, nullptr, 0,
                           nullptr);
      const VkBufferCopy in{done * sizeof(Event), 0, n * sizeof(Event)};
      vkCmdCopyBuffer(commands_, all_->handle(), events_->handle(), 1, &in);
      detector_->record(commands_, static_cast<std::uint32_t>(n));
    }
    submit_and_wait();
    return total;
  }

 private:
  void begin() {
    VkCommandBufferBeginInfo info{};
    info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(commands_, &info), "vkBeginCommandBuffer");
  }
  void submit_and_wait() {
    check(vkEndCommandBuffer(commands_), "vkEndCommandBuffer");
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &commands_;
    check(vkQueueSubmit(context_.queue(), 1, &submit, fence_), "vkQueueSubmit");
    check(vkWaitForFences(context_.device(), 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    check(vkResetFences(context_.device(), 1, &fence_), "vkResetFences");
  }

  const vk::VulkanContext& context_;
  const Input& input_;
  std::size_t batch_;
  std::unique_ptr<vk::Buffer> all_, events_, scores_, corners_;
  std::unique_ptr<vk::VulkanCornerDetector> detector_;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer commands_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
};

// The host's pass over every batch of the input, as process() makes it, into buffers of its own.
struct HostRun {
  HostRun(const Input& input, std::size_t batch, std::size_t step)
      : input_(input), batch_(batch), step_(step), history_(static_cast<std::size_t>(input.geometry.width) * input.geometry.height),
        packed_(2 * batch), previous_(batch) {}
  std::uint64_t run() {
    const EventSpan all(input_.events);
    for (std::size_t done = 0; done < all.size(); done += batch_) {
      const EventSpan events = all.subspan(done, std::min(batch_, all.size() - done));
      vk::prepare_on_host(events, input_.geometry, false, {sequence_, steps_, step_}, history_, packed_.data(), previous_.data());
      sequence_ += events.size();
      steps_ += (batch_ + step_ - 1) / step_;
    }
    return all.size();
  }
  const Input& input_;
  std::size_t batch_, step_;
  vk::PixelHistory history_;
  std::vector<std::uint32_t> packed_;
  std::vector<std::uint64_t> previous_;
  std::uint64_t sequence_ = 0, steps_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace imd::bench;
  CLI::App app{"the device-side prepare pass: serial against parallel, and the host's pass"};
  std::string data, json_path, dir = "/tmp/imd-bench-device-prepare";
  double seconds = 0.3;
  std::size_t batch = 65536;
  int rounds = 5;
  app.add_option("--data", data, "IMD_DATA_DIR, to add the UZH shapes_rotation slice");
  app.add_option("--seconds", seconds, "simulated seconds of test-hand-130")->check(CLI::PositiveNumber);
  app.add_option("--batch", batch, "events per record()")->check(CLI::Range(std::size_t{1}, std::size_t{65535} * 64));
  app.add_option("--rounds", rounds, "interleaved rounds; medians are reported")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "write the results as JSON here");
  CLI11_PARSE(app, argc, argv);

  std::vector<Input> inputs;
  {
    sim::SimulationConfig c = sim::preset_config("test-hand-130");
    c.duration_s = seconds;
    sim::simulate(c, dir);
    NativeReader r(RecordingPaths{dir}.events());
    inputs.push_back({"sim test-hand-130", r.info().geometry, read_all(r)});
    std::filesystem::remove_all(dir);
  }
  if (!data.empty()) {
    auto r = open_event_reader(data + "/uzh_event_camera_dataset/shapes_rotation/events.txt");
    inputs.push_back({"uzh shapes_rotation", r->info().geometry, read_all(*r)});
  }
  const vk::VulkanContext context;
  const std::string device = context.description().name + " (" + context.description().type + ")";
  std::vector<std::unique_ptr<DeviceRun>> device_runs;
  std::vector<std::unique_ptr<HostRun>> host_runs;
  std::vector<Candidate> candidates;
  for (const Input& in : inputs) {
    for (const auto& [group, work, step] : {std::tuple{"pass", vk::ShaderWork::none, batch}, std::tuple{"record", vk::ShaderWork::score, std::size_t{0}}})
      for (const vk::PreparePass pass : {vk::PreparePass::serial, vk::PreparePass::parallel}) {
        DeviceRun* r = device_runs
                           .emplace_back(std::make_unique<DeviceRun>(
                               context, in, vk::VulkanCornerOptions{.batch_size = batch, .step_size = step, .work = work, .prepare = pass}))
                           .get();
        candidates.push_back({in.name + ": " + group + ", " + (pass == vk::PreparePass::serial ? "serial" : "parallel"),
                              [r] { return r->run(); }, in.name + " " + group, pass == vk::PreparePass::serial});
      }
    HostRun* h = host_runs.emplace_back(std::make_unique<HostRun>(in, batch, vk::VulkanCornerDetector::default_step_size(context, batch))).get();
    candidates.push_back({in.name + ": host pass (prepare_on_host)", [h] { return h->run(); }, in.name + " host", true});
  }
  const auto results = run_interleaved(candidates, rounds);
  std::printf("the prepare pass, batch %zu, M events/s (median of %d rounds; device %s)\n", batch, rounds, device.c_str());
  print_results(results, "M ev/s");
  std::printf("\nns per event (median):\n");
  for (const Result& r : results) std::printf("  %-64s %8.2f\n", r.name.c_str(), 1e3 / r.mitems_per_s);
  if (!json_path.empty())
    std::ofstream(json_path) << nlohmann::json{{"benchmark", "device_prepare"}, {"device", device}, {"batch", batch}, {"rounds", rounds},
                                               {"results", to_json(results)}}.dump(2);
  return 0;
}
