#include "io/reordering_stream.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <tuple>

#include "io/event_files.hpp"
#include "io/format_error.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

// Hands out its events at most `chunk` at a time, as a reader's packets would.
class ChunkedStream : public EventStream {
 public:
  ChunkedStream(EventBuffer events, std::size_t chunk) : events_(std::move(events)), chunk_(chunk) {
    info_.path = "chunked";
    info_.geometry = {64, 64};
  }
  const StreamInfo& info() const override { return info_; }
  std::size_t read(std::span<Event> out) override {
    const std::size_t n = std::min({out.size(), chunk_, events_.size() - pos_});
    std::copy_n(events_.begin() + static_cast<std::ptrdiff_t>(pos_), n, out.begin());
    pos_ += n;
    return n;
  }
  double fraction_done() const override { return 0; }

 private:
  EventBuffer events_;
  std::size_t chunk_, pos_ = 0;
  StreamInfo info_;
};

EventBuffer stable_sorted(EventBuffer events) {
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  return events;
}

// The counts by their definition: an event is moved when an earlier-read one has a later time.
ReorderCounts expected_counts(const EventBuffer& arrival) {
  ReorderCounts c;
  std::int64_t latest = INT64_MIN;
  for (const Event& e : arrival) {
    if (e.t < latest) {
      ++c.events;
      c.max_step_us = std::max(c.max_step_us, latest - e.t);
    }
    latest = std::max(latest, e.t);
  }
  return c;
}

// Sorted events (many sharing a time) shuffled within `window` µs: each gets a random delay in
// [0, window] and arrives in order of time + delay (ties at random), so none arrives more than
// `window` behind the latest before it.
EventBuffer disordered(std::size_t n, std::int64_t window, std::uint32_t seed) {
  EventBuffer sorted = test::synthetic_events(n, {64, 64}, seed);
  for (std::size_t i = 0; i < sorted.size(); ++i) {  // coarse times, so that many are equal; x tells equal ones apart
    sorted[i].t /= 8;
    sorted[i].x = static_cast<std::uint16_t>(i % 64);
  }
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::int64_t> delay(0, window);
  std::vector<std::tuple<std::int64_t, std::uint32_t, std::size_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = {sorted[i].t + delay(rng), rng(), i};
  std::sort(key.begin(), key.end());
  EventBuffer arrival(n);
  for (std::size_t i = 0; i < n; ++i) arrival[i] = sorted[std::get<2>(key[i])];
  return arrival;
}

EventBuffer read_in(ReorderingStream& s, std::size_t block) { return test::read_all(s, block); }

TEST(ReorderingStream, PutsEventsWithinTheWindowInStableTimeOrderAndCountsThem) {
  for (const std::int64_t window : {1, 37, 500}) {
    const EventBuffer arrival = disordered(50000, window, static_cast<std::uint32_t>(window));
    const ReorderCounts expected = expected_counts(arrival);
    ASSERT_GT(expected.events, 1000u) << "the shuffle moves many events";
    ReorderingStream s(std::make_unique<ChunkedStream>(arrival, 4096), window);
    EXPECT_EQ(read_in(s, 4096), stable_sorted(arrival)) << window;
    EXPECT_EQ(s.counts().events, expected.events) << window;
    EXPECT_EQ(s.counts().max_step_us, expected.max_step_us) << window;
    EXPECT_LE(s.counts().max_step_us, window);
  }
}

TEST(ReorderingStream, OutputDoesNotDependOnHowTheInputOrOutputIsChunked) {
  const EventBuffer arrival = disordered(70000, 500, 7);  // more than one internal block
  const EventBuffer expected = stable_sorted(arrival);
  for (const std::size_t in_chunk : {std::size_t{1}, std::size_t{7}, std::size_t{65536}, std::size_t{100000}})
    for (const std::size_t out_block : {std::size_t{1}, std::size_t{13}, std::size_t{65536}}) {
      if (in_chunk == 1 && out_block == 1) continue;  // same path as (1, 13), only slower
      ReorderingStream s(std::make_unique<ChunkedStream>(arrival, in_chunk), 500);
      EXPECT_EQ(read_in(s, out_block), expected) << in_chunk << " in, " << out_block << " out";
      EXPECT_EQ(s.counts().events, expected_counts(arrival).events);
    }
}

