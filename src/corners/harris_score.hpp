#pragma once
// The exact integer Harris score of one binary patch: the arithmetic every backend shares.

#include <cstdint>

#include "corners/harris_parameters.hpp"

namespace imd {

// `patch`: window_side² bytes, 1 where the pixel is among the q newest of the window.
std::int64_t harris_score(const std::uint8_t* patch, const HarrisTables& tables);

}  // namespace imd
