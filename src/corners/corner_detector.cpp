#include "corners/corner_detector.hpp"

#include <algorithm>
#include <stdexcept>

namespace imd {

void CornerDetector::process_in_chunks(EventSpan events, std::size_t chunk_events, std::vector<CornerEvent>& out,
                                       const std::function<void(std::size_t)>& beside) {
  if (chunk_events == 0) throw std::invalid_argument("the corner stage's chunks need at least one event");
  std::size_t k = 0;
  for (std::size_t first = 0; first < events.size(); first += chunk_events, ++k) {
    beside(k);
    process(events.subspan(first, std::min(chunk_events, events.size() - first)), out);
  }
  beside(k);
}

}  // namespace imd
