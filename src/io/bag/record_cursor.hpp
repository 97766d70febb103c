#pragma once
// Reading the fields of a bag's records from memory: every read is checked against what remains
// of the record, so a corrupt length becomes a FormatError naming the file and the byte, never a
// read past the buffer or an allocation sized by the damage.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "io/format_error.hpp"

namespace imd {

// Where a buffer's bytes came from, for the messages of its errors.
struct BufferOrigin {
  const std::string* path = nullptr;  // the bag file
  // The file offset of the buffer's first byte; for a decompressed chunk, of the chunk's record.
  std::uint64_t file_offset = 0;
  bool decompressed = false;  // the buffer is a chunk's uncompressed data, not the file's bytes

  // A FormatError at `position` in the buffer: the exact file byte, or the chunk's byte and the
  // position in its uncompressed data.
  FormatError error_at(std::uint64_t position, const std::string& what) const {
    if (decompressed)
      return FormatError::at_byte(*path, file_offset,
                                  "in the chunk's uncompressed data at byte " + std::to_string(position) + ": " + what);
    return FormatError::at_byte(*path, file_offset + position, what);
  }
  // The file offset of `position` (the chunk's own offset inside decompressed data).
  std::uint64_t file_offset_of(std::uint64_t position) const { return decompressed ? file_offset : file_offset + position; }
};

// Little-endian fields of [position, end) of a buffer; positions count from the buffer's start.
class RecordCursor {
 public:
  RecordCursor() = default;  // an empty buffer
  RecordCursor(std::span<const std::uint8_t> buffer, BufferOrigin origin)
      : buffer_(buffer), origin_(origin), end_(buffer.size()) {}

  std::size_t position() const { return position_; }
  std::size_t remaining() const { return end_ - position_; }
  bool at_end() const { return position_ == end_; }
  const BufferOrigin& origin() const { return origin_; }
  std::span<const std::uint8_t> buffer() const { return buffer_; }

  // A fixed-size little-endian integer; `what` names it for the error.
  template <typename T>
  T read(const char* what) {
    require(sizeof(T), what);
    T v;
    std::memcpy(&v, buffer_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return v;
  }
  // The next n bytes.
  std::span<const std::uint8_t> take(std::uint64_t n, const char* what) {
    require(n, what);
    const auto out = buffer_.subspan(position_, static_cast<std::size_t>(n));
    position_ += static_cast<std::size_t>(n);
    return out;
  }
  std::string_view take_text(std::uint64_t n, const char* what) {
    const auto bytes = take(n, what);
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
  }
  // A cursor over the next n bytes alone (positions unchanged); this one moves past them.
  RecordCursor sub(std::uint64_t n, const char* what) {
    require(n, what);
    RecordCursor inner = *this;
    inner.end_ = position_ + static_cast<std::size_t>(n);
    position_ = inner.end_;
    return inner;
  }
  // The rest of this cursor's bytes.
  std::span<const std::uint8_t> rest() { return take(remaining(), "the rest"); }

  FormatError error(const std::string& what) const { return origin_.error_at(position_, what); }
  FormatError error_at(std::size_t position, const std::string& what) const { return origin_.error_at(position, what); }

 private:
  void require(std::uint64_t n, const char* what) const {
    if (n > remaining())
      throw error(std::string("expected ") + what + " (" + std::to_string(n) + " bytes), " + std::to_string(remaining()) +
                  " left in the record");
  }

  std::span<const std::uint8_t> buffer_;
  BufferOrigin origin_;
  std::size_t position_ = 0;
  std::size_t end_ = 0;
};

}  // namespace imd
