// Reading ahead on a thread of its own: the wrapped stream's events, in order, for any read
// size; its error where it would have come, and again on every read after.

#include "io/read_ahead_stream.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imd {
namespace {

TEST(ReadAheadStream, GivesTheStreamsEventsInOrderForAnyReadAndBlockSize) {
  const SensorGeometry g{64, 48};
  const EventBuffer events = test::synthetic_events(100003, g, 2);
  // (Blocks of a few events cost a thread start each: 7 events, over the first 2000 only.)
  const EventBuffer head(events.begin(), events.begin() + 2000);
  ReadAheadStream tiny(std::make_unique<test::VectorStream>(head, g), 7);
  EXPECT_EQ(test::read_all(tiny, 5), head);
  for (const std::size_t block : {std::size_t{1000}, std::size_t{65536}, std::size_t{200000}})
    for (const std::size_t read : {std::size_t{1}, std::size_t{777}, std::size_t{65536}}) {
      ReadAheadStream stream(std::make_unique<test::VectorStream>(events, g), block);
      EXPECT_EQ(stream.info().geometry, g);
      EXPECT_EQ(test::read_all(stream, read), events) << "block " << block << ", reads of " << read;
      EXPECT_EQ(stream.fraction_done(), 1.0);
      std::vector<Event> after(10);
      EXPECT_EQ(stream.read(after), 0u) << "ended streams stay ended";
    }
}

// Gives `good` events in reads of 100, then throws.
class FailingStream : public EventStream {
 public:
  explicit FailingStream(std::size_t good) : good_(good) { info_.geometry = {8, 8}; }
  const StreamInfo& info() const override { return info_; }
  std::size_t read(std::span<Event> out) override {
    if (given_ >= good_) throw std::runtime_error("byte 1234: a damaged record");
    const std::size_t n = std::min({out.size(), std::size_t{100}, good_ - given_});
    for (std::size_t i = 0; i < n; ++i) out[i] = make_event(static_cast<std::int64_t>(given_ + i), 1, 1, 1);
    given_ += n;
    return n;
  }
  double fraction_done() const override { return 0; }

 private:
  std::size_t good_, given_ = 0;
  StreamInfo info_;
};

TEST(ReadAheadStream, ThrowsTheStreamsErrorAfterItsGoodEventsAndOnEveryReadAfter) {
  ReadAheadStream stream(std::make_unique<FailingStream>(250), 100);
  std::vector<Event> out(1000);
  std::size_t got = 0;
  try {
    while (const std::size_t n = stream.read(out)) {
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(out[i].t, static_cast<std::int64_t>(got + i));
      got += n;
    }
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "byte 1234: a damaged record");
  }
  EXPECT_EQ(got, 250u);
  EXPECT_THROW(stream.read(out), std::runtime_error);
}

}  // namespace
}  // namespace imd
