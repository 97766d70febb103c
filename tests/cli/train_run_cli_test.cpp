// imd train and imd run as a user runs them, on short simulated recordings: a model folder
// libsvm can read, labelled flow whose summary agrees with the file, the same labels from the
// Vulkan and the CPU corner backends, clear refusals.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/event_array_format.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

TEST(TrainRunCli, TrainsOnAStaticSceneAndLabelsATestRecording) {
  test::TempDir dir;
  const std::string train = dir.file("train"), test_rec = dir.file("test"), model = dir.file("model");
  ASSERT_EQ(test::run_command(test::imd_binary() + " simulate --quiet --preset train --duration 3 --out " + train).exit_code, 0);
  ASSERT_EQ(test::run_command(test::imd_binary() + " simulate --quiet --preset test-hand-130 --duration 1 --out " + test_rec).exit_code, 0);
  const auto t = test::run_command(test::imd_binary() + " train --json --model svr --cv 2 --c-grid 1,10 --gamma-grid 1 --nu-grid 0.5 " + train + " --out " + model);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const auto report = nlohmann::json::parse(t.output);
  EXPECT_EQ(report["velocity_source"], "encoders");
  EXPECT_EQ(report["input_dimensions"], 6);
  EXPECT_GT(report["training"]["samples"].get<int>(), 50);
  for (const char* f : {"mu_vx.svm", "mu_vy.svm", "chol_a.svm", "chol_b.svm", "chol_c.svm", "inputs.range", "model.json"})
    EXPECT_TRUE(std::filesystem::exists(model + "/" + f)) << f;
  IMD_REQUIRE_VULKAN();
  const auto d = test::run_command(test::imd_binary() + " run --json --backend vulkan " + test_rec + " --model " + model + " --out " + dir.file("run"));
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const auto j = nlohmann::json::parse(d.output);
  EXPECT_EQ(j["backend"], "vulkan");
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir.file("run/run.json"))), j);
  for (const char* s : {"reading", "corners", "tracking", "classification"}) EXPECT_GT(j["stages"][s]["mev_per_s"].get<double>(), 0.0) << s;
  EventArrayReader<LabelledEvent> labelled(dir.file("run/labelled.imdlab"));
  EXPECT_EQ(labelled.count(), j["flow_events"].get<std::uint64_t>());
  std::vector<LabelledEvent> all(labelled.count());
  labelled.read(all);
  std::uint64_t independent = 0;
  for (const auto& l : all) {
    independent += l.independent;
    if (std::isfinite(l.distance)) {
      EXPECT_EQ(l.independent, l.distance > 4.0f ? 1u : 0u);
    }
  }
  EXPECT_EQ(independent, j["independent_events"].get<std::uint64_t>());
  EXPECT_GT(j["truth"]["object_flow_events"].get<std::uint64_t>(), 0u);
  // The CPU corner backend gives the same file; labels at another threshold follow the distances.
  const auto d8 = nlohmann::json::parse(test::run_command(test::imd_binary() + " run --json --backend cpu --threshold 8 " + test_rec + " --model " +
                                                          model + " --out " + dir.file("run8")).output);
  EXPECT_NE(d8["backend"], "vulkan");
  // The stages overlapped and one after the other: byte-identical labels.
  for (const char* overlap : {"on", "off"}) {
    const std::string o = dir.file(std::string("run-overlap-") + overlap);
    const auto r = test::run_command(test::imd_binary() + " run --json --backend cpu --threads 2 --threshold 8 --overlap " + overlap + " " +
                                     test_rec + " --model " + model + " --out " + o);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(nlohmann::json::parse(r.output)["overlap"], std::string(overlap) == "on");
    EXPECT_FALSE(nlohmann::json::parse(r.output)["deferred"].get<bool>());  // the truth is scored packet by packet
    EXPECT_EQ(test::read_bytes(o + "/labelled.imdlab"), test::read_bytes(dir.file("run8/labelled.imdlab"))) << overlap;
  }
  // A recording without the simulator's truth, as a user's: the overlap runs on across packets,
  // each one's last chunk labelled with the next; the same file.
  {
    const std::string plain = dir.file("test-without-truth");
    std::filesystem::create_directories(plain);
    for (const char* f : {"events.imdev", "joints.txt", "meta.json"}) std::filesystem::copy_file(test_rec + "/" + f, plain + "/" + f);
    const std::string o = dir.file("run-deferred");
    const auto r = test::run_command(test::imd_binary() + " run --json --backend cpu --threads 2 --threshold 8 " + plain + " --model " + model + " --out " + o);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(nlohmann::json::parse(r.output)["deferred"].get<bool>());
    EXPECT_EQ(test::read_bytes(o + "/labelled.imdlab"), test::read_bytes(dir.file("run8/labelled.imdlab")));
  }
  // The same events as a camera delivers them, neighbours a few µs apart swapped (every 500th
  // pair, lines rewritten here): put back in order, the same labels, the moves counted in run.json.
  {
    const std::string shuffled = dir.file("test-out-of-order");
    std::filesystem::create_directories(shuffled);
    std::filesystem::copy_file(test_rec + "/joints.txt", shuffled + "/joints.txt");
    ASSERT_EQ(test::run_command(test::imd_binary() + " convert " + test_rec + "/events.imdev " + shuffled + "/sorted.txt").exit_code, 0);
    std::ifstream in(shuffled + "/sorted.txt");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::uint64_t swapped = 0;
    for (std::size_t i = 1; i + 1 < lines.size(); i += 500)
      if (lines[i][0] != '#' && std::stoll(lines[i]) < std::stoll(lines[i + 1]) && std::stoll(lines[i + 1]) - std::stoll(lines[i]) <= 50) {
        std::swap(lines[i], lines[i + 1]);
        ++swapped;
      }
    ASSERT_GT(swapped, 100u);
    std::ofstream out(shuffled + "/events.txt");
    for (const std::string& line : lines) out << line << '\n';
    out.close();
    std::filesystem::remove(shuffled + "/sorted.txt");
    const std::string o = dir.file("run-out-of-order");
    const auto r = test::run_command(test::imd_binary() + " run --json --backend cpu --threads 2 --threshold 8 " + shuffled + " --model " + model + " --out " + o);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json input = nlohmann::json::parse(r.output)["input"];
    EXPECT_EQ(input["reordered_events"].get<std::uint64_t>(), swapped);
    EXPECT_GT(input["max_reorder_us"].get<std::int64_t>(), 0);
    EXPECT_LE(input["max_reorder_us"].get<std::int64_t>(), 50);
    EXPECT_EQ(input["reorder_window_us"].get<std::int64_t>(), 500);
    EXPECT_EQ(test::read_bytes(o + "/labelled.imdlab"), test::read_bytes(dir.file("run8/labelled.imdlab")));
    const auto strict = test::run_command(test::imd_binary() + " run --reorder-window 0 --backend cpu " + shuffled + " --model " + model + " --out " + dir.file("run-strict"));
    EXPECT_EQ(strict.exit_code, 1);
    EXPECT_NE(strict.output.find(shuffled + "/events.txt: line "), std::string::npos) << strict.output;
    EXPECT_NE(strict.output.find("(expected non-decreasing timestamps)"), std::string::npos) << strict.output;
  }
  EXPECT_EQ(d8["flow_events"], j["flow_events"]);
  EXPECT_LE(d8["independent_events"].get<std::uint64_t>(), independent);
  EventArrayReader<LabelledEvent> labelled8(dir.file("run8/labelled.imdlab"));
  std::vector<LabelledEvent> all8(labelled8.count());
  labelled8.read(all8);
  ASSERT_EQ(all8.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    ASSERT_EQ(all8[i].flow.event, all[i].flow.event) << i;
    ASSERT_EQ(all8[i].distance, all[i].distance) << i;
  }
  // imd eval: the same positives as run counted, a curve, its figure.
  const auto e = test::run_command(test::imd_binary() + " eval --json " + dir.file("run/labelled.imdlab") + " --truth " + test_rec + " --out " + dir.file("eval"));
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const auto pr = nlohmann::json::parse(e.output);
  EXPECT_EQ(pr["positives"], j["truth"]["object_flow_events"]);
  EXPECT_EQ(pr["flow_events"], j["flow_events"]);
  EXPECT_GE(pr["average_precision"].get<double>(), 0.0);
  EXPECT_LE(pr["average_precision"].get<double>(), 1.0);
  std::ifstream png(dir.file("eval/precision_recall.png"), std::ios::binary);
  char signature[8] = {};
  png.read(signature, 8);
  EXPECT_EQ(std::string(signature, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  for (const char* f : {"precision_recall.csv", "distance_over_time.csv", "distance_over_time.png", "independent_x_over_time.csv",
                        "independent_x_over_time.png", "detection_windows.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir.file("eval/") + f)) << f;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir.file("eval/eval.json")))["positives"], pr["positives"]);
  const auto& windows = pr["windows"];
  EXPECT_EQ(windows["window_us"], 10000);
  EXPECT_GE(windows["windows"].get<int>(), 99);  // 1 s in 10 ms windows
  EXPECT_LE(windows["object_windows"].get<int>(), windows["windows"].get<int>());
  EXPECT_GE(windows["mean_iou"].get<double>(), 0.0);
  EXPECT_LE(windows["mean_iou"].get<double>(), 1.0);
  // imd render --labelled: every labelled event drawn in the frame of its time.
  ASSERT_EQ(test::run_command(test::imd_binary() + " render --quiet " + test_rec + " --labelled " + dir.file("run/labelled.imdlab") +
                              " --window 100ms --out " + dir.file("frames")).exit_code, 0);
  const auto frames = nlohmann::json::parse(std::ifstream(dir.file("frames/frames.json")));
  std::uint64_t drawn = 0, drawn_independent = 0;
  for (const auto& f : frames["frames"]) {
    drawn += f["flow_events"].get<std::uint64_t>();
    drawn_independent += f["independent_events"].get<std::uint64_t>();
    EXPECT_TRUE(std::filesystem::exists(dir.file("frames/") + f["file"].get<std::string>()));
  }
  EXPECT_EQ(drawn, j["flow_events"].get<std::uint64_t>());
  EXPECT_EQ(drawn_independent, j["independent_events"].get<std::uint64_t>());
  // Labels from one recording do not evaluate against another.
  const auto wrong = test::run_command(test::imd_binary() + " eval " + dir.file("run/labelled.imdlab") + " --truth " + train + " --out " + dir.file("eval2"));
  EXPECT_NE(wrong.exit_code, 0);
  EXPECT_NE(wrong.output.find("not labelled from this recording"), std::string::npos) << wrong.output;
}

TEST(TrainRunCli, ModelKindsPresetsAndTheFlowOracle) {
  test::TempDir dir;
  const std::string train = dir.file("train"), test_rec = dir.file("test");
  ASSERT_EQ(test::run_command(test::imd_binary() + " simulate --quiet --preset train --duration 3 --out " + train).exit_code, 0);
  ASSERT_EQ(test::run_command(test::imd_binary() + " simulate --quiet --preset test-hand-130 --duration 1 --out " + test_rec).exit_code, 0);
  // The position-aware model: one model.json of its kind, which imd run loads by that kind.
  const auto t = test::run_command(test::imd_binary() + " train --json --quiet --model flow-field " + train + " --out " + dir.file("field"));
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_EQ(nlohmann::json::parse(t.output)["kind"], "flow-field");
  EXPECT_FALSE(std::filesystem::exists(dir.file("field/mu_vx.svm")));
  const auto run = [&](const std::string& options, const std::string& out) {
    const auto r = test::run_command(test::imd_binary() + " run --json --quiet --backend cpu " + test_rec + " --model " + dir.file("field") +
                                     " --out " + dir.file(out) + " " + options);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output);
  };
  const auto j = run("", "run");
  EXPECT_EQ(j["model_kind"], "flow-field");
  EXPECT_EQ(j["preset"], "imd");
  EXPECT_TRUE(j["time_aligned"].get<bool>());
  EXPECT_GT(j["flow_events"].get<int>(), 100);
  // --preset paper is the paper's rule in every stage: the same as naming each addition off.
  const auto paper = run("--preset paper", "paper");
  const auto spelled = run("--radius 5 --window-events 10 --no-predict-position --fit-span 0 --span-events 0 --outlier 0 --border 0 --no-time-aligned --no-fit-covariance",
                           "spelled");
  EXPECT_FALSE(paper["time_aligned"].get<bool>());
  EXPECT_TRUE(test::read_bytes(dir.file("paper/labelled.imdlab")) == test::read_bytes(dir.file("spelled/labelled.imdlab")));
  // The flow oracle: the simulator's velocities in place of the tracked ones, so no flow error.
  const auto oracle = run("--oracle flow", "oracle");
  EXPECT_EQ(oracle["flow_events"], j["flow_events"]);
  EXPECT_EQ(oracle["truth"]["flow_error"]["background_median"].get<double>(), 0.0);
  EXPECT_EQ(oracle["truth"]["flow_error"]["object_p90"].get<double>(), 0.0);
  // The same where tracking overlaps the next chunk's corners (the hook sees the packet so far).
  const auto overlapped = run("--oracle flow --threads 1 --overlap on", "oracle-overlapped");
  EXPECT_TRUE(overlapped["overlap"].get<bool>());
  EXPECT_TRUE(test::read_bytes(dir.file("oracle/labelled.imdlab")) == test::read_bytes(dir.file("oracle-overlapped/labelled.imdlab")));
  EXPECT_GT(j["truth"]["flow_error"]["background_median"].get<double>(), 0.0);
}

TEST(TrainRunCli, RefusesWhatItCannotUse) {
  test::TempDir dir;
  const std::string rec = dir.file("rec");
  ASSERT_EQ(test::run_command(test::imd_binary() + " simulate --quiet --preset train --duration 0.2 --out " + rec).exit_code, 0);
  std::filesystem::remove(rec + "/joints.txt");
  const auto no_velocity = test::run_command(test::imd_binary() + " train " + rec + " --out " + dir.file("m"));
  EXPECT_NE(no_velocity.exit_code, 0);
  EXPECT_NE(no_velocity.output.find("joints.txt"), std::string::npos) << no_velocity.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("m")));
  const auto no_model = test::run_command(test::imd_binary() + " run --backend cpu " + rec + " --model " + dir.file("none") + " --out " + dir.file("run"));
  EXPECT_NE(no_model.exit_code, 0);
  EXPECT_NE(no_model.output.find("not a model folder"), std::string::npos) << no_model.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("run/labelled.imdlab")));
}

}  // namespace
}  // namespace imd
