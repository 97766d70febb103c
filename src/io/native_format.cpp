#include "io/native_format.hpp"

#include <cstring>

#include "io/format_error.hpp"

namespace imd {

namespace {

std::array<std::byte, kNativeHeaderSize> make_header(SensorGeometry g, std::uint64_t count) {
  std::array<std::byte, kNativeHeaderSize> h{};
  const std::uint32_t version = kNativeVersion, record = sizeof(Event);
  std::memcpy(h.data(), kNativeMagic.data(), 8);
  std::memcpy(h.data() + 8, &version, 4);
  std::memcpy(h.data() + 12, &record, 4);
  std::memcpy(h.data() + 16, &g.width, 4);
  std::memcpy(h.data() + 20, &g.height, 4);
  std::memcpy(h.data() + 24, &count, 8);
  return h;
}

}  // namespace

NativeReader::NativeReader(const std::string& path, std::int64_t reorder_window_us) : input_(path) {
  std::array<std::byte, kNativeHeaderSize> h;
  input_.read_exact(h, "the 32-byte native header");
  if (std::memcmp(h.data(), kNativeMagic.data(), 8) != 0)
    throw FormatError::at_byte(path, 0, "not an imd native event file (wrong magic)");
  const auto version = load_le<std::uint32_t>(h.data() + 8);
  const auto record = load_le<std::uint32_t>(h.data() + 12);
  if (version != kNativeVersion)
    throw FormatError::at_byte(path, 8, "unsupported version " + std::to_string(version) + " (expected 1)");
  if (record != sizeof(Event))
    throw FormatError::at_byte(path, 12, "record size " + std::to_string(record) + " (expected 16)");
  info_.path = path;
  info_.format = "native";
  info_.geometry = {load_le<std::uint32_t>(h.data() + 16), load_le<std::uint32_t>(h.data() + 20)};
  if (!info_.geometry.valid())
    throw FormatError::at_byte(path, 16, "impossible sensor size " + info_.geometry.to_string());
  count_ = load_le<std::uint64_t>(h.data() + 24);
  const std::uint64_t body = input_.remaining();
  if (count_ > body / sizeof(Event) || count_ * sizeof(Event) != body)
    throw FormatError::at_byte(path, 24,
                               "header says " + std::to_string(count_) + " events (" +
                                   std::to_string(count_) + " x 16 bytes) but " +
                                   std::to_string(body) + " bytes follow the header");
  validator_ = EventValidator(path, info_.geometry, reorder_window_us);
}

std::size_t NativeReader::read(std::span<Event> out) {
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(out.size(), count_ - done_));
  if (n == 0) return 0;
  input_.read_exact(std::as_writable_bytes(out.first(n)), "an event record");
  for (std::size_t i = 0; i < n; ++i) {
    const Event& e = out[i];
    const std::uint64_t offset = kNativeHeaderSize + (done_ + i) * sizeof(Event);
    if ((e.reserved[0] | e.reserved[1] | e.reserved[2]) != 0)
      throw FormatError::at_byte(input_.path(), offset + 13, "reserved bytes of a record are not zero");
    validator_.check_at_byte(e, offset);
  }
  done_ += n;
  return n;
}

NativeWriter::NativeWriter(const std::string& path, SensorGeometry geometry)
    : out_(path), geometry_(geometry), validator_(path, geometry) {
  out_.write(make_header(geometry, 0));
}

void NativeWriter::write(EventSpan events) {
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    if ((e.reserved[0] | e.reserved[1] | e.reserved[2]) != 0)
      throw FormatError::in_file(out_.path(), "event with non-zero reserved bytes");
    validator_.check_at_byte(e, kNativeHeaderSize + (count_ + i) * sizeof(Event));
  }
  out_.write(std::as_bytes(events));
  count_ += events.size();
}

void NativeWriter::commit() {
  out_.patch(0, make_header(geometry_, count_));
  out_.commit();
}

}  // namespace imd
