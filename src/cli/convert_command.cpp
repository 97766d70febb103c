// imd convert IN OUT: rewrite events in another format, optionally cut to a time range.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/option_values.hpp"
#include "cli/progress.hpp"
#include "cli/read_options.hpp"

namespace imd::cli {

namespace {

struct ConvertArgs {
  std::string in, out, to, start, end;
  bool absolute = false;
  ReadArgs read;
  bool json = false;
  bool quiet = false;
};

void run_convert(const ConvertArgs& a) {
  auto stream = open_event_reader(a.in, a.read.to_options());
  const std::optional<EventFormat> to = a.to.empty() ? std::nullopt : std::optional(parse_format_name(a.to));
  const std::int64_t start = a.start.empty() ? INT64_MIN : parse_duration_us(a.start);
  const std::int64_t end = a.end.empty() ? INT64_MAX : parse_duration_us(a.end);
  if (end <= start) throw std::invalid_argument("--end must be after --start");
  auto writer = open_event_writer(a.out, stream->info().geometry, to);
  Progress progress("convert", a.quiet || a.json);
  Stopwatch clock;
  EventBuffer block(1 << 16);
  std::uint64_t read = 0, written = 0;
  std::int64_t origin = 0;
  bool past_end = false;
  while (!past_end) {
    const std::size_t n = stream->read(block);
    if (n == 0) break;
    if (read == 0 && !a.absolute) origin = block[0].t;
    read += n;
    const auto first_at_or_after = [&](std::int64_t bound) {
      const auto it = std::partition_point(block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n),
                                           [&](const Event& e) { return e.t - origin < bound; });
      return static_cast<std::size_t>(it - block.begin());
    };
    const std::size_t lo = first_at_or_after(start), hi = first_at_or_after(end);
    past_end = hi < n;
    if (hi > lo) writer->write(EventSpan(block.data() + lo, hi - lo));
    written += hi > lo ? hi - lo : 0;
    progress.update(read, stream->fraction_done());
  }
  writer->commit();
  progress.finish();
  if (a.json) {
    const nlohmann::json j = {{"in", a.in}, {"out", a.out}, {"events_read", read}, {"events_written", written},
                              {"seconds", clock.seconds()}};
    std::printf("%s\n", j.dump(2).c_str());
  } else if (!a.quiet) {
    std::fprintf(stderr, "imd convert: wrote %llu events to %s\n", static_cast<unsigned long long>(written), a.out.c_str());
  }
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* sub = app.add_subcommand("convert", "rewrite an event file in another format, optionally cut to [start, end)");
  sub->add_option("IN", args->in, "input event file or ROS bag")->required()->check(CLI::ExistingPath);
  sub->add_option("OUT", args->out, "output file; written under a temporary name and renamed when complete")->required();
  add_read_options(*sub, args->read);
  sub->add_option("--to", args->to, "output format: native, text, evt2 or evt3 (default from OUT's extension: .txt text, .raw evt2, else native; "
                  "evt3 is written as .raw too, its header naming the encoding)");
  constexpr std::int64_t kLatest = 9200000000000000000;  // int64 us
  add_duration_option(*sub, "--start", args->start, "keep events from this time (1.5s, 250ms, 1000us; bare numbers are us), relative to the first event", 0, kLatest);
  add_duration_option(*sub, "--end", args->end, "keep events before this time, relative to the first event", 0, kLatest);
  sub->add_flag("--absolute", args->absolute, "--start and --end are absolute timestamps, not relative to the first event");
  sub->add_flag("--json", args->json, "print a JSON summary");
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_convert(*args); });
}

}  // namespace imd::cli
