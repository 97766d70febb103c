#include "parallel/worker_pool.hpp"

#include <stdexcept>

namespace imd {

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
