// Interrupting a command: SIGTERM or SIGINT at any moment from its start removes every temporary
// it made, leaves the outputs of an earlier complete run as they were, and exits 143 or 130. A full
// disk (a file-size limit, a 64 KiB tmpfs) fails each command with a clear error and leaves nothing.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imd {
namespace {

namespace fs = std::filesystem;
using test::run_command;

// Whether `pid` has SIGTERM and SIGINT blocked: the first thing imd's launcher does, so from
// then on every signal must be honoured.
bool blocks_interruptions(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("SigBlk:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return (mask >> (SIGTERM - 1) & 1) && (mask >> (SIGINT - 1) & 1);
    }
  return false;
}

struct Outcome {
  bool exited = false;   // false: killed by the signal itself
  int code = -1;         // the exit status, or the signal that killed it
  bool reached_start = false;  // it had blocked the signals before it was sent
};

// Starts `imd ARGS` (output to /dev/null); once it has blocked the signals (or at once when
// `from_spawn`), waits `delay` and sends `signal`, then waits for it to end.
Outcome signal_after(const std::vector<std::string>& args, std::chrono::microseconds delay, int signal, bool from_spawn) {
  std::vector<std::string> words = {test::imd_binary()};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);
  Outcome o;
  int status = 0;
  bool ended = false;
  if (!from_spawn) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!(o.reached_start = blocks_interruptions(pid)) && std::chrono::steady_clock::now() < give_up) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        ended = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  if (!ended) {
    std::this_thread::sleep_for(delay);
    kill(pid, signal);
    waitpid(pid, &status, 0);
  }
  o.exited = WIFEXITED(status);
  o.code = o.exited ? WEXITSTATUS(status) : WTERMSIG(status);
  return o;
}

// Every unfinished name left in `dir`: a temporary file or folder (.partial) or an earlier
// folder moved aside (.old-).
std::vector<std::string> leftovers_in(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".partial") != std::string::npos || name.find(".old-") != std::string::npos) found.push_back(entry.path().string());
  }
  return found;
}

std::string snapshot(const fs::path& p) {
  if (!fs::exists(p)) return "(absent)";
  if (!fs::is_directory(p)) return test::read_bytes(p.string());
  std::string all;
  for (const auto& e : fs::recursive_directory_iterator(p))
    if (e.is_regular_file()) all += e.path().string() + "\n" + test::read_bytes(e.path().string());
  return all;
}

