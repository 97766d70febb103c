#include "cli/harris_options.hpp"
#include "cli/option_values.hpp"

#include "cli/given_option.hpp"

namespace imd::cli {

HarrisParameters HarrisArgs::resolved() const {
  HarrisParameters p = parameters;
  if (paper()) {
    const HarrisParameters paper = HarrisParameters::paper();
    if (!given(app, "--radius")) p.radius = paper.radius;
    if (!given(app, "--window-events")) p.window_events = paper.window_events;
  }
  p.validate();
  return p;
}

void add_harris_options(CLI::App& sub, HarrisArgs& a) {
  a.app = &sub;
  sub.add_option("--preset", a.preset,
                 "paper: the paper's method and parameters in every stage (corners l = 5, q = 2l; tracking, training and "
                 "classification as Algorithms 1-2); imd (default): imd's defaults")
      ->check(CLI::IsMember({"paper", "imd"}));
  sub.add_option("--radius", a.parameters.radius, "l: window (2l+1)^2")->check(integer_within(1, 15));
  sub.add_option("--window-events", a.parameters.window_events, "q: newest pixels of the window forming the patch")
      ->check(integer_within(1, 31 * 31));
  sub.add_option("--sobel", a.parameters.sobel_size, "Sobel size n: 3 or 5")->check(integer_among({3, 5}));
  sub.add_option("--sigma", a.parameters.sigma, "Gaussian weights' sigma")->check(number_within(0.05, 100, "px"));
  sub.add_option("--k", a.parameters.k, "Harris k")->check(number_within(0, 1));
  sub.add_option("--corner-threshold", a.parameters.threshold, "Harris score above which an event is a corner (normalised units)")
      ->check(number_within(-1e4, 1e4));
  sub.add_flag("--split-polarity", a.parameters.split_polarity, "one surface per polarity");
}

}  // namespace imd::cli
