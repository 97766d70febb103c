#pragma once
// Shared helpers of the tests: the real-data folder, temporary folders, reading whole streams,
// and an independent decoding of the reference text files.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "events/event.hpp"
#include "events/event_stream.hpp"
#include "io/format_error.hpp"

namespace imd::test {

// The folder of real recordings (IMD_DATA_DIR), or "" when it is not set. CI sets it; a test
// that needs it is skipped loudly without it, and fails if it is set but a file is missing.
std::string data_dir();
#define IMD_REQUIRE_DATA()                                                                  \
  do {                                                                                      \
    if (::imd::test::data_dir().empty()) GTEST_SKIP() << "IMD_DATA_DIR is not set: real-data test not run"; \
  } while (0)
std::string data_file(const std::string& relative);  // fails the test if missing

// True when IMD_ALLOW_NO_VULKAN=1: a developer without any Vulkan driver may skip the GPU tests.
// CI never sets it, so there a missing device fails them.
bool vulkan_optional();
#define IMD_REQUIRE_VULKAN()                                                                      \
  do {                                                                                            \
    if (::imd::test::vulkan_optional()) GTEST_SKIP() << "IMD_ALLOW_NO_VULKAN=1: Vulkan test not run"; \
  } while (0)

class TempDir {
 public:
  TempDir();
  ~TempDir();
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

EventBuffer read_all(EventStream& stream, std::size_t block = 4096);

// An in-memory EventStream, for testing what consumes streams.
class VectorStream : public EventStream {
 public:
  VectorStream(EventBuffer events, SensorGeometry geometry) : events_(std::move(events)) { info_.geometry = geometry; }
  const StreamInfo& info() const override { return info_; }
  std::size_t read(std::span<Event> out) override;
  double fraction_done() const override { return events_.empty() ? 1.0 : double(pos_) / double(events_.size()); }

 private:
  EventBuffer events_;
  std::size_t pos_ = 0;
  StreamInfo info_;
};

// The events of `seconds` of a simulator preset (default seed), e.g. test-hand-130's 304 x 240.
EventBuffer simulated_events(const std::string& preset, double seconds);

// Deterministic pseudo-random events, non-decreasing in time, inside `geometry`.
EventBuffer synthetic_events(std::size_t n, SensorGeometry geometry, std::uint32_t seed = 1, std::int64_t t0 = 0);

// Reference decodings `t x y p` with '#' comments, parsed with iostreams (not imd's reader);
// seconds are converted with long double and rounded to the nearest µs.
EventBuffer read_reference_events(const std::string& path, bool seconds = false);

// Runs `action` and expects a FormatError whose message contains `expected`.
template <typename Action>
void expect_format_error(Action&& action, const std::string& expected) {
  try {
    action();
    ADD_FAILURE() << "no error; expected one containing: " << expected;
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

// Reads a whole stream, discarding the events (for tests that expect it to fail).
template <typename Reader, typename... Args>
void read_through(Args&&... args) {
  Reader reader(std::forward<Args>(args)...);
  read_all(reader);
}

void write_bytes(const std::string& path, const std::string& bytes);
std::string read_bytes(const std::string& path);

// The imd binary built beside the tests, for command-line tests.
std::string imd_binary();
struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr together
};
CommandResult run_command(const std::string& command_line);

}  // namespace imd::test
