#include "corners/corner_detector.hpp"

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>

namespace imd {

void CornerDetector::process_in_chunks(EventSpan events, std::size_t chunk_events, std::span<CornerEvent> out,
                                       const std::function<void(std::size_t)>& beside) {
  check_chunks(events, chunk_events, out);
  // After beside throws, the rest of the packet's corners are still found, then it goes on.
  std::exception_ptr beside_error;
  const auto run_beside = [&](std::size_t k) {
    if (beside_error) return;
    try {
      beside(k);
    } catch (...) {
      beside_error = std::current_exception();
    }
  };
  std::vector<CornerEvent> chunk;
  std::size_t k = 0;
  for (std::size_t first = 0; first < events.size(); first += chunk_events, ++k) {
    run_beside(k);
    chunk.clear();
    const auto keep = [&] { std::copy(chunk.begin(), chunk.end(), out.begin() + static_cast<std::ptrdiff_t>(first)); };
    try {
      process(events.subspan(first, std::min(chunk_events, events.size() - first)), chunk);
    } catch (...) {
      keep();  // the events before an event outside the sensor are scored
      throw;
    }
    keep();
  }
  run_beside(k);
  if (beside_error) std::rethrow_exception(beside_error);
}

void CornerDetector::check_chunks(EventSpan events, std::size_t chunk_events, std::span<CornerEvent> out) {
  if (chunk_events == 0) throw std::invalid_argument("the corner stage's chunks need at least one event");
  if (out.size() != events.size())
    throw std::invalid_argument("the corner stage writes " + std::to_string(events.size()) + " corner events into room for " +
                                std::to_string(out.size()));
}

}  // namespace imd
