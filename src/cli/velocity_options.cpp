#include "cli/velocity_options.hpp"

#include "cli/option_values.hpp"

namespace imd::cli {

void add_velocity_options(CLI::App& sub, std::string& source, AdaptiveWindowParameters& estimator) {
  sub.add_option("--velocity", source, "velocity source: auto (encoders if present), encoders or gyro")
      ->check(CLI::IsMember({"auto", "encoders", "gyro"}));
  sub.add_option("--window", estimator.max_window, "velocity estimator's longest window, samples")
      ->check(integer_within(2, 1000));
  sub.add_option("--noise-bound", estimator.noise_bound, "velocity estimator's noise bound, degrees")
      ->check(number_within(0, 1000, "degrees"));
  sub.add_option("--velocity-fit", estimator.order, "velocity estimator's fit per window: 1 a line, 2 a parabola")
      ->check(integer_among({1, 2}));
}

}  // namespace imd::cli
