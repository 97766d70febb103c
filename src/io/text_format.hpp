#pragma once
// Text events, one a line: `t x y p`, '#' comments. t is integer microseconds or decimal seconds
// (the UZH Event Camera Dataset), detected from the first event line unless forced.
// Geometry: a leading comment naming `WxH` (imd writes `# geometry WxH`), else an explicit
// option, else one streaming pre-pass taking the largest x and y.

#include <memory>
#include <optional>
#include <string>

#include "events/event_stream.hpp"
#include "io/atomic_output.hpp"
#include "io/decoding_stream.hpp"
#include "io/event_validator.hpp"
#include "io/event_writer.hpp"
#include "io/line_reader.hpp"

namespace imd {

enum class TextTimeUnit { automatic, microseconds, seconds };

class TextReader : public DecodingStream {
 public:
  // `reorder_window_us`: how far back in time an event may be (io/event_validator.hpp); 0 strict.
  TextReader(const std::string& path, std::optional<SensorGeometry> geometry,
             TextTimeUnit unit = TextTimeUnit::automatic, std::int64_t reorder_window_us = 0);

  double fraction_done() const override { return lines_->fraction_done(); }

 protected:
  bool decode_more(EventBuffer& out) override;

 private:
  bool parse_event(std::string_view line, Event& e);
  std::unique_ptr<LineReader> lines_;
  TextTimeUnit unit_;
  EventValidator validator_;
};

class TextWriter : public EventWriter {
 public:
  TextWriter(const std::string& path, SensorGeometry geometry);
  void write(EventSpan events) override;
  void commit() override;

 private:
  AtomicOutput out_;
  EventValidator validator_;
  std::uint64_t count_ = 0;
  std::string text_;
};

}  // namespace imd
