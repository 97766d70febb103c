#include "eval/precision_recall.hpp"

#include <algorithm>
#include <cmath>

namespace imd {

void PrecisionRecall::add(double distance, bool truth) {
  if (!std::isfinite(distance)) return;  // no prediction yet: neither labelled nor counted
  samples_.push_back({distance, truth});
}

PrCurve PrecisionRecall::curve(std::size_t max_points) const {
  PrCurve c;
  std::vector<std::pair<double, bool>> s = samples_;
  std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  c.events = s.size();
  for (const auto& x : s) c.positives += x.second;
  const std::size_t stride = std::max<std::size_t>(1, s.size() / std::max<std::size_t>(1, max_points));
  std::uint64_t tp = 0, labelled = 0;
  double last_recall = 0;
  c.points.push_back({s.empty() ? 0 : s.front().first, 1.0, 0.0, 0, 0});
  for (std::size_t i = 0; i < s.size();) {
    // All events of one distance change label together.
    const double d = s[i].first;
    while (i < s.size() && s[i].first == d) {
      tp += s[i].second;
      ++labelled;
      ++i;
    }
    const double precision = static_cast<double>(tp) / static_cast<double>(labelled);
    const double recall = c.positives ? static_cast<double>(tp) / static_cast<double>(c.positives) : 0;
    c.average_precision += precision * (recall - last_recall);
    c.steps.push_back({precision, recall});
    last_recall = recall;
    // T just below d labels these; the next lower distance (or −∞) bounds it.
    const double threshold = i < s.size() ? (d + s[i].first) / 2 : d - 1;
    if (i == s.size() || i / stride != (i - 1) / stride) c.points.push_back({threshold, precision, recall, labelled, tp});
  }
  return c;
}

double PrCurve::precision_at_recall(double recall) const {
  double best = 0;
  for (const auto& [p, r] : steps)
    if (r >= recall) best = std::max(best, p);
  return best;
}

}  // namespace imd
