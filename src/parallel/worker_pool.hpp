#pragma once
// A fixed set of worker threads that run one task each per call, the caller being worker 0, and
// return when all are done. Made once and reused, so a call costs a wake-up, not a thread start.
// Waits spin for a short while before they sleep: calls come in quick succession (a packet
// after another), and waking a sleeping thread costs a fifth of a millisecond on a virtual
// machine, as much as a small packet's work.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace imd {

// A fixed set of threads that run one task together and wait for each other (the strips').
class WorkerPool {
 public:
  explicit WorkerPool(unsigned workers);  // workers - 1 threads are started
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  unsigned size() const { return static_cast<unsigned>(threads_.size()) + 1; }  // the workers, the caller's included
  // Runs task(k) for k = 0 .. size() - 1, task(0) on the calling thread. Rethrows the exception of
  // the lowest-numbered worker that threw, once all have finished.
  void run(const std::function<void(unsigned)>& task);

 private:
  void serve(unsigned worker);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(unsigned)>* task_ = nullptr;
  // Written under the mutex; read without it by the spinning waits.
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<unsigned> running_{0};
  std::atomic<bool> stopping_{false};
  std::vector<std::exception_ptr> errors_;
};

// The number of workers "all cores" means here: the hardware's count, at least 1.
unsigned all_cores();

}  // namespace imd