// A recording, a model and a run of the pipeline on it, made once for all the tests.
class Interruption : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    const std::string imd = test::imd_binary();
    ASSERT_EQ(run_command(imd + " simulate --quiet --preset test-hand-130 --duration 2.5 --seed 3 --out " + rec()).exit_code, 0);
    ASSERT_EQ(run_command(imd + " train --quiet " + rec() + " --out " + model()).exit_code, 0);
    ASSERT_EQ(run_command(imd + " run --quiet " + rec() + " --model " + model() + " --out " + file("run")).exit_code, 0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string file(const std::string& name) { return dir_->file(name); }
  static std::string rec() { return file("rec"); }
  static std::string model() { return file("model"); }

  // A command writing `out` (a file, or a folder whose complete form holds `complete`).
  struct Command {
    std::string name;
    std::vector<std::string> args;  // without the output
    std::vector<std::string> out_args;  // how the output is named: {"--out"} or {} (a positional)
    std::string complete;  // the file a complete folder holds; "" for a file output
  };
  static std::vector<Command> commands() {
    const std::string labelled = file("run") + "/labelled.imdlab";
    return {{"run", {"run", "--quiet", rec(), "--model", model()}, {"--out"}, "run.json"},
            {"convert", {"convert", "--quiet", rec() + "/events.imdev"}, {}, ""},
            {"eval", {"eval", labelled, "--truth", rec()}, {"--out"}, "eval.json"},
            {"corners", {"corners", "--quiet", "--backend", "cpu", rec() + "/events.imdev"}, {"--out"}, ""},
            {"track", {"track", "--quiet", rec()}, {"--out"}, ""},
            {"simulate", {"simulate", "--quiet", "--preset", "train", "--duration", "30"}, {"--out"}, "meta.json"},
            {"render", {"render", rec(), "--labelled", labelled, "--window", "5ms"}, {"--out"}, "frames.json"},
            {"train", {"train", "--quiet", rec()}, {"--out"}, "model.json"}};
  }

  static bool is_complete(const Command& c, const fs::path& out) {
    return c.complete.empty() ? fs::is_regular_file(out) : fs::is_regular_file(out / c.complete);
  }

  // Signals `c` `delay` after it started, writing `out` (absent before, or holding `earlier`
  // from a complete run): it exits 128 + the signal and leaves `out` as it was, or it ended
  // first (0) with `out` complete; never a temporary left.
  static void expect_honoured(const Command& c, const fs::path& out, std::chrono::microseconds delay, int signal, bool from_spawn) {
    const std::string before = snapshot(out);
    std::vector<std::string> args = c.args;
    args.insert(args.end(), c.out_args.begin(), c.out_args.end());
    args.push_back(out.string());
    const Outcome o = signal_after(args, delay, signal, from_spawn);
    const std::string what = c.name + " signalled " + std::to_string(delay.count()) + " us after " +
                             (from_spawn ? "its spawn" : "it started");
    if (from_spawn && !o.exited) {
      // Killed before its first instruction: nothing of it ran, so nothing is left either.
      EXPECT_EQ(o.code, signal) << what;
      EXPECT_TRUE(snapshot(out) == before) << what << ": the output changed";
    } else if (o.exited && o.code == 0) {
      EXPECT_TRUE(is_complete(c, out)) << what << ": ended, incomplete";
    } else {
      EXPECT_TRUE(o.exited) << what << ": killed by signal " << o.code << " instead of cleaning up"
                            << (o.reached_start ? "" : " (it never blocked the signals)");
      EXPECT_EQ(o.code, 128 + signal) << what;
      // As it was, or complete where the signal came after the output was in place.
      EXPECT_TRUE(snapshot(out) == before || is_complete(c, out)) << what << ": the output changed";
    }
    EXPECT_EQ(leftovers_in(out.parent_path()), std::vector<std::string>{}) << what;
  }

  static test::TempDir* dir_;
};

test::TempDir* Interruption::dir_ = nullptr;

// Every command, signalled from the moment it has started (before its libraries have loaded)
// to well into its work, by SIGTERM and SIGINT in turn: 130 or 143 with nothing left, or a
// complete output where it had finished.
TEST_F(Interruption, EveryCommandHonoursASignalAtAnyMoment) {
  const std::vector<int> delays_ms = {0, 5, 10, 50, 300};
  int k = 0;
  for (const Command& c : commands()) {
    for (const int ms : delays_ms) {
      const int signal = k++ % 2 ? SIGINT : SIGTERM;
      const fs::path out = file("fresh-" + c.name + "-" + std::to_string(ms) + (c.complete.empty() ? ".out" : ""));
      expect_honoured(c, out, std::chrono::milliseconds(ms), signal, false);
    }
    // At once after the spawn: perhaps before the program's first instruction, where no program
    // can catch a signal.
    expect_honoured(c, file("spawned-" + c.name + (c.complete.empty() ? ".out" : "")), std::chrono::microseconds(0), SIGTERM, true);
  }
}

