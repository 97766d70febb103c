#include "io/event_validator.hpp"

namespace imd {

EventValidator::EventValidator(std::string path, SensorGeometry geometry) : path_(std::move(path)), geometry_(geometry) {
  if (!geometry.valid()) throw FormatError::in_file(path_, "impossible sensor size " + geometry.to_string());
}

std::string EventValidator::problem(const Event& e) const {
  if (e.x >= geometry_.width || e.y >= geometry_.height)
    return "event at (" + std::to_string(e.x) + ", " + std::to_string(e.y) +
           ") is outside the " + geometry_.to_string() + " sensor";
  if (e.p > 1) return "polarity " + std::to_string(e.p) + " (expected 0 or 1)";
  return "time goes back from " + std::to_string(last_t_) + " us to " + std::to_string(e.t) +
         " us (expected non-decreasing timestamps)";
}

}  // namespace imd
