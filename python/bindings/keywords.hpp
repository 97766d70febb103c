#pragma once
// Keyword arguments as the stages' parameter structs. Every keyword is the command line's
// option without its dashes (`--corner-threshold` is corner_threshold=), and `preset="paper"`
// starts from the paper's rule exactly as `--preset paper` does, keywords given winning over it.

#include <string>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "classify/mahalanobis_classifier.hpp"
#include "corners/harris_parameters.hpp"
#include "pipeline/model_training.hpp"
#include "tracking/tracker_parameters.hpp"

namespace imd::python {

namespace py = pybind11;

// Runs the checks of the command line's option of that name (src/cli/option_values.hpp) on the
// value, or on each item of a list; throws ValueError naming the keyword ("distance=1e-300:
// must be a number within [0.5, 1000] px, got 1e-300"). A keyword no option has passes.
void check_keyword(const char* name, const py::handle& value);

class Keywords {
 public:
  explicit Keywords(const py::kwargs& kwargs) : left_(kwargs) {}
  // Sets `target` from the keyword if it was given (and takes it off the list); returns whether.
  template <typename T>
  bool take(const char* name, T& target) {
    if (!left_.contains(name)) return false;
    try {
      target = left_[name].cast<T>();
    } catch (const py::cast_error&) {
      check_keyword(name, left_[name]);  // a whole number too large for its type: out of range
      throw py::type_error(std::string(name) + "=" + py::repr(left_[name]).cast<std::string>() + ": wrong type");
    }
    check_keyword(name, left_[name]);
    PyDict_DelItemString(left_.ptr(), name);
    return true;
  }
  // Throws TypeError naming the first keyword no stage took.
  void finish(const std::string& where) const;

 private:
  py::dict left_;
};

// "imd" or "paper"; throws std::invalid_argument otherwise.
bool is_paper_preset(const std::string& preset);

HarrisParameters harris_from(Keywords& k, bool paper);
TrackerParameters tracker_from(Keywords& k, bool paper);
ClassifierOptions classifier_from(Keywords& k, bool paper);
// What `imd train` makes of the same options (the model kind is `kind`, --model on the command line).
ModelTrainingOptions training_from(Keywords& k, bool paper, const std::string& kind);

}  // namespace imd::python
