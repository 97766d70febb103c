#pragma once
// A one-line progress display on stderr (events done, rate, percentage, ETA), only when stderr
// is a terminal and --quiet was not given; redrawn at most 5 times a second.

#include <chrono>
#include <cstdint>
#include <string>

namespace imd::cli {

class Progress {
 public:
  Progress(std::string label, bool quiet);
  ~Progress();
  void update(std::uint64_t events, double fraction_done);
  void finish();

 private:
  void draw(std::uint64_t events, double fraction_done);
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

// Wall-clock seconds since construction.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace imd::cli