TEST(ReorderingStream, AcceptsExactlyTheWindowAndRefusesOneMicrosecondMore) {
  const auto ev = [](std::int64_t t, std::uint16_t x) { return make_event(t, x, 0, 1); };
  ReorderingStream ok(std::make_unique<ChunkedStream>(EventBuffer{ev(10, 0), ev(1000, 1), ev(500, 2), ev(1000, 3)}, 2), 500);
  EXPECT_EQ(test::read_all(ok), (EventBuffer{ev(10, 0), ev(500, 2), ev(1000, 1), ev(1000, 3)}));
  EXPECT_EQ(ok.counts().events, 1u);
  EXPECT_EQ(ok.counts().max_step_us, 500);
  ReorderingStream far(std::make_unique<ChunkedStream>(EventBuffer{ev(10, 0), ev(1000, 1), ev(499, 2)}, 2), 500);
  test::expect_format_error([&] { test::read_all(far); },
                            "chunked: event 2: time goes back from 1000 us to 499 us, 501 us back, beyond the reorder window of 500 us");
  EXPECT_THROW(ReorderingStream(std::make_unique<ChunkedStream>(EventBuffer{}, 1), -1), std::invalid_argument);
}

TEST(ReorderingStream, ReadersRefuseBeyondTheWindowNamingTheLineAndWindowZeroIsStrict) {
  test::TempDir dir;
  const std::string path = dir.file("events.txt");
  test::write_bytes(path, "# geometry 8x8\n10 1 1 1\n1000 2 2 1\n500 3 3 0\n1000 4 4 1\n");
  auto in_order = open_event_reader(path);  // the default window, 500 us
  EXPECT_EQ(test::read_all(*in_order),
            (EventBuffer{make_event(10, 1, 1, 1), make_event(500, 3, 3, 0), make_event(1000, 2, 2, 1), make_event(1000, 4, 4, 1)}));
  EXPECT_EQ(in_order->counts().events, 1u);
  ReadOptions narrow;
  narrow.reorder_window_us = 499;
  test::expect_format_error([&] { test::read_all(*open_event_reader(path, narrow)); },
                            path + ": line 4: time goes back from 1000 us to 500 us, 500 us back, beyond the reorder window of 499 us");
  ReadOptions strict;
  strict.reorder_window_us = 0;
  test::expect_format_error([&] { test::read_all(*open_event_reader(path, strict)); },
                            path + ": line 4: time goes back from 1000 us to 500 us (expected non-decreasing timestamps)");
}

