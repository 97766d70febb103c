// Every option of every subcommand, as the binary's own --help lists them, against the values a
// user or a script gets wrong: '' for each option that takes a value, and for each number or
// duration also -1, 0, nan, inf, 1e-300, 1e300 (whole numbers: 99999999999999999999 too).
// None may kill imd by a signal or run away; '' and the values no range holds (nan, inf, 1e300,
// the 20-digit count; a duration's -1 and 1e-300, which are no durations) must be refused as a
// usage error naming the option; any other value refused as one must name it too, and one
// accepted must run (on a 0.2 s recording) or fail with one clean line (the data's, e.g. no
// training samples with --outlier 1e-300).

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imd {
namespace {

namespace fs = std::filesystem;

// A subcommand's line that succeeds on the prepared inputs ({D}), writing under {O}.
struct BaseLine {
  const char* subcommand;
  const char* positionals;
  std::vector<std::pair<std::string, std::string>> options;
};

const std::vector<BaseLine> kBaseLines = {
    {"info", "{D}/rec/events.imdev", {}},
    {"convert", "{D}/rec/events.imdev {O}.imdev", {}},
    {"simulate", "", {{"--preset", "train"}, {"--duration", "0.05"}, {"--out", "{O}"}}},
    {"render", "{D}/rec", {{"--out", "{O}"}, {"--max-frames", "2"}}},
    {"corners", "{D}/rec/events.imdev", {{"--out", "{O}.imdev"}, {"--backend", "cpu"}, {"--threads", "1"}}},
    {"corner-quality", "{D}/rec", {{"--threads", "1"}}},
    {"track", "{D}/rec", {{"--out", "{O}.imdflow"}, {"--threads", "1"}}},
    {"train", "{D}/rec", {{"--out", "{O}"}, {"--threads", "1"}}},
    {"run", "{D}/rec", {{"--model", "{D}/model"}, {"--out", "{O}"}, {"--backend", "cpu"}, {"--threads", "1"}}},
    {"eval", "{D}/run/labelled.imdlab", {{"--truth", "{D}/rec"}, {"--out", "{O}"}}},
    {"align", "{D}/align", {{"--out", "{O}"}}},
};

// An option as --help shows it: its long name and the type before any check's description.
struct ListedOption {
  std::string name, type;
};

std::vector<ListedOption> listed_options(const std::string& subcommand) {
  const auto help = test::run_command(test::imd_binary() + " " + subcommand + " --help");
  if (help.exit_code != 0) throw std::runtime_error(subcommand + " --help failed: " + help.output);
  static const std::regex line(R"(^  (-[^ ]+) +((TEXT|FLOAT|INT|UINT|BOOLEAN|DURATION)(:[^ ]*)?)?)");
  std::vector<ListedOption> options;
  std::istringstream in(help.output);
  bool in_options = false;
  for (std::string text; std::getline(in, text);) {
    if (text == "Options:") in_options = true;
    std::smatch m;
    if (!in_options || !std::regex_search(text, m, line) || !m[3].matched) continue;  // a flag, or not an option line
    std::string name = m[1];
    name = name.substr(name.rfind(',') == std::string::npos ? 0 : name.rfind(',') + 1);
    options.push_back({name, m[2]});
  }
  return options;
}

struct Probe {
  std::string subcommand, option, value, command;
  bool must_refuse = false;
  test::CommandResult result{};
};

std::string quoted(const std::string& value) { return "'" + value + "'"; }

class PreparedInputs {
 public:
  PreparedInputs() {
    const std::string d = dir_.path().string(), imd = test::imd_binary();
    for (const std::string& line : {" simulate --quiet --preset train --duration 0.2 --seed 5 --out " + d + "/rec",
                                   " simulate --quiet --preset train --duration 1 --seed 5 --out " + d + "/align",
                                   " train --quiet --threads 1 " + d + "/rec --out " + d + "/model",
                                   " run --quiet --backend cpu --threads 1 " + d + "/rec --model " + d + "/model --out " + d + "/run"}) {
      const auto r = test::run_command(imd + line);
      if (r.exit_code != 0) throw std::runtime_error(line + " failed: " + r.output);
    }
    fs::create_directories(d + "/out");
  }
  std::string expand(std::string text, std::size_t index) const {
    text = std::regex_replace(text, std::regex("\\{D\\}"), dir_.path().string());
    return std::regex_replace(text, std::regex("\\{O\\}"), dir_.path().string() + "/out/" + std::to_string(index));
  }
  fs::path out(std::size_t index) const { return dir_.path() / "out" / std::to_string(index); }

 private:
  test::TempDir dir_;
};

std::string command_line(const BaseLine& base, const std::string& option, const std::string& value) {
  std::string line = test::imd_binary() + " " + base.subcommand + " " + base.positionals;
  for (const auto& [name, given] : base.options)
    if (name != option) line += " " + name + " " + given;
  // timeout: an accepted value may cost a few seconds at most; past that it ran away.
  return "timeout -s KILL 30 " + line + " " + option + "=" + quoted(value);
}

TEST(OptionValues, EveryOptionOfEverySubcommandRefusesBadValuesByName) {
  const PreparedInputs inputs;
  std::vector<Probe> probes;
  std::size_t numeric_options = 0;
  for (const BaseLine& base : kBaseLines) {
    const auto options = listed_options(base.subcommand);
    ASSERT_FALSE(options.empty()) << base.subcommand;
    const auto probe = [&](const ListedOption& o, const std::string& value, bool must_refuse) {
      Probe p{base.subcommand, o.name, value, "", must_refuse};
      p.command = inputs.expand(command_line(base, o.name, value), probes.size());
      probes.push_back(p);
    };
    for (const ListedOption& o : options) {
      const std::string type = o.type.substr(0, o.type.find(':'));
      probe(o, "", true);
      const bool integer = type == "INT" || type == "UINT";
      const bool duration = type == "DURATION";
      // A time offset is a signed duration: -1 is -1 us.
      const bool offset = o.type.find(":OFFSET") != std::string::npos;
      if (!(integer || type == "FLOAT" || duration || offset)) continue;
      ++numeric_options;
      for (const char* v : {"nan", "inf", "1e300"}) probe(o, v, true);
      probe(o, "-1", duration);
      probe(o, "0", false);
      probe(o, "1e-300", duration || offset || integer);
      if (integer) probe(o, "99999999999999999999", true);
    }
  }
  EXPECT_GT(numeric_options, 150u) << "fewer numeric options than imd has: is --help parsed?";
  // Three at a time on two cores: the runs are small, process start-up and waiting dominate.
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i = next++; i < probes.size(); i = next++) {
      probes[i].result = test::run_command(probes[i].command);
      fs::remove_all(inputs.out(i));
      fs::remove(inputs.out(i).string() + ".imdev");
      fs::remove(inputs.out(i).string() + ".imdflow");
    }
  };
  std::thread first(work), second(work);
  work();
  first.join();
  second.join();
  std::size_t accepted = 0;
  for (const Probe& p : probes) {
    SCOPED_TRACE(p.command);
    const auto& r = p.result;
    ASSERT_GE(r.exit_code, 0) << "killed by a signal: " << r.output;
    ASSERT_LT(r.exit_code, 128) << "killed by a signal or ran past 30 s: " << r.output;
    const bool names_option = r.output.find(p.option) != std::string::npos;
    if (p.must_refuse) {
      EXPECT_EQ(r.exit_code, 2) << p.option << "=" << quoted(p.value) << " was not refused as a usage error: " << r.output;
      EXPECT_TRUE(names_option) << p.option << "=" << quoted(p.value) << ": the refusal does not name the option: " << r.output;
    } else if (r.exit_code == 2) {
      EXPECT_TRUE(names_option) << p.option << "=" << quoted(p.value) << ": refused without naming the option: " << r.output;
    } else if (r.exit_code == 0) {
      ++accepted;
    }
    if (r.exit_code != 0) {
      EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "not one line: " << r.output;
      EXPECT_EQ(r.output.rfind(r.exit_code == 2 ? "imd: usage error: " : "imd: error: ", 0), 0u) << r.output;
    }
  }
  EXPECT_GT(accepted, 50u) << "hardly any value accepted: do the base lines run?";
}

}  // namespace
}  // namespace imd
