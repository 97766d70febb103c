// Constant memory on long streams: the pipeline over at least 100 M events, in the library and
// as `imd run`, with the resident set size (RSS) recorded every 10 M events. The stream is a
// simulated recording repeated back to back, each copy shifted in time (events and encoder
// samples alike), so it never ends early and is the same scene throughout. Growth is the
// largest RSS after the first 10 M events over the RSS at 10 M.
//
//   build/bin/bench_soak [--events 100e6] [--dir /tmp/imd-bench-soak] [--json FILE] [--png FILE]

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "corners/cpu_detector.hpp"
#include "egomotion/flow_field_model.hpp"
#include "eval/gnuplot_figure.hpp"
#include "io/atomic_output.hpp"
#include "io/native_format.hpp"
#include "io/proprioception_logs.hpp"
#include "io/recording.hpp"
#include "parallel/worker_pool.hpp"
#include "bench_scene.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/training_samples.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace imd;

// VmRSS of /proc/PID/status, MiB (0 if the process is gone).
double rss_mib(const std::string& pid) {
  std::ifstream status("/proc/" + pid + "/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      double kib = 0;
      status >> kib;
      return kib / 1024;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0;
}

// How far the process has read `file`: the offset of its descriptor on it (-1 if none).
long long read_offset(const std::string& pid, const std::filesystem::path& file) {
  std::error_code ec;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/" + pid + "/fd", ec)) {
    if (std::filesystem::read_symlink(fd.path(), ec) != file) continue;
    std::ifstream info("/proc/" + pid + "/fdinfo/" + fd.path().filename().string());
    std::string key;
    long long pos = -1;
    info >> key >> pos;
    return pos;
  }
  return -1;
}

struct Sample {
  std::uint64_t events;
  double rss_mib;
};

