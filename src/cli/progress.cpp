#include "cli/progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace imd::cli {

Progress::Progress(std::string label, bool quiet)
    : label_(std::move(label)), enabled_(!quiet && isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { finish(); }

void Progress::update(std::uint64_t events, double fraction_done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  draw(events, fraction_done);
}

void Progress::draw(std::uint64_t events, double fraction) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(events) / elapsed / 1e6 : 0.0;
  const double eta = fraction > 0.001 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "\r%s: %.2f M events, %.1f M ev/s, %3.0f%%, ETA %.0f s   ", label_.c_str(),
               static_cast<double>(events) / 1e6, rate, 100.0 * fraction, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

}  // namespace imd::cli