// Into an earlier complete output (a rerun): an interrupted rerun leaves it byte for byte.
TEST_F(Interruption, ARerunInterruptedLeavesTheEarlierOutput) {
  for (const Command& c : commands()) {
    if (c.name != "run" && c.name != "simulate" && c.name != "train") continue;
    const fs::path out = c.name == "run" ? fs::path(file("run")) : c.name == "train" ? fs::path(model()) : fs::path(file("sim"));
    if (c.name == "simulate") {
      ASSERT_EQ(run_command(test::imd_binary() + " simulate --quiet --preset train --duration 0.2 --out " + out.string()).exit_code, 0);
    }
    const Command copy = c;
    expect_honoured(copy, out, std::chrono::milliseconds(300), SIGTERM, false);
    expect_honoured(copy, out, std::chrono::milliseconds(20), SIGINT, false);
  }
}

// The commands that write folders, each onto a full disk at `limit` (a shell prefix: a file-size
// limit, or a cd onto a small tmpfs): exit 1, a one-line message naming the file and why, and
// nothing under the output's name. `dir` holds the inputs; `out_dir` is where outputs go.
void expect_full_disk_refusals(const std::string& prefix, const std::string& dir, const std::string& out_dir, const std::string& why) {
  const std::string imd = test::imd_binary(), rec = dir + "/rec", run = dir + "/run";
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"simulate", "simulate --quiet --preset train --duration 0.3 --out " + out_dir + "/sim"},
      {"run", "run --quiet " + rec + " --model " + dir + "/model --out " + out_dir + "/run"},
      {"render", "render --quiet " + rec + " --labelled " + run + "/labelled.imdlab --window 5ms --out " + out_dir + "/render"},
      {"eval", "eval " + run + "/labelled.imdlab --truth " + rec + " --out " + out_dir + "/eval"},
      {"convert", "convert --quiet " + rec + "/events.imdev " + out_dir + "/events.txt"}};
  for (const auto& [name, args] : commands) {
    const auto r = run_command(prefix + imd + " " + args);
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.output;
    EXPECT_NE(r.output.find("imd: error: " + out_dir + "/"), std::string::npos) << name << ": " << r.output;
    EXPECT_NE(r.output.find(why), std::string::npos) << name << ": " << r.output;
    EXPECT_EQ(r.output.find(".partial"), std::string::npos) << name << ": the message names a temporary: " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << name << ": " << r.output;
  }
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(out_dir)) left.push_back(e.path().string());
  EXPECT_EQ(left, std::vector<std::string>{}) << "left on the full disk";
}

class FullDisk : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    const std::string imd = test::imd_binary();
    ASSERT_EQ(run_command(imd + " simulate --quiet --preset test-hand-130 --duration 1 --seed 5 --out " + dir_->file("rec")).exit_code, 0);
    ASSERT_EQ(run_command(imd + " train --quiet " + dir_->file("rec") + " --out " + dir_->file("model")).exit_code, 0);
    ASSERT_EQ(run_command(imd + " run --quiet " + dir_->file("rec") + " --model " + dir_->file("model") + " --out " + dir_->file("run")).exit_code, 0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static test::TempDir* dir_;
};

test::TempDir* FullDisk::dir_ = nullptr;

TEST_F(FullDisk, AFileSizeLimitFailsEachCommandClearlyAndLeavesNothing) {
  const std::string out = dir_->file("limited");
  fs::create_directories(out);
  // ulimit -f counts 1024-byte blocks: 8 KiB, short of each command's first large file.
  expect_full_disk_refusals("ulimit -f 8; ", dir_->path().string(), out, "File too large");
}

TEST_F(FullDisk, ASmallFilesystemFailsEachCommandClearlyAndLeavesNothing) {
  const std::string mount_point = dir_->file("tmpfs");
  fs::create_directories(mount_point);
  const auto mounted = run_command("mount -t tmpfs -o size=64k imd-test " + mount_point + " 2>&1");
  if (mounted.exit_code != 0) GTEST_SKIP() << "SKIPPED LOUDLY: cannot mount a 64 KiB tmpfs here (" << mounted.output
                                           << "); the file-size-limit test covers the same path";
  expect_full_disk_refusals("", dir_->path().string(), mount_point, "No space left on device");
  run_command("umount " + mount_point);
}

}  // namespace
}  // namespace imd
