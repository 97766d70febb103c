// imd info FILE: what a recording holds, in one streaming pass.

#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "cli/read_options.hpp"

namespace imd::cli {

namespace {

struct InfoArgs {
  std::string file;
  ReadArgs read;
  bool json = false;
  bool quiet = false;
};

void run_info(const InfoArgs& a) {
  auto stream = open_event_reader(a.file, a.read.to_options());
  Progress progress("info", a.quiet || a.json);
  EventBuffer block(1 << 16);
  std::uint64_t count = 0;
  std::int64_t first = 0, last = 0;
  while (const std::size_t n = stream->read(block)) {
    if (count == 0) first = block[0].t;
    last = block[n - 1].t;
    count += n;
    progress.update(count, stream->fraction_done());
  }
  progress.finish();
  const StreamInfo& info = stream->info();
  const double duration_s = count > 0 ? static_cast<double>(last - first) / 1e6 : 0.0;
  const double rate = duration_s > 0 ? static_cast<double>(count) / duration_s / 1e6 : 0.0;
  if (a.json) {
    nlohmann::json j = {{"file", a.file},         {"format", info.format}, {"width", info.geometry.width},
                        {"height", info.geometry.height}, {"events", count}, {"t_first_us", first},
                        {"t_last_us", last},       {"duration_s", duration_s}, {"mean_rate_mev_per_s", rate}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("file:      %s\nformat:    %s\nsensor:    %s\nevents:    %llu\n", a.file.c_str(), info.format.c_str(),
              info.geometry.to_string().c_str(), static_cast<unsigned long long>(count));
  if (count > 0)
    std::printf("first t:   %lld us\nlast t:    %lld us\nduration:  %.6f s\nmean rate: %.3f M ev/s\n",
                static_cast<long long>(first), static_cast<long long>(last), duration_s, rate);
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* sub = app.add_subcommand("info", "format, sensor size, event count, first and last time, duration, mean rate");
  sub->add_option("FILE", args->file, "event file (any supported format)")->required()->check(CLI::ExistingFile);
  add_read_options(*sub, args->read);
  sub->add_flag("--json", args->json, "print JSON instead of text");
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_info(*args); });
}

}  // namespace imd::cli
