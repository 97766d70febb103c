// imd info FILE: what a recording holds, in one streaming pass; for a ROS bag, its topics first.

#include <cstdio>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "cli/read_options.hpp"
#include "io/bag/bag_event_stream.hpp"
#include "io/bag/bag_reader.hpp"

namespace imd::cli {

namespace {

struct InfoArgs {
  std::string file;
  ReadArgs read;
  bool json = false;
  bool quiet = false;
};

const char* encoding_name(MessageEncoding e) { return e == MessageEncoding::cdr ? "cdr" : "ros1"; }

bool is_event_type(const std::string& type) {
  for (const char* t : kEventMessageTypes)
    if (type == t) return true;
  return false;
}

// A bag's topics; whether its events can be read without naming a topic (exactly one events
// topic) or a topic was named.
struct BagContents {
  nlohmann::json topics = nlohmann::json::array();
  std::string text;  // the topics as `imd info` prints them
  std::size_t event_topics = 0;
  bool events_readable = false;
};

BagContents bag_contents(const std::string& path, const std::string& events_topic) {
  const std::unique_ptr<BagReader> bag = open_bag(path);
  BagContents c;
  c.text = "file:      " + path + "\nbag:       " + bag->format_name() + "\ntopics:\n";
  for (const BagTopic& t : bag->topics()) {
    c.topics.push_back({{"name", t.name}, {"type", t.type}, {"encoding", encoding_name(t.encoding)}, {"messages", t.message_count}});
    char line[256];
    std::snprintf(line, sizeof line, "  %-32s %-36s %-5s %llu messages\n", t.name.c_str(), t.type.c_str(), encoding_name(t.encoding),
                  static_cast<unsigned long long>(t.message_count));
    c.text += line;
    c.event_topics += is_event_type(t.type);
  }
  c.events_readable = !events_topic.empty() || c.event_topics == 1;
  return c;
}

void run_info(const InfoArgs& a) {
  std::optional<BagContents> bag;
  if (detect_bag_format(a.file) && (a.read.from.empty() || a.read.from == "bag")) {
    bag = bag_contents(a.file, a.read.events_topic);
    if (!bag->events_readable) {
      if (!a.json) std::fputs(bag->text.c_str(), stdout);
      if (a.json) std::printf("%s\n", nlohmann::json({{"file", a.file}, {"topics", bag->topics}}).dump(2).c_str());
      else if (bag->event_topics == 0) std::printf("(no topic of events)\n");
      else std::printf("(%zu topics of events: --events-topic NAME summarises one)\n", bag->event_topics);
      return;
    }
  }
  auto stream = open_event_reader(a.file, a.read.to_options());  // refuses a topic that is not there before anything is printed
  if (bag && !a.json) std::fputs(bag->text.c_str(), stdout);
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
  const ReorderCounts& reordered = stream->counts();
  if (a.json) {
    nlohmann::json j = {{"file", a.file},         {"format", info.format}, {"width", info.geometry.width},
                        {"height", info.geometry.height}, {"events", count}, {"t_first_us", first},
                        {"t_last_us", last},       {"duration_s", duration_s}, {"mean_rate_mev_per_s", rate}};
    j["reorder_window_us"] = stream->window_us();
    j["reordered_events"] = reordered.events;
    j["max_reorder_us"] = reordered.max_step_us;
    if (bag) j["topics"] = bag->topics;
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  if (!bag) std::printf("file:      %s\n", a.file.c_str());
  std::printf("format:    %s\nsensor:    %s\nevents:    %llu\n", info.format.c_str(), info.geometry.to_string().c_str(),
              static_cast<unsigned long long>(count));
  if (count > 0)
    std::printf("first t:   %lld us\nlast t:    %lld us\nduration:  %.6f s\nmean rate: %.3f M ev/s\n",
                static_cast<long long>(first), static_cast<long long>(last), duration_s, rate);
  if (reordered.events > 0)
    std::printf("reordered: %llu events put back in time order (up to %lld us back; window %lld us)\n",
                static_cast<unsigned long long>(reordered.events), static_cast<long long>(reordered.max_step_us),
                static_cast<long long>(stream->window_us()));
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* sub = app.add_subcommand("info", "format, sensor size, event count, first and last time, duration, mean rate");
  sub->add_option("FILE", args->file, "event file (any supported format) or ROS bag (a ROS 2 bag may be its folder)")->required()->check(CLI::ExistingPath);
  add_read_options(*sub, args->read);
  sub->add_flag("--json", args->json, "print JSON instead of text");
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_info(*args); });
}

}  // namespace imd::cli
