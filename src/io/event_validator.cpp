#include "io/event_validator.hpp"

#include <stdexcept>

namespace imd {

EventValidator::EventValidator(std::string path, SensorGeometry geometry, std::int64_t reorder_window_us)
    : path_(std::move(path)), geometry_(geometry), window_(static_cast<std::uint64_t>(reorder_window_us)) {
  if (!geometry.valid()) throw FormatError::in_file(path_, "impossible sensor size " + geometry.to_string());
  if (reorder_window_us < 0) throw std::invalid_argument("negative reorder window " + std::to_string(reorder_window_us) + " us");
}

std::string EventValidator::problem(const Event& e) const {
  if (e.x >= geometry_.width || e.y >= geometry_.height)
    return "event at (" + std::to_string(e.x) + ", " + std::to_string(e.y) +
           ") is outside the " + geometry_.to_string() + " sensor";
  if (e.p > 1) return "polarity " + std::to_string(e.p) + " (expected 0 or 1)";
  const std::string step = "time goes back from " + std::to_string(latest_t_) + " us to " + std::to_string(e.t) + " us";
  if (window_ == 0) return step + " (expected non-decreasing timestamps)";
  return step + ", " + std::to_string(static_cast<std::uint64_t>(latest_t_) - static_cast<std::uint64_t>(e.t)) +
         " us back, beyond the reorder window of " + std::to_string(window_) +
         " us (expected timestamps at most that far out of order; a larger reorder window accepts more)";
}

}  // namespace imd
