#pragma once
// Shared checks for damaged files: a reader must either fail with a FormatError that names the
// file and a location, or deliver events that are all valid; never crash (the sanitizer build
// runs these) and never hang.

#include <functional>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "events/event_stream.hpp"
#include "io/format_error.hpp"
#include "test_support.hpp"

namespace imd::test {

enum class Outcome { error, events };

using ReaderFactory = std::function<std::unique_ptr<EventStream>(const std::string&)>;

// Reads `path` whole. On FormatError checks its message names the file; on success checks every
// event lies inside the geometry with p in {0,1} and non-decreasing t.
inline Outcome read_damaged(const ReaderFactory& open, const std::string& path, EventBuffer* events = nullptr) {
  try {
    auto stream = open(path);
    EventBuffer all = read_all(*stream);
    const SensorGeometry g = stream->info().geometry;
    for (std::size_t i = 0; i < all.size(); ++i) {
      EXPECT_TRUE(g.contains(all[i].x, all[i].y) && all[i].p <= 1) << path << " event " << i;
      if (i > 0) {
        EXPECT_LE(all[i - 1].t, all[i].t) << path << " event " << i;
      }
    }
    if (events) *events = std::move(all);
    return Outcome::events;
  } catch (const FormatError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path, 0), 0u) << "message does not start with the file name: " << what;
    return Outcome::error;
  }
}

// True if `prefix` equals the first prefix.size() events of `full`.
inline bool is_prefix(const EventBuffer& prefix, const EventBuffer& full) {
  return prefix.size() <= full.size() && std::equal(prefix.begin(), prefix.end(), full.begin());
}

}  // namespace imd::test