nlohmann::json summary(const std::vector<Sample>& samples) {
  nlohmann::json points = nlohmann::json::array();
  // The first sample at or past 10 M events is the reference; every later one is compared with it.
  double at_10m = 0, highest_after = 0;
  for (const Sample& s : samples) {
    points.push_back({{"events", s.events}, {"rss_mib", s.rss_mib}});
    if (s.events < 10'000'000) continue;
    if (at_10m == 0) at_10m = s.rss_mib;
    else highest_after = std::max(highest_after, s.rss_mib);
  }
  return {{"samples", points}, {"rss_at_10m_mib", at_10m}, {"highest_rss_after_mib", highest_after},
          {"growth", at_10m > 0 ? highest_after / at_10m - 1 : 0.0}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"RSS of the pipeline over >= 100 M events, in the library and as imd run"};
  double total = 100e6;
  std::string dir = "/tmp/imd-bench-soak", json_path, png_path;
  app.add_option("--events", total, "events to run through each (at least this many: whole copies)");
  app.add_option("--dir", dir, "working folder (the long recording takes 16 bytes an event)");
  app.add_option("--json", json_path, "write the results here");
  app.add_option("--png", png_path, "draw RSS against events here");
  CLI11_PARSE(app, argc, argv);
  const auto target = static_cast<std::uint64_t>(total);
  if (target < 20'000'000) {
    std::fprintf(stderr, "bench_soak: --events must be at least 20e6 (RSS is compared from 10 M events on)\n");
    return 2;
  }

  const double test_seconds = 3;
  bench::simulate_scene(dir, test_seconds);
  bench::train_default_model(dir);
  const auto velocities_of = bench::encoder_velocities_of;
  NativeReader test_reader(dir + "/test/events.imdev");
  const SensorGeometry g = test_reader.info().geometry;
  EventBuffer copy, block(1 << 16);
  while (const std::size_t n = test_reader.read(block)) copy.insert(copy.end(), block.begin(), block.begin() + static_cast<long>(n));
  const std::vector<JointSample> joints = read_joint_log(dir + "/test/joints.txt");
  const std::int64_t period = static_cast<std::int64_t>(test_seconds * 1e6) + 10000;  // each copy's shift
  const std::uint64_t copies = (target + copy.size() - 1) / copy.size();
  std::fprintf(stderr, "bench_soak: %llu copies of %zu events: %llu events\n", static_cast<unsigned long long>(copies), copy.size(),
               static_cast<unsigned long long>(copies * copy.size()));

  // The library: copies made on the fly, velocities pushed a copy at a time.
  std::vector<Sample> library;
  {
    const std::vector<VelocitySample> v = velocities_of(dir + "/test");
    IndependentMotionPipeline pipeline(make_cpu_detector(g, {}, all_cores()).detector, g, {}, load_flow_predictor(dir + "/model"), {});
    pipeline.set_overlap(false);
    std::vector<LabelledEvent> labelled;
    EventBuffer shifted(copy.size());
    std::uint64_t done = 0, next_sample = 0;
    for (std::uint64_t c = 0; c < copies; ++c) {
      const std::int64_t by = static_cast<std::int64_t>(c) * period;
      for (VelocitySample s : v) {
        s.t += by;
        pipeline.push_velocity(std::move(s));
      }
      for (std::size_t i = 0; i < copy.size(); ++i) (shifted[i] = copy[i]).t += by;
      for (std::size_t i = 0; i < shifted.size(); i += 1 << 16) {
        labelled.clear();
        pipeline.process(EventSpan(shifted).subspan(i, std::min<std::size_t>(1 << 16, shifted.size() - i)), labelled);
        done += std::min<std::size_t>(1 << 16, shifted.size() - i);
        if (done >= next_sample) {
          library.push_back({done, rss_mib("self")});
          next_sample += 10'000'000;
        }
      }
    }
    library.push_back({done, rss_mib("self")});
  }

  // imd run: the copies written as one recording, its RSS read from /proc while it runs.
  const std::string rec = dir + "/long";
  std::filesystem::create_directories(rec);
  {
    NativeWriter writer(rec + "/events.imdev", g);
    std::vector<JointSample> long_joints;
    EventBuffer shifted(copy.size());
    for (std::uint64_t c = 0; c < copies; ++c) {
      const std::int64_t by = static_cast<std::int64_t>(c) * period;
      for (std::size_t i = 0; i < copy.size(); ++i) (shifted[i] = copy[i]).t += by;
      writer.write(shifted);
      for (JointSample j : joints) {
        j.t += by;
        long_joints.push_back(std::move(j));
      }
    }
    writer.commit();
    write_joint_log(rec + "/joints.txt", long_joints);
  }
  std::vector<Sample> command;
  {
    const std::string imd = (std::filesystem::path(argv[0]).parent_path() / "imd").string();
    std::vector<std::string> words = {imd, "run", rec, "--model", dir + "/model", "--out", dir + "/run", "--quiet"};
    std::vector<char*> args;
    for (std::string& w : words) args.push_back(w.data());
    args.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, imd.c_str(), nullptr, nullptr, args.data(), environ) != 0) {
      std::fprintf(stderr, "bench_soak: cannot start %s\n", imd.c_str());
      return 1;
    }
    const std::string p = std::to_string(pid);
    const std::filesystem::path events_file = std::filesystem::canonical(rec + "/events.imdev");
    std::uint64_t next_sample = 10'000'000;
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
      const long long pos = read_offset(p, events_file);
      const double rss = rss_mib(p);
      if (pos > 32) {
        const auto events = static_cast<std::uint64_t>((pos - 32) / 16);
        if (events >= next_sample && rss > 0) {
          command.push_back({events, rss});
          next_sample += 10'000'000;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "bench_soak: imd run failed\n");
      return 1;
    }
  }
  std::filesystem::remove_all(rec);

  const nlohmann::json result = {{"events", copies * copy.size()}, {"library", summary(library)}, {"imd_run", summary(command)}};
  std::printf("library: RSS %.1f MiB at 10 M events, at most %.1f MiB after (growth %+.2f %%); imd run: %.1f MiB, at most %.1f (%+.2f %%)\n",
              result["library"]["rss_at_10m_mib"].get<double>(), result["library"]["highest_rss_after_mib"].get<double>(),
              100 * result["library"]["growth"].get<double>(), result["imd_run"]["rss_at_10m_mib"].get<double>(),
              result["imd_run"]["highest_rss_after_mib"].get<double>(), 100 * result["imd_run"]["growth"].get<double>());
  if (!json_path.empty()) write_file_atomically(json_path, result.dump(2) + "\n");
  if (!png_path.empty()) {
    std::string data;
    for (const char* side : {"library", "imd_run"}) {
      for (const auto& s : result[side]["samples"])
        data += std::to_string(s["events"].get<double>() / 1e6) + "," + std::to_string(s["rss_mib"].get<double>()) + "\n";
      data += "\n\n";
    }
    const std::string csv = png_path + ".csv";
    write_file_atomically(csv, data);
    render_gnuplot_png("set terminal pngcairo size 800,500 font 'sans,11'\nset output out\nset datafile separator ','\nset grid\n"
                       "set title 'resident memory over a long stream (bench_soak)' noenhanced\nset xlabel 'events (millions)'\n"
                       "set ylabel 'RSS (MiB)'\nset yrange [0:*]\nset key bottom right\n"
                       "plot '" + csv + "' index 0 with linespoints lw 2 title 'library pipeline', '' index 1 with linespoints lw 2 "
                       "title 'imd run'\n",
                       png_path);
    std::filesystem::remove(csv);
  }
  return 0;
}
