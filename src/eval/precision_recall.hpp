#pragma once
// Event-by-event precision and recall of independent-motion labels as the threshold T sweeps
// (paper, Section IV): an event is labelled independent when its distance exceeds T, and it
// truly is when the ground truth says so.

#include <cstdint>
#include <vector>

namespace imd {

// One point of a precision–recall curve.
struct PrPoint {
  double threshold = 0;  // T: events with distance > T are labelled independent
  double precision = 0;  // of the events labelled independent, the share that truly are
  double recall = 0;     // of the truly independent events, the share labelled so
  std::uint64_t labelled = 0;        // events labelled independent at T
  std::uint64_t true_positives = 0;  // of those, truly independent
};

// Precision against recall as T sweeps over every distance.
struct PrCurve {
  std::vector<PrPoint> points;  // for plots: from the highest T (nothing labelled) down to the lowest
  std::vector<std::pair<double, double>> steps;  // every distinct T's (precision, recall), in the same order
  std::uint64_t positives = 0;   // events truly independent
  std::uint64_t events = 0;      // events with a finite distance
  double average_precision = 0;  // the area under the curve, as the sum of precision x recall steps
  // The best precision at any T whose recall is at least `recall` (0 when none reaches it).
  double precision_at_recall(double recall) const;
};

// Collects (distance, truth) pairs and makes their precision–recall curve.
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