// A real recording damaged as a camera's USB packets and merged streams damage one: pairs of
// events a few µs apart swapped, at the reader's and the reordering's block boundaries and at
// random. The damaged copy is written line by line here, the expectation parsed with iostreams.
TEST(ReorderingStream, RealTextRecordingWithSwappedEventsReadsAsItsStableSort) {
  IMD_REQUIRE_DATA();
  std::ifstream in(test::data_file("jstr_davis346_rotation_ball/events.txt"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 370996u);  // a comment, then 370,995 events
  const auto time_of = [&](std::size_t i) { return std::stoll(lines[i]); };
  std::mt19937 rng(3);
  std::vector<std::size_t> at = {65536, 65537, 131072, 196608, 262144, 4096, 8192};
  for (int k = 0; k < 300; ++k) at.push_back(1 + rng() % (lines.size() - 2));
  std::size_t swapped = 0;
  for (const std::size_t i : at) {
    // Swap line i with the next line at a later time, if that is within 40 µs.
    std::size_t j = i + 1;
    while (j < lines.size() && time_of(j) == time_of(i)) ++j;
    if (j >= lines.size() || time_of(j) - time_of(i) > 40) continue;
    std::swap(lines[i], lines[j]);
    ++swapped;
  }
  ASSERT_GT(swapped, 200u);
  test::TempDir dir;
  const std::string damaged = dir.file("events.txt");
  std::ostringstream text;
  for (const std::string& line : lines) text << line << '\n';
  test::write_bytes(damaged, text.str());

  const EventBuffer arrival = test::read_reference_events(damaged);
  const ReorderCounts expected = expected_counts(arrival);
  ASSERT_GT(expected.events, 0u);
  auto reader = open_event_reader(damaged);
  EXPECT_EQ(test::read_all(*reader), stable_sorted(arrival));
  EXPECT_EQ(reader->counts().events, expected.events);
  EXPECT_EQ(reader->counts().max_step_us, expected.max_step_us);
  EXPECT_LE(expected.max_step_us, 120);  // a few µs to tens, as a camera's packets give

  ReadOptions strict;
  strict.reorder_window_us = 0;
  test::expect_format_error([&] { test::read_all(*open_event_reader(damaged, strict)); }, "(expected non-decreasing timestamps)");
  ReadOptions narrow;
  narrow.reorder_window_us = expected.max_step_us - 1;
  test::expect_format_error([&] { test::read_all(*open_event_reader(damaged, narrow)); },
                            " us back, beyond the reorder window of " + std::to_string(expected.max_step_us - 1) + " us");
}

// EVT 2.0 words, as the format's documentation gives them: type in bits 31..28 (0 CD OFF, 1 CD
// ON, 8 time high), a CD event's low 6 time bits in 27..22, x in 21..11, y in 10..0.
struct Evt2Words {
  std::string header;
  std::vector<std::uint32_t> words;
};

Evt2Words split_evt2(const std::string& bytes) {
  std::size_t pos = 0;
  while (pos < bytes.size() && bytes[pos] == '%') pos = bytes.find('\n', pos) + 1;
  Evt2Words w{bytes.substr(0, pos), std::vector<std::uint32_t>((bytes.size() - pos) / 4)};
  std::memcpy(w.words.data(), bytes.data() + pos, w.words.size() * 4);
  return w;
}

EventBuffer decode_evt2(const std::vector<std::uint32_t>& words) {
  EventBuffer out;
  std::int64_t high = 0;
  for (const std::uint32_t w : words) {
    if (w >> 28 == 0x8) high = w & 0x0FFFFFFF;
    if (w >> 28 <= 1)
      out.push_back(make_event((high << 6) | ((w >> 22) & 0x3F), static_cast<std::uint16_t>((w >> 11) & 0x7FF),
                               static_cast<std::uint16_t>(w & 0x7FF), static_cast<std::uint8_t>(w >> 28)));
  }
  return out;
}

TEST(ReorderingStream, RealEvt2RecordingWithSwappedWordsReadsAsItsStableSort) {
  IMD_REQUIRE_DATA();
  Evt2Words file = split_evt2(test::read_bytes(test::data_file("prophesee_raw/expelliarmus_evt2_sample.raw")));
  ASSERT_EQ(decode_evt2(file.words).size(), 539481u);  // expelliarmus's count: the decoder above is right
  // Swap two neighbouring CD words of one time-high period with different low times: each keeps
  // its time, the later now read first. At the reader's 64 Ki-word blocks and at random.
  const auto is_cd = [&](std::size_t i) { return file.words[i] >> 28 <= 1; };
  const auto low = [&](std::size_t i) { return (file.words[i] >> 22) & 0x3F; };
  std::mt19937 rng(5);
  std::vector<std::size_t> at = {65535, 131071, 196607, 262143};
  for (int k = 0; k < 400; ++k) at.push_back(rng() % (file.words.size() - 1));
  std::size_t swapped = 0;
  for (const std::size_t i : at)
    for (std::size_t k = i; k + 1 < file.words.size() && k < i + 64; ++k)
      if (is_cd(k) && is_cd(k + 1) && low(k) < low(k + 1)) {
        std::swap(file.words[k], file.words[k + 1]);
        ++swapped;
        break;
      }
  ASSERT_GT(swapped, 300u);
  test::TempDir dir;
  const std::string damaged = dir.file("damaged.raw");
  std::string bytes = file.header;
  bytes.append(reinterpret_cast<const char*>(file.words.data()), file.words.size() * 4);
  test::write_bytes(damaged, bytes);

  const EventBuffer arrival = decode_evt2(file.words);
  const ReorderCounts expected = expected_counts(arrival);
  ASSERT_GT(expected.events, 0u);
  auto reader = open_event_reader(damaged);
  EXPECT_EQ(test::read_all(*reader, 1000), stable_sorted(arrival));
  EXPECT_EQ(reader->counts().events, expected.events);
  EXPECT_EQ(reader->counts().max_step_us, expected.max_step_us);
  ReadOptions strict;
  strict.reorder_window_us = 0;
  test::expect_format_error([&] { test::read_all(*open_event_reader(damaged, strict)); }, "(expected non-decreasing timestamps)");
}

}  // namespace
}  // namespace imd
