#include "cli/harris_options.hpp"

namespace imd::cli {

HarrisParameters HarrisArgs::resolved() const {
  HarrisParameters p = parameters;
  if (preset == "paper") {
    const HarrisParameters paper = HarrisParameters::paper();
    p.radius = paper.radius;
    p.window_events = paper.window_events;
  }
  p.validate();
  return p;
}

void add_harris_options(CLI::App& sub, HarrisArgs& a) {
  sub.add_option("--preset", a.preset, "paper: l = 5, q = 2l")->check(CLI::IsMember({"paper"}));
  sub.add_option("--radius", a.parameters.radius, "l: window (2l+1)^2")->check(CLI::Range(1, 15));
  sub.add_option("--window-events", a.parameters.window_events, "q: newest pixels of the window forming the patch");
  sub.add_option("--sobel", a.parameters.sobel_size, "Sobel size n: 3 or 5");
  sub.add_option("--sigma", a.parameters.sigma, "Gaussian weights' sigma")->check(CLI::PositiveNumber);
  sub.add_option("--k", a.parameters.k, "Harris k")->check(CLI::Range(0.0, 1.0));
  sub.add_option("--corner-threshold", a.parameters.threshold, "Harris score above which an event is a corner (normalised units)");
  sub.add_flag("--split-polarity", a.parameters.split_polarity, "one surface per polarity");
}

}  // namespace imd::cli
