// Reader throughput in M events/s, each format against a plain memcpy of the same bytes (from
// memory) measured in the same run. Single-threaded: one core.
//
//   build/bin/bench_readers [--events N] [--rounds R] [--dir DIR] [--json FILE] [--data DIR]

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <CLI/CLI.hpp>

#include "bench_harness.hpp"
#include "io/event_files.hpp"
#include "io/evt2_format.hpp"
#include "io/native_format.hpp"
#include "io/text_format.hpp"

namespace imd::bench {
namespace {

// A sensor-like stream: bursts along rows (what EVT 3.0's vector words are made for), random
// pixels in between, time advancing by about 0.1 µs per event (a 10 M ev/s scene).
EventBuffer scene_events(std::size_t n, SensorGeometry g, std::uint32_t seed) {
  std::mt19937 rng(seed);
  EventBuffer out;
  out.reserve(n);
  double t = 1000;
  while (out.size() < n) {
    const auto y = static_cast<std::uint16_t>(rng() % g.height);
    const auto x0 = static_cast<std::uint16_t>(rng() % (g.width - 32));
    const auto p = static_cast<std::uint8_t>(rng() & 1);
    const auto run = static_cast<unsigned>(1 + rng() % 24);
    for (unsigned k = 0; k < run && out.size() < n; ++k)
      if (rng() % 4 != 0) out.push_back(make_event(static_cast<std::int64_t>(t), static_cast<std::uint16_t>(x0 + k), y, p));
    t += 0.1 * run;
  }
  return out;
}

// EVT 3.0 words for the stream above, as a Gen4 camera writes them: time-high / time-low when
// they change, a y word per row change, vector words for runs at one timestamp.
std::string encode_evt3(const EventBuffer& events, SensorGeometry g) {
  std::vector<std::uint16_t> w;
  std::int64_t high = -1, low = -1;
  int y = -1;
  for (std::size_t i = 0; i < events.size();) {
    const Event& e = events[i];
    const std::int64_t th = (e.t >> 12) & 0xFFF, tl = e.t & 0xFFF;
    if (th != high) {
      w.push_back(static_cast<std::uint16_t>(0x8000 | th));
      high = th;
      low = -1;
    }
    if (tl != low) {
      w.push_back(static_cast<std::uint16_t>(0x6000 | tl));
      low = tl;
    }
    if (e.y != y) {
      w.push_back(e.y);
      y = e.y;
    }
    // Gather the events of this row, time and polarity within 12 pixels of e.x.
    std::size_t j = i;
    std::uint32_t mask = 0;
    while (j < events.size() && events[j].t == e.t && events[j].y == e.y && events[j].p == e.p && events[j].x >= e.x &&
           events[j].x < e.x + 12 && (j == i || events[j].x > events[j - 1].x)) {
      mask |= 1u << (events[j].x - e.x);
      ++j;
    }
    if (j - i == 1) {
      w.push_back(static_cast<std::uint16_t>(0x2000 | (e.p << 11) | e.x));
    } else {
      w.push_back(static_cast<std::uint16_t>(0x3000 | (e.p << 11) | e.x));
      w.push_back(static_cast<std::uint16_t>(0x4000 | mask));
    }
    i = j;
  }
  const std::string header = "% evt 3.0\n% format EVT3;height=" + std::to_string(g.height) + ";width=" + std::to_string(g.width) + "\n% end\n";
  return header + std::string(reinterpret_cast<const char*>(w.data()), w.size() * 2);
}

std::uint64_t drain(const std::string& path) {
  auto r = open_event_reader(path);
  static EventBuffer block(1 << 16);
  std::uint64_t n = 0;
  while (const std::size_t k = r->read(block)) n += k;
  return n;
}

}  // namespace
}  // namespace imd::bench

int main(int argc, char** argv) {
  using namespace imd;
  using namespace imd::bench;
  CLI::App app{"reader throughput against memcpy of the same bytes, one core"};
  std::size_t events = 8'000'000;
  int rounds = 7;
  std::string dir = "/tmp/imd-bench", json_path, data;
  app.add_option("--events", events, "events per synthetic file");
  app.add_option("--rounds", rounds, "interleaved rounds; medians are reported")->check(CLI::PositiveNumber);
  app.add_option("--dir", dir, "folder for the generated files");
  app.add_option("--json", json_path, "write the results as JSON here");
  app.add_option("--data", data, "IMD_DATA_DIR, to add the real AEDAT 4 and EVT 3.0 samples");
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(dir);

  const SensorGeometry g{1280, 720};
  std::fprintf(stderr, "generating %zu events...\n", events);
  const EventBuffer scene = scene_events(events, g, 42);
  const std::string native = dir + "/scene.imdev", evt2 = dir + "/scene.raw", evt3 = dir + "/scene_evt3.raw",
                    text = dir + "/scene.txt";
  for (const auto& [path, format] : {std::pair{native, EventFormat::native}, std::pair{evt2, EventFormat::evt2}}) {
    auto w = open_event_writer(path, g, format);
    w->write(scene);
    w->commit();
  }
  {
    std::ofstream(evt3, std::ios::binary) << encode_evt3(scene, g);
    auto w = open_event_writer(text, g, EventFormat::text);
    w->write(EventSpan(scene).first(std::min<std::size_t>(scene.size(), 2'000'000)));
    w->commit();
  }
  if (drain(evt3) != scene.size()) {
    std::fprintf(stderr, "EVT 3.0 encoding lost events\n");
    return 1;
  }

  std::vector<Candidate> candidates;
  const auto add_format = [&](const std::string& group, const std::string& path) {
    const auto bytes = std::make_shared<std::vector<char>>(std::filesystem::file_size(path));
    std::ifstream(path, std::ios::binary).read(bytes->data(), static_cast<std::streamsize>(bytes->size()));
    const auto dst = std::make_shared<std::vector<char>>(bytes->size());
    const std::uint64_t n = drain(path);
    candidates.push_back({group + ": memcpy of the file's bytes", [bytes, dst, n] {
                            std::memcpy(dst->data(), bytes->data(), bytes->size());
                            return n;
                          }, group, true});
    candidates.push_back({group + ": imd reader", [path] { return drain(path); }, group, false});
  };
  add_format("native", native);
  add_format("evt3", evt3);
  add_format("evt2", evt2);
  add_format("text", text);
  if (!data.empty()) {
    add_format("evt3 sample", data + "/prophesee_raw/expelliarmus_evt3_sample.raw");
    add_format("aedat4 sample", data + "/aedat4_davis346_handheld/davis.aedat4");
  }
  const auto results = run_interleaved(candidates, rounds);
  std::printf("reader throughput, M events/s (median of %d interleaved rounds; memcpy counted in the events its bytes hold)\n", rounds);
  print_results(results, "M ev/s");
  if (!json_path.empty()) {
    std::ofstream(json_path) << nlohmann::json{{"benchmark", "readers"}, {"events", events}, {"rounds", rounds},
                                               {"results", to_json(results)}}.dump(2);
  }
  return 0;
}
