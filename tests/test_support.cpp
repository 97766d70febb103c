#include "test_support.hpp"

#include <algorithm>
#include <array>
#include <random>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <sys/wait.h>

#include "io/native_format.hpp"
#include "io/recording.hpp"
#include "sim/simulator.hpp"

namespace imd::test {

std::string data_dir() {
  const char* d = std::getenv("IMD_DATA_DIR");
  return d ? d : "";
}

std::string data_file(const std::string& relative) {
  const std::string path = data_dir() + "/" + relative;
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "missing test data file " << path;
  }
  return path;
}

bool vulkan_optional() {
  const char* v = std::getenv("IMD_ALLOW_NO_VULKAN");
  return v && std::string(v) == "1";
}

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "imd-test-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

EventBuffer read_all(EventStream& stream, std::size_t block) {
  EventBuffer all, buf(block);
  while (const std::size_t n = stream.read(buf)) all.insert(all.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  return all;
}

std::size_t VectorStream::read(std::span<Event> out) {
  const std::size_t n = std::min(out.size(), events_.size() - pos_);
  std::copy_n(events_.begin() + static_cast<std::ptrdiff_t>(pos_), n, out.begin());
  pos_ += n;
  return n;
}

EventBuffer synthetic_events(std::size_t n, SensorGeometry g, std::uint32_t seed, std::int64_t t0) {
  std::mt19937 rng(seed);
  EventBuffer out;
  out.reserve(n);
  std::int64_t t = t0;
  for (std::size_t i = 0; i < n; ++i) {
    t += rng() % 7;  // repeated timestamps included
    out.push_back(make_event(t, static_cast<std::uint16_t>(rng() % g.width), static_cast<std::uint16_t>(rng() % g.height),
                             static_cast<std::uint8_t>(rng() & 1)));
  }
  return out;
}

EventBuffer read_reference_events(const std::string& path, bool seconds) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  EventBuffer out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    long double t;
    long long ti;
    unsigned x, y, p;
    if (seconds) {
      s >> t >> x >> y >> p;
      ti = std::llround(t * 1000000.0L);
    } else {
      s >> ti >> x >> y >> p;
    }
    if (!s) throw std::runtime_error("bad reference line in " + path + ": " + line);
    out.push_back(make_event(ti, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(p)));
  }
  return out;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string imd_binary() { return IMD_BINARY; }

CommandResult run_command(const std::string& command_line) {
  std::FILE* pipe = popen((command_line + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed");
  std::string output;
  std::array<char, 4096> buf;
  while (const std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) output.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

EventBuffer simulated_events(const std::string& preset, double seconds) {
  TempDir dir;
  sim::SimulationConfig c = sim::preset_config(preset);
  c.duration_s = seconds;
  sim::simulate(c, dir.path().string());
  NativeReader r(RecordingPaths{dir.path().string()}.events());
  return read_all(r);
}

}  // namespace imd::test
