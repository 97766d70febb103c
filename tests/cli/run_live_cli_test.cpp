// imd run --live: a short recording replayed in real time and much faster, its run.json's live
// part agreeing with packets.csv and with the events (each labelled), and the live options
// refused without --live.

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/event_array_format.hpp"
#include "events/ground_truth.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

TEST(RunLiveCli, ReplaysInRealTimeAndFasterCountingEveryShedEvent) {
  test::TempDir dir;
  const std::string train = dir.file("train"), rec = dir.file("test"), model = dir.file("model");
  for (const std::string& c : {" simulate --quiet --preset train --duration 1 --out " + train,
                               " simulate --quiet --preset test-hand-130 --duration 0.5 --out " + rec, " train --quiet " + train + " --out " + model}) {
    const auto r = test::run_command(test::imd_binary() + c);
    ASSERT_EQ(r.exit_code, 0) << c << "\n" << r.output;
  }
  for (const char* speed : {"1", "200"}) {
    const std::string out = dir.file(std::string("live") + speed);
    const auto r = test::run_command(test::imd_binary() + " run --json --backend cpu --live --speed " + speed + " " + rec + " --model " + model + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    const auto& live = j["live"];
    EXPECT_EQ(live["speed"].get<double>(), std::stod(speed));
    // packets.csv: a row per packet, its events and shed events adding up to the totals.
    std::ifstream csv(out + "/packets.csv");
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line, "first_t_us,last_t_us,events,shed_level,shed_events,waited_ms,latency_ms");
    std::uint64_t packets = 0, events = 0, shed = 0;
    while (std::getline(csv, line)) {
      std::stringstream row(line);
      std::string cell[7];
      for (std::string& c : cell) std::getline(row, c, ',');
      ++packets;
      events += std::stoull(cell[2]);
      shed += std::stoull(cell[4]);
    }
    EXPECT_EQ(packets, live["packets"].get<std::uint64_t>());
    EXPECT_EQ(events, j["events"].get<std::uint64_t>());
    EXPECT_EQ(shed, live["shed_events"].get<std::uint64_t>());
    // Every event labelled, shed or not.
    EXPECT_EQ(EventArrayReader<EventLabel>(out + "/event_labels.imdarr").count(), j["events"].get<std::uint64_t>());
    if (std::string(speed) == "1") {
      // Real time on a 0.5 s recording of about 0.5 M ev/s: far below capacity, labels on time
      // but for stalls of the machine.
      EXPECT_LT(live["latency_s"]["p50"].get<double>(), live["latency_budget_s"].get<double>());
      EXPECT_LT(live["shed_share"].get<double>(), 0.5);
    }
  }
  const auto refused = test::run_command(test::imd_binary() + " run --speed 2 " + rec + " --model " + model + " --out " + dir.file("x"));
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.output.find("--live"), std::string::npos) << refused.output;
  const auto oracle = test::run_command(test::imd_binary() + " run --live --oracle flow " + rec + " --model " + model + " --out " + dir.file("y"));
  EXPECT_NE(oracle.exit_code, 0);
  EXPECT_NE(oracle.output.find("--oracle"), std::string::npos) << oracle.output;
}

}  // namespace
}  // namespace imd
