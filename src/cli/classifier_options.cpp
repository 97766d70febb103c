#include "cli/classifier_options.hpp"

#include "cli/given_option.hpp"
#include "cli/option_values.hpp"

namespace imd::cli {

ClassifierOptions ClassifierArgs::resolved(bool paper) const {
  ClassifierOptions o = options;
  if (paper) {
    const ClassifierOptions rule = ClassifierOptions::paper();
    if (!given(app, "--time-aligned")) o.time_aligned = rule.time_aligned;
    if (!given(app, "--fit-covariance")) o.fit_covariance = rule.fit_covariance;
  }
  o.validate();
  return o;
}

void add_classifier_options(CLI::App& sub, ClassifierArgs& a) {
  a.app = &sub;
  ClassifierOptions& o = a.options;
  sub.add_option("--threshold", o.threshold, "T: Mahalanobis distance above which a flow event is independent motion")
      ->check(number_within(0, 1e6));
  sub.add_flag("--time-aligned,!--no-time-aligned", o.time_aligned,
               "predict from the robot's velocity averaged over each flow event's fit span (default; paper: the latest sample)");
  sub.add_flag("--fit-covariance,!--no-fit-covariance", o.fit_covariance,
               "add each flow event's fit covariance to the predicted covariance (default; paper: off)");
  sub.add_option("--prediction-step", o.step_s, "span ends are rounded down to this grid to share predictions, s")
      ->check(number_within(1e-6, 1, "s"));
}

}  // namespace imd::cli
