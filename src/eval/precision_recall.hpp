#pragma once
// Event-by-event precision and recall of independent-motion labels as the threshold T sweeps
// (paper, Section IV): an event is labelled independent when its distance exceeds T, and it
// truly is when the ground truth says so.

#include <cstdint>
#include <vector>

namespace imd {

struct PrPoint {
  double threshold = 0;  // T: events with distance > T are labelled independent
  double precision = 0, recall = 0;
  std::uint64_t labelled = 0, true_positives = 0;
};

struct PrCurve {
  std::vector<PrPoint> points;  // for plots: from the highest T (nothing labelled) down to the lowest
  std::vector<std::pair<double, double>> steps;  // every distinct T's (precision, recall), in the same order
  std::uint64_t positives = 0, events = 0;
  double average_precision = 0;  // the area under the curve, as the sum of precision x recall steps
  // The best precision at any T whose recall is at least `recall` (0 when none reaches it).
  double precision_at_recall(double recall) const;
};

class PrecisionRecall {
 public:
  // Events without a finite distance (no velocity sample yet) are left out.
  void add(double distance, bool independent_truth);
  // Plot points at most `max_points`, evenly spread over the events; steps and area exact.
  PrCurve curve(std::size_t max_points = 400) const;

 private:
  std::vector<std::pair<double, bool>> samples_;
};

}  // namespace imd
