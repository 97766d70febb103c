#pragma once
// A small benchmark harness for shared, noisy machines: candidates and their baseline run
// interleaved, round after round, so a slow spell hits all of them alike; each reports the
// median over rounds and its ratio to the baseline's median of the same run.
// (Google Benchmark runs each benchmark to completion before the next, which makes ratios
// between them hostage to whatever the machine did in between.)

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace imd::bench {

struct Candidate {
  std::string name;
  std::function<std::uint64_t()> run;  // returns the number of items (events) it processed
  std::string group;                   // candidates of one group share the group's baseline
  bool baseline = false;
  std::function<void()> prepare = {};  // if set, run untimed just before each timed run
};

struct Result {
  std::string name, group;
  std::uint64_t items = 0;
  double median_s = 0;
  double mitems_per_s = 0;
  double ratio_to_baseline = 0;
  std::vector<double> seconds;
};

inline std::vector<Result> run_interleaved(const std::vector<Candidate>& candidates, int rounds) {
  std::vector<Result> results(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    results[i].name = candidates[i].name;
    results[i].group = candidates[i].group;
    results[i].items = candidates[i].run();  // warm-up: page cache, allocations
  }
  for (int r = 0; r < rounds; ++r)
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (candidates[i].prepare) candidates[i].prepare();
      const auto start = std::chrono::steady_clock::now();
      const std::uint64_t n = candidates[i].run();
      results[i].seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      results[i].items = n;
    }
  for (auto& res : results) {
    std::vector<double> s = res.seconds;
    std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(s.size() / 2), s.end());
    res.median_s = s[s.size() / 2];
    res.mitems_per_s = static_cast<double>(res.items) / res.median_s / 1e6;
  }
  for (std::size_t i = 0; i < candidates.size(); ++i)
    for (std::size_t b = 0; b < candidates.size(); ++b)
      if (candidates[b].baseline && candidates[b].group == candidates[i].group)
        results[i].ratio_to_baseline = results[i].mitems_per_s / results[b].mitems_per_s;
  return results;
}

inline void print_results(const std::vector<Result>& results, const char* unit) {
  std::printf("%-64s %12s %12s %10s\n", "candidate", "items", unit, "vs base");
  for (const auto& r : results)
    std::printf("%-64s %12llu %12.2f %9.2fx\n", r.name.c_str(), static_cast<unsigned long long>(r.items), r.mitems_per_s,
                r.ratio_to_baseline);
}

inline nlohmann::json to_json(const std::vector<Result>& results) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : results)
    list.push_back({{"name", r.name}, {"group", r.group}, {"items", r.items}, {"median_s", r.median_s},
                    {"mitems_per_s", r.mitems_per_s}, {"ratio_to_baseline", r.ratio_to_baseline}, {"seconds", r.seconds}});
  return list;
}

}  // namespace imd::bench
