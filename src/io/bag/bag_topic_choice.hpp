#pragma once
// Which topic of a bag to read: the one the caller names, or, when the caller names none, the
// only topic of the wanted message types.

#include <cstddef>
#include <span>
#include <string>

#include "io/bag/bag_reader.hpp"

namespace imd {

// The index into reader.topics() of `requested` (which must have one of `types`), or with
// `requested` empty the only topic of one of `types`. Throws FormatError naming the bag and
// listing the candidates (or every topic, when none fits); `what` says what is sought
// ("events", "IMU", "joints").
std::size_t choose_topic(const BagReader& reader, const std::string& requested, std::span<const char* const> types,
                         const std::string& what);

}  // namespace imd
