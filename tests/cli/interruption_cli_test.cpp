// Interrupting a command: SIGTERM or SIGINT mid-run removes every temporary it made, leaves the
// outputs of an earlier complete run as they were, and exits 143 or 130. Writing past a file-size
// limit (a full disk, as a test can make one) fails with a clear error and leaves nothing.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imd {
namespace {

namespace fs = std::filesystem;
using test::run_command;

// Every path below `dir` whose name marks it unfinished.
std::vector<std::string> temporaries_in(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().filename().string().find(".partial") != std::string::npos) found.push_back(entry.path().string());
  return found;
}

struct Interrupted {
  int exit_code = -1;       // 128 + the signal where it was interrupted; 0 if it ended first
  bool saw_temporary = false;
};

// Whether process `pid` has `file` open.
bool has_open(pid_t pid, const fs::path& file) {
  std::error_code ec;
  for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec))
    if (fs::read_symlink(fd.path(), ec) == file) return true;
  return false;
}

// Starts `imd ARGS` (output to /dev/null), waits until a temporary appears under `watch` (or,
// for a command that makes none until its end, until it has `reading` open), sends `signal`,
// and waits for it to end.
Interrupted interrupt(const std::vector<std::string>& args, const fs::path& watch, int signal, const fs::path& reading = {}) {
  const auto after = std::chrono::milliseconds(20000);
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
  Interrupted result;
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (std::chrono::steady_clock::now() - start < after) {
    if (waitpid(pid, &status, WNOHANG) == pid) {  // it ended before the signal
      result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      return result;
    }
    if (reading.empty() ? fs::exists(watch) && !temporaries_in(watch).empty() : has_open(pid, reading)) {
      result.saw_temporary = reading.empty();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, signal);
  waitpid(pid, &status, 0);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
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

  // The command interrupted, and nothing of it left: `out` has no temporary, and what `out` held
  // from an earlier complete run (`earlier`, a file or folder) is byte for byte as it was.
  static void expect_clean_interruption(const std::vector<std::string>& args, const fs::path& out, int signal,
                                        const std::string& earlier = "", const fs::path& reading = {}) {
    std::string before;
    if (!earlier.empty()) before = snapshot(earlier);
    const Interrupted r = interrupt(args, out, signal, reading);
    EXPECT_EQ(r.exit_code, 128 + signal) << args[0] << (r.exit_code == 0 ? ": ended before the signal; make its input larger" : "");
    EXPECT_TRUE(temporaries_in(fs::is_directory(out) ? out : out.parent_path()).empty()) << args[0];
    if (!earlier.empty()) {
      EXPECT_EQ(snapshot(earlier), before) << args[0] << ": the earlier output changed";
    }
  }
  static std::string snapshot(const fs::path& p) {
    if (!fs::is_directory(p)) return test::read_bytes(p.string());
    std::string all;
    for (const auto& e : fs::recursive_directory_iterator(p)) {
      if (e.is_regular_file()) all += e.path().string() + "\n" + test::read_bytes(e.path().string());
    }
    return all;
  }

  static void simulate_leaves_the_earlier_recording() {
    const std::string out = file("sim");
    ASSERT_EQ(run_command(test::imd_binary() + " simulate --quiet --preset train --duration 0.2 --out " + out).exit_code, 0);
    expect_clean_interruption({"simulate", "--quiet", "--preset", "train", "--duration", "30", "--out", out}, out, SIGTERM, out);
  }

  static void convert_and_corners_by_ctrl_c() {
    const std::string out = file("convert");
    fs::create_directories(out);
    expect_clean_interruption({"convert", "--quiet", rec() + "/events.imdev", out + "/events.txt"}, out, SIGINT);
    expect_clean_interruption({"corners", "--quiet", "--backend", "cpu", rec() + "/events.imdev", "--out", out + "/corners.imdev",
                               "--scores", out + "/scores.imdarr"},
                              out, SIGINT);
    EXPECT_TRUE(fs::is_empty(out));
  }

  static void track_and_run_leave_the_earlier_run() {
    const std::string out = file("track");
    fs::create_directories(out);
    expect_clean_interruption({"track", "--quiet", rec(), "--out", out + "/flow.imdflow"}, out, SIGTERM);
    expect_clean_interruption({"run", "--quiet", rec(), "--model", model(), "--out", file("run")}, file("run"), SIGTERM, file("run"));
  }

  static void train_leaves_the_earlier_model() {
    // Training makes its temporary folder only at the end, so it is signalled once it reads the events.
    expect_clean_interruption({"train", "--quiet", rec(), "--out", model()}, file("."), SIGTERM, model(),
                              fs::canonical(rec() + "/events.imdev"));
  }

  static void eval_and_render_stop_their_figures() {
    const std::string eval = file("eval"), frames = file("frames");
    expect_clean_interruption({"eval", file("run") + "/labelled.imdlab", "--truth", rec(), "--out", eval}, eval, SIGTERM);
    expect_clean_interruption({"render", rec(), "--labelled", file("run") + "/labelled.imdlab", "--out", frames, "--window", "5ms"},
                              frames, SIGINT);
  }

  static test::TempDir* dir_;
};

test::TempDir* Interruption::dir_ = nullptr;

// One test (one process) for every command, so that the recording, model and run are made once.
TEST_F(Interruption, EveryCommandRemovesItsTemporaries) {
  simulate_leaves_the_earlier_recording();
  convert_and_corners_by_ctrl_c();
  track_and_run_leave_the_earlier_run();
  train_leaves_the_earlier_model();
  eval_and_render_stop_their_figures();
}

TEST(FullDisk, AWriteBeyondTheLimitFailsClearlyAndLeavesNothing) {
  test::TempDir dir;
  const std::string out = dir.file("out.txt");
  ASSERT_EQ(run_command(test::imd_binary() + " simulate --quiet --preset train --duration 0.3 --out " + dir.file("rec")).exit_code, 0);
  // ulimit -f counts 1024-byte blocks: 2 MB, well short of the text file.
  const auto r = run_command("ulimit -f 2048; " + test::imd_binary() + " convert --quiet " + dir.file("rec") + "/events.imdev " + out);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(out + ": "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(temporaries_in(dir.path()).empty());
}

}  // namespace
}  // namespace imd
