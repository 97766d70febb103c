#include "io/evt3_format.hpp"

#include "io/format_error.hpp"
#include "io/prophesee_header.hpp"

namespace imd {

Evt3Reader::Evt3Reader(const std::string& path, std::optional<SensorGeometry> geometry, std::int64_t reorder_window_us)
    : input_(path), words_(1 << 17) {
  const PropheseeHeader h = read_prophesee_header(input_);
  if (!h.encoding.empty() && h.encoding != "EVT3")
    throw FormatError::in_file(path, "header says " + h.encoding + ", not EVT 3.0");
  info_.path = path;
  info_.format = "evt3";
  info_.geometry = raw_file_geometry(h, geometry, path);
  input_.require_whole_records(2, "a 16-bit word");
  validator_ = EventValidator(path, info_.geometry, reorder_window_us);
}

namespace {

// Events checked and appended, each failure at the byte of its word.
struct FileSink {
  EventValidator& validator;
  EventBuffer& out;
  const std::string& path;
  std::uint64_t base;  // the byte offset of word 0
  void event(const Event& e, std::size_t i) {
    validator.check_at_byte(e, base + 2 * i);
    out.push_back(e);
  }
  void trigger(const TriggerEvent&, std::size_t) {}
  [[noreturn]] void fail(std::size_t i, const std::string& what) { throw FormatError::at_byte(path, base + 2 * i, what); }
};

}  // namespace

bool Evt3Reader::decode_more(EventBuffer& out) {
  const std::uint64_t base = input_.offset();
  const std::size_t n = input_.read_some(std::as_writable_bytes(std::span(words_))) / 2;
  if (n == 0) return false;
  out.reserve(n * 2);
  FileSink sink{validator_, out, input_.path(), base};
  decoder_.decode(std::span<const std::uint16_t>(words_.data(), n), sink);
  return true;
}

}  // namespace imd
