#pragma once
// The temporaries a process has made and not yet renamed into place (AtomicOutput's files,
// model folders written beside their final name, gnuplot's partial figures), so that a command
// interrupted by a signal can remove them all before it exits. This is process-wide by nature:
// a signal interrupts the process, not one stage.

#include <functional>
#include <string>

namespace imd {

// A temporary file or folder, registered for its lifetime.
class TemporaryPath {
 public:
  // make() creates the temporary (or, for one a child process will write, only names it) and
  // returns its path; it runs with the registry locked, so that no interruption falls between
  // the temporary's making and its registration.
  explicit TemporaryPath(const std::function<std::string()>& make);
  ~TemporaryPath();
  TemporaryPath(const TemporaryPath&) = delete;
  TemporaryPath& operator=(const TemporaryPath&) = delete;
  const std::string& path() const { return path_; }
  // Runs `into_place` (the rename) with the registry locked, then forgets the temporary: an
  // interruption sees it either before, as a temporary, or after, as the finished output.
  void commit(const std::function<void()>& into_place);

 private:
  std::string path_;
  bool registered_ = true;
};

// A child process writing one of the temporaries (gnuplot drawing a figure), registered while
// it runs, so that an interruption stops it before removing what it writes.
class ChildProcess {
 public:
  // spawn() starts it and returns its pid, with the registry locked as for TemporaryPath.
  explicit ChildProcess(const std::function<int()>& spawn);
  int pid() const { return pid_; }
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

 private:
  int pid_;
};

// Stops every registered child, then removes every registered temporary (files and whole
// folders); returns how many temporaries there were. For the interruption handler, just before
// the process exits: it waits out a commit under way, and leaves the registry locked, so that
// no thread makes or commits a temporary after it.
int remove_all_temporaries();

}  // namespace imd
