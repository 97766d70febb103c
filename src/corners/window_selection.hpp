#pragma once
// The q newest pixels of an event's window on a surface of sequence numbers (0: never fired),
// found by a selection rather than a sort, and the resulting binary patch as one bit mask per
// window row (bit c: column c). Shared by the fast CPU paths; the reference sorts instead.

#include <cstdint>
#include <vector>

namespace imd {

struct WindowBounds {
  int x0, x1, y0, y1;  // the window clipped to the sensor, inclusive
};

WindowBounds clipped_window(int x, int y, int radius, int width, int height);

// The sequence number of the q-th newest fired pixel in the window, or 1 when at most q pixels
// have fired (then every fired pixel is in the patch). Sequence numbers are unique, so the patch
// is exactly the pixels at least this new. `scratch` is reused between calls.
std::uint64_t oldest_in_patch(const std::uint64_t* surface, int width, WindowBounds b, std::uint64_t now,
                              std::uint32_t q, std::vector<std::uint64_t>& scratch);

// rows[r] for r in 0..2l: the pixels of window row r with sequence number >= oldest_kept.
void patch_rows(const std::uint64_t* surface, int width, int x, int y, int radius, WindowBounds b,
                std::uint64_t oldest_kept, std::uint32_t* rows);

}  // namespace imd
