// Every subcommand against inputs a user gets wrong: each exits 1 (2 for a command line that is
// itself wrong: an unknown option or value, a number out of range, a path that does not exist),
// prints one line naming the input and what was wrong, and writes no output.

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <sys/stat.h>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imd {
namespace {

namespace fs = std::filesystem;
using test::run_command;

struct BadInput {
  const char* name;
  const char* args;      // after `imd`; {D} is the folder of the prepared inputs
  int exit_code;
  const char* message;   // found in the one line of output
  const char* no_output; // under {D}: must not exist afterwards (empty: nothing to check)
};

const BadInput kCases[] = {
    {"info: a missing file", "info {D}/missing.imdev", 2, "Path does not exist: {D}/missing.imdev", ""},
    {"info: a folder for a file", "info {D}/folder", 1, "{D}/folder: not a regular file", ""},
    {"info: a truncated bag", "info {D}/cut.bag", 1, "{D}/cut.bag: byte ", ""},
    {"info: a bag's topic that is not there", "info --events-topic /nope {D}/events.bag", 1, "{D}/events.bag: ", ""},
    {"info: an empty topic name", "info --events-topic '' {D}/events.bag", 2, "--events-topic", ""},
    {"run: a bag without motion", "run {D}/events.bag --model {D}/model --out {D}/r", 1,
     "{D}/events.bag: no sensor_msgs/JointState or sensor_msgs/Imu topic", "r/run.json"},
    {"run: a bag's IMU topic that is not there", "run {D}/events.bag --model {D}/model --out {D}/r --velocity gyro --imu-topic /imu", 1,
     "{D}/events.bag: ", "r/run.json"},
    {"info: an empty file", "info {D}/empty.imdev", 1, "{D}/empty.imdev: empty file (0 bytes)", ""},
    {"info: the wrong format", "info {D}/image.imdev", 1, "{D}/image.imdev: line 1: expected `t x y p`", ""},
    {"info: text out of time order", "info {D}/unsorted.txt", 1, "{D}/unsorted.txt: line 3: time goes back from 5000 us to 3 us, 4997 us back, beyond the reorder window of 500 us", ""},
    {"info: text outside the sensor", "info {D}/outside.txt", 1, "{D}/outside.txt: line 3: event at (11, 1) is outside the 10x10 sensor", ""},
    {"info: an impossible geometry", "info --geometry 0x5 {D}/unsorted.txt", 1, "geometry", ""},
    {"convert: an empty file", "convert {D}/empty.imdev {D}/out.txt", 1, "{D}/empty.imdev: empty file", "out.txt"},
    {"convert: events out of order", "convert {D}/unsorted.txt {D}/out.imdev", 1, "{D}/unsorted.txt: line 3", "out.imdev"},
    {"convert: a folder for the output", "convert {D}/rec/events.imdev {D}/folder", 1, "{D}/folder: cannot rename into place", ""},
    {"convert: an unknown format", "convert --to mp4 {D}/rec/events.imdev {D}/out.mp4", 1, "mp4", "out.mp4"},
    {"corners: the wrong format", "corners {D}/image.imdev --out {D}/c.imdev", 1, "{D}/image.imdev: line 1", "c.imdev"},
    {"corners: --batch 0", "corners {D}/rec/events.imdev --out {D}/c.imdev --batch 0", 2, "--batch", "c.imdev"},
    {"corners: an unknown preset", "corners {D}/rec/events.imdev --out {D}/c.imdev --preset fast", 2, "--preset: fast not in", "c.imdev"},
    {"corners: an impossible Sobel size", "corners {D}/rec/events.imdev --out {D}/c.imdev --sobel 4", 2, "--sobel: must be one of 3, 5, got 4", "c.imdev"},
    {"corners: --threads 0", "corners {D}/rec/events.imdev --out {D}/c.imdev --threads 0", 2, "--threads", "c.imdev"},
    {"corner-quality: no meta.json", "corner-quality {D}/folder", 1, "{D}/folder/meta.json", ""},
    {"track: a folder without events", "track {D}/folder --out {D}/f.imdflow", 1, "{D}/folder/events.imdev", "f.imdflow"},
    {"track: an empty file", "track {D}/empty.imdev --out {D}/f.imdflow", 1, "{D}/empty.imdev: empty file", "f.imdflow"},
    {"train: a NaN joint", "train {D}/nan --out {D}/m", 1, "{D}/nan/joints.txt: line 10: field 2 \"nan\" is not a finite number", "m"},
    {"train: an infinite joint", "train {D}/inf --out {D}/m", 1, "{D}/inf/joints.txt: line 10: field 2 \"inf\" is not a finite number", "m"},
    {"train: time going back", "train {D}/back --out {D}/m", 1, "{D}/back/joints.txt: line 10: time goes back", "m"},
    {"train: a repeated time", "train {D}/repeat --out {D}/m", 1, "{D}/repeat/joints.txt: line 10: time ", "m"},
    {"train: no velocity log", "train {D}/folder --out {D}/m", 1, "{D}/folder: no joints.txt, imu.txt or gyro.txt", "m"},
    {"train: an unknown model kind", "train {D}/rec --out {D}/m --model deep", 2, "--model: deep not in", "m"},
    {"train: one fold", "train {D}/rec --out {D}/m --cv 1", 2, "--cv: must be a whole number within [2, 50], got 1", "m"},
    {"run: model.json missing", "run {D}/rec --model {D}/model_missing --out {D}/r", 1, "{D}/model_missing/model.json: missing", "r/run.json"},
    {"run: model.json damaged", "run {D}/rec --model {D}/model_damaged --out {D}/r", 1, "{D}/model_damaged/model.json: not JSON", "r/run.json"},
    {"run: a model for another sensor size", "run {D}/bigger --model {D}/model --out {D}/r", 1,
     "the model was trained on a 304x240 sensor, these events are from a 400x300 one", "r/run.json"},
    {"run: model.json a FIFO", "run {D}/rec --model {D}/model_fifo --out {D}/r", 1, "{D}/model_fifo/model.json: not a regular file (a FIFO)", "r/run.json"},
    {"simulate: a FIFO for --config", "simulate --config {D}/config.fifo --out {D}/s", 1, "{D}/config.fifo: not a regular file (a FIFO)", "s"},
    {"run: a folder that is no model", "run {D}/rec --model {D}/folder --out {D}/r", 1, "{D}/folder/model.json: missing", "r/run.json"},
    {"run: an .svm file cut in half", "run {D}/rec --model {D}/svr_cut --out {D}/r", 1, "{D}/svr_cut/mu_vx.svm: ", "r/run.json"},
    {"run: an .svm coefficient nan", "run {D}/rec --model {D}/svr_nan --out {D}/r", 1, "{D}/svr_nan/mu_vy.svm: ", "r/run.json"},
    {"run: an .svm coefficient 1e999", "run {D}/rec --model {D}/svr_huge --out {D}/r", 1, "{D}/svr_huge/mu_vy.svm: ", "r/run.json"},
    {"run: two .svm files swapped", "run {D}/rec --model {D}/svr_swapped --out {D}/r", 1, "{D}/svr_swapped/chol_a.svm: ", "r/run.json"},
    {"run: inputs.range a byte short", "run {D}/rec --model {D}/svr_range --out {D}/r", 1,
     "{D}/svr_range/inputs.range: ", "r/run.json"},
    {"run: an emptied .svm file", "run {D}/rec --model {D}/svr_empty --out {D}/r", 1,
     "{D}/svr_empty/chol_c.svm: 0 bytes, model.json says ", "r/run.json"},
    {"run: an .svm file missing", "run {D}/rec --model {D}/svr_missing --out {D}/r", 1,
     "{D}/svr_missing/chol_b.svm: missing (model.json lists it)", "r/run.json"},
    {"run: an extra file in the model", "run {D}/rec --model {D}/svr_extra --out {D}/r", 1,
     "{D}/svr_extra/extra.svm: not a file of this model", "r/run.json"},
    {"run: model.json's kind null", "run {D}/rec --model {D}/model_kind_null --out {D}/r", 1,
     "{D}/model_kind_null/model.json: field kind: expected a string, found null", "r/run.json"},
    {"corners: a 65535x65535 header", "corners {D}/huge.imdev --out {D}/c.imdev", 1, "{D}/huge.imdev: its 65535x65535 sensor", "c.imdev"},
    {"run: a 65535x65535 recording", "run {D}/huge --model {D}/model --out {D}/r", 1, "{D}/huge/events.imdev: its 65535x65535 sensor",
     "r/run.json"},
    {"run: --threshold -1", "run {D}/rec --model {D}/model --out {D}/r --threshold -1", 2, "--threshold: must be a number within [0, 1000000], got -1", "r/run.json"},
    {"run: a NaN joint", "run {D}/nan --model {D}/model --out {D}/r", 1, "{D}/nan/joints.txt: line 10", "r/run.json"},
    {"run: --batch 0", "run {D}/rec --model {D}/model --out {D}/r --batch 0", 2, "--batch", "r/run.json"},
    {"eval: a truth folder without events", "eval {D}/run/labelled.imdlab --truth {D}/folder --out {D}/e", 1, "{D}/folder/events.imdev", "e/eval.json"},
    {"eval: an empty labelled file", "eval {D}/empty.imdev --truth {D}/rec --out {D}/e", 1, "{D}/empty.imdev: byte 0", "e/eval.json"},
    {"eval: events for labels", "eval {D}/rec/events.imdev --truth {D}/rec --out {D}/e", 1, "{D}/rec/events.imdev: byte 0: not an imd per-event array", "e/eval.json"},
    {"eval: labels of another recording", "eval {D}/run/labelled.imdlab --truth {D}/other --out {D}/e", 1, "not labelled from this recording", "e/eval.json"},
    {"eval: --window 0", "eval {D}/run/labelled.imdlab --truth {D}/rec --out {D}/e --window 0", 2, "--window: must be a duration within [1ms, 3600s]", "e/eval.json"},
    {"simulate: an unknown preset", "simulate --preset nope --out {D}/s", 1, "unknown preset \"nope\"", "s/events.imdev"},
    {"simulate: --duration 0", "simulate --preset train --duration 0 --out {D}/s", 2, "--duration: must be a number within [0.001, 86400] s, got 0", "s"},
    {"simulate: a damaged --config", "simulate --config {D}/unsorted.txt --out {D}/s", 1, "{D}/unsorted.txt", "s/events.imdev"},
    {"render: an empty file", "render {D}/empty.imdev --out {D}/fr", 1, "{D}/empty.imdev: empty file", "fr/frames.json"},
    {"render: --every 0", "render {D}/rec --out {D}/fr --every 0", 2, "--every: must be a whole number within [1, 1000000], got 0", "fr"},
    {"devices: an unknown option", "devices --fast", 2, "--fast", ""},
    {"no subcommand", "frobnicate", 2, "frobnicate", ""},
};

// Runs a command that makes an input; the test cannot go on without it.
void prepare(const std::string& command_line) {
  const auto r = run_command(command_line);
  if (r.exit_code != 0) throw std::runtime_error(command_line + " failed: " + r.output);
}

// The inputs, prepared once: a recording, a model and a run of it, and the bad files and folders.
class BadInputs {
 public:
  BadInputs() {
    const std::string d = dir_.path().string(), imd = test::imd_binary();
    prepare(imd + " simulate --quiet --preset train --duration 1.5 --seed 5 --out " + d + "/rec");
    prepare(imd + " simulate --quiet --preset test-hand-130 --duration 0.3 --seed 6 --out " + d + "/other");
    prepare(imd + " train --quiet " + d + "/rec --out " + d + "/model");
    prepare(imd + " run --quiet " + d + "/rec --model " + d + "/model --out " + d + "/run");
    fs::create_directories(d + "/folder");
    // A real bag (events only, no motion topic) and a copy cut inside its first chunk.
    if (test::data_dir().empty()) throw std::runtime_error("IMD_DATA_DIR is not set: the bag rows need its rosbag_event_camera_evt3");
    const std::string bag = test::read_bytes(test::data_dir() + "/rosbag_event_camera_evt3/test_events_1.bag");
    test::write_bytes(d + "/events.bag", bag);
    test::write_bytes(d + "/cut.bag", bag.substr(0, 10000));
    test::write_bytes(d + "/empty.imdev", "");
    test::write_bytes(d + "/image.imdev", "\x89PNG\r\n\x1a\n not events");
    test::write_bytes(d + "/unsorted.txt", "# geometry 10x10\n5000 1 1 1\n3 1 1 1\n");  // beyond the 500 us reorder window
    test::write_bytes(d + "/outside.txt", "# geometry 10x10\n5 1 1 1\n6 11 1 1\n");
    fs::copy(d + "/model", d + "/model_missing");
    fs::remove(d + "/model_missing/model.json");
    fs::create_directories(d + "/bigger");
    test::write_bytes(d + "/bigger/events.txt", "# geometry 400x300\n5 1 1 1\n6 2 1 0\n");
    fs::copy(d + "/rec/joints.txt", d + "/bigger/joints.txt");
    fs::copy(d + "/model", d + "/model_fifo");
    fs::remove(d + "/model_fifo/model.json");
    // FIFOs where files are read: opening one would wait for a writer for ever.
    if (::mkfifo((d + "/model_fifo/model.json").c_str(), 0600) != 0 || ::mkfifo((d + "/config.fifo").c_str(), 0600) != 0)
      throw std::runtime_error("mkfifo failed in " + d);
    fs::copy(d + "/model", d + "/model_damaged");
    test::write_bytes(d + "/model_damaged/model.json", "{\"format\": \"imd ego-motion model\", \"kind\": \"flow-field\"");
    fs::copy(d + "/model", d + "/model_kind_null");
    const std::string field_json = test::read_bytes(d + "/model/model.json");
    test::write_bytes(d + "/model_kind_null/model.json", std::regex_replace(field_json, std::regex("\"kind\": \"flow-field\""), "\"kind\": null"));
    // An SVR model damaged as files get damaged: cut, a number replaced, swapped, emptied, gone.
    prepare(imd + " train --quiet " + d + "/rec --out " + d + "/svr --model svr --cv 2 --c-grid 1 --gamma-grid 1 --nu-grid 0.5 --max-samples 40");
    const auto damaged = [&](const std::string& name, const std::string& file, const std::function<std::string(std::string)>& change) {
      fs::copy(d + "/svr", d + "/" + name);
      test::write_bytes(d + "/" + name + "/" + file, change(test::read_bytes(d + "/svr/" + file)));
    };
    const auto first_coefficient = [](const std::string& to) {
      return [to](std::string svm) {
        const std::size_t at = svm.find("\nSV\n") + 4;
        return svm.replace(at, svm.find(' ', at) - at, to);
      };
    };
    damaged("svr_cut", "mu_vx.svm", [](std::string svm) { return svm.substr(0, svm.size() / 2); });
    damaged("svr_nan", "mu_vy.svm", first_coefficient("nan"));
    damaged("svr_huge", "mu_vy.svm", first_coefficient("1e999"));
    damaged("svr_swapped", "chol_a.svm", [&](std::string) { return test::read_bytes(d + "/svr/chol_b.svm"); });
    test::write_bytes(d + "/svr_swapped/chol_b.svm", test::read_bytes(d + "/svr/chol_a.svm"));
    damaged("svr_range", "inputs.range", [](std::string range) { return range.substr(0, range.size() - 1); });
    damaged("svr_empty", "chol_c.svm", [](std::string) { return std::string(); });
    damaged("svr_missing", "chol_b.svm", [](std::string s) { return s; });
    fs::remove(d + "/svr_missing/chol_b.svm");
    damaged("svr_extra", "mu_vx.svm", [](std::string s) { return s; });
    fs::copy(d + "/svr/mu_vx.svm", d + "/svr_extra/extra.svm");
    // A native file whose header declares a 65535x65535 sensor, bytes as native_format.hpp
    // documents them: legal events, but more pixels than the per-pixel stages allocate for.
    std::string huge = std::string("\x89IMDEVT\n", 8);
    const auto le = [&huge](std::uint64_t v, int bytes) {
      for (int i = 0; i < bytes; ++i) huge += static_cast<char>((v >> (8 * i)) & 0xff);
    };
    le(1, 4), le(16, 4), le(65535, 4), le(65535, 4), le(100, 8);
    for (std::uint64_t i = 0; i < 100; ++i) le(i * 1000, 8), le(i % 50, 2), le(i % 40, 2), le(i % 2, 1), le(0, 3);
    test::write_bytes(d + "/huge.imdev", huge);
    fs::create_directories(d + "/huge");
    test::write_bytes(d + "/huge/events.imdev", huge);
    fs::copy(d + "/rec/joints.txt", d + "/huge/joints.txt");
    // Joint logs with line 10 broken four ways.
    const std::string joints = test::read_bytes(d + "/rec/joints.txt");
    for (const std::string bad : {"nan", "inf", "back", "repeat"}) {
      fs::create_directories(d + "/" + bad);
      fs::copy(d + "/rec/events.imdev", d + "/" + bad + "/events.imdev");
      std::istringstream in(joints);
      std::string line, out, previous_t;
      for (int n = 1; std::getline(in, line); ++n) {
        std::istringstream fields(line);
        std::string t, q0, rest;
        fields >> t >> q0;
        std::getline(fields, rest);
        if (n == 10) line = bad == "back" ? "5 " + q0 + rest : bad == "repeat" ? previous_t + " " + q0 + rest : t + " " + bad + rest;
        previous_t = t;
        out += line + "\n";
      }
      test::write_bytes(d + "/" + bad + "/joints.txt", out);
    }
  }
  std::string expand(const std::string& text) const { return std::regex_replace(text, std::regex("\\{D\\}"), dir_.path().string()); }
  const fs::path& path() const { return dir_.path(); }

 private:
  test::TempDir dir_;
};

void expect_refused(const BadInputs& inputs, const BadInput& c) {
  const auto r = run_command(test::imd_binary() + " " + inputs.expand(c.args));
  EXPECT_EQ(r.exit_code, c.exit_code) << c.name << ": " << r.output;
  const std::string message = inputs.expand(c.message);
  EXPECT_NE(r.output.find(message), std::string::npos) << c.name << ": expected \"" << message << "\" in: " << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.name << ": not one line: " << r.output;
  EXPECT_EQ(r.output.rfind(c.exit_code == 2 ? "imd: usage error: " : "imd: error: ", 0), 0u) << c.name << ": " << r.output;
  if (*c.no_output) {
    const fs::path out = inputs.path() / c.no_output;
    EXPECT_FALSE(fs::exists(out)) << c.name << ": left " << out;
    fs::remove_all(out);
  }
  for (const auto& e : fs::recursive_directory_iterator(inputs.path()))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << c.name << ": left " << e.path();
}

// One test for the whole table, so that the inputs are made once (ctest runs each test in a
// process of its own).
TEST(BadInputMatrix, EverySubcommandExitsWithOneLineAndNoOutput) {
  const BadInputs inputs;
  for (const BadInput& c : kCases) {
    SCOPED_TRACE(c.name);
    expect_refused(inputs, c);
  }
}

}  // namespace
}  // namespace imd
