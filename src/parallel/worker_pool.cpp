#include "parallel/worker_pool.hpp"

#include <chrono>
#include <stdexcept>

namespace imd {

namespace {

// How long a wait spins before it sleeps.
constexpr std::chrono::microseconds kSpin{3000};

// Returns once `ready()` is true or kSpin has passed; yields meanwhile, so that a thread with
// work on this core (a reader running ahead) runs instead. The caller then waits as before.
template <class Ready>
void spin_until(Ready ready) {
  const auto deadline = std::chrono::steady_clock::now() + kSpin;
  for (;;) {
    for (int k = 0; k < 16; ++k) {
      if (ready()) return;
      std::this_thread::yield();
    }
    if (std::chrono::steady_clock::now() >= deadline) return;
  }
}

}  // namespace

WorkerPool::WorkerPool(unsigned workers) : errors_(workers) {
  if (workers < 1) throw std::invalid_argument("a worker pool needs at least one worker");
  threads_.reserve(workers - 1);
  for (unsigned k = 1; k < workers; ++k) threads_.emplace_back([this, k] { serve(k); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::run(const std::function<void(unsigned)>& task) {
  {
    std::lock_guard lock(mutex_);
    task_ = &task;
    running_ = static_cast<unsigned>(threads_.size());
    ++generation_;
    for (std::exception_ptr& e : errors_) e = nullptr;
  }
  start_.notify_all();
  try {
    task(0);
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  spin_until([this] { return running_.load(std::memory_order_acquire) == 0; });
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return running_ == 0; });
  task_ = nullptr;
  for (const std::exception_ptr& e : errors_)
    if (e) std::rethrow_exception(e);
}

void WorkerPool::serve(unsigned worker) {
  std::uint64_t seen = 0;
  for (;;) {
    const std::function<void(unsigned)>* task;
    spin_until([&] { return stopping_.load(std::memory_order_relaxed) || generation_.load(std::memory_order_relaxed) != seen; });
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      task = task_;
    }
    try {
      (*task)(worker);
    } catch (...) {
      errors_[worker] = std::current_exception();
    }
    bool last;
    {
      std::lock_guard lock(mutex_);
      last = --running_ == 0;
    }
    if (last) done_.notify_one();
  }
}

unsigned all_cores() {
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? n : 1;
}

}  // namespace imd
