#include "io/temporary_files.hpp"

#include <sys/wait.h>

#include <csignal>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <system_error>
#include <vector>

namespace imd {

namespace {

struct Registry {
  std::mutex mutex;
  std::vector<std::string> paths;
  std::vector<int> children;
};

// Never destroyed: an interruption may come while static destructors run.
Registry& registry() {
  static Registry* r = new Registry;
  return *r;
}

void forget(Registry& r, const std::string& path) {
  const auto it = std::find(r.paths.begin(), r.paths.end(), path);
  if (it != r.paths.end()) r.paths.erase(it);
}

}  // namespace

TemporaryPath::TemporaryPath(const std::function<std::string()>& make) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  path_ = make();
  r.paths.push_back(path_);
}

TemporaryPath::~TemporaryPath() {
  if (!registered_) return;
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  forget(r, path_);
}

void TemporaryPath::commit(const std::function<void()>& into_place) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  into_place();
  forget(r, path_);
  registered_ = false;
}

ChildProcess::ChildProcess(const std::function<int()>& spawn) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  pid_ = spawn();
  if (pid_ > 0) r.children.push_back(pid_);
}

ChildProcess::~ChildProcess() {
  if (pid_ <= 0) return;
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  r.children.erase(std::remove(r.children.begin(), r.children.end(), pid_), r.children.end());
}

int remove_all_temporaries() {
  Registry& r = registry();
  r.mutex.lock();  // never unlocked: the process exits next
  for (const int pid : r.children) {
    ::kill(pid, SIGTERM);
    ::waitpid(pid, nullptr, 0);
  }
  r.children.clear();
  for (const std::string& p : r.paths) {
    std::error_code ignored;
    std::filesystem::remove_all(p, ignored);
  }
  const int n = static_cast<int>(r.paths.size());
  r.paths.clear();
  return n;
}

}  // namespace imd
