#pragma once
// Per-event scores of binary labels against the truth, over every event of a recording (not
// only the corner events a precision-recall curve scores): each event is a true positive
// (labelled independent and truly the object's), a false positive, a false negative or a true
// negative, and
//
//   precision = TP / (TP + FP)     recall = TP / (TP + FN)
//   F1 = 2 TP / (2 TP + FP + FN)   IoU = TP / (TP + FP + FN)
//
// each 0 where its denominator is 0.

#include <cstdint>

namespace imd {

struct EventScores {
  std::uint64_t events = 0;          // scored
  std::uint64_t positives = 0;       // truly independent (TP + FN)
  std::uint64_t labelled = 0;        // labelled independent (TP + FP)
  std::uint64_t true_positives = 0;  // both

  void add(bool truth, bool label) {
    ++events;
    positives += truth;
    labelled += label;
    true_positives += truth && label;
  }
  std::uint64_t false_positives() const { return labelled - true_positives; }
  std::uint64_t false_negatives() const { return positives - true_positives; }
  double precision() const { return ratio(true_positives, labelled); }
  double recall() const { return ratio(true_positives, positives); }
  double f1() const { return ratio(2 * true_positives, positives + labelled); }
  double iou() const { return ratio(true_positives, positives + labelled - true_positives); }

 private:
  static double ratio(std::uint64_t a, std::uint64_t b) { return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b); }
};

}  // namespace imd
