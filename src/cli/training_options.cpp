#include "cli/training_options.hpp"

#include "cli/option_values.hpp"

namespace imd::cli {

void add_training_options(CLI::App& sub, TrainingOptions& training, TrainingRunOptions& run) {
  sub.add_option("--cv", training.folds, "cross-validation folds")->check(integer_within(2, 50));
  // One argument each, comma-separated, so that they never swallow the recordings after them.
  sub.add_option("--c-grid", training.c_grid, "values of C to try, e.g. 0.1,1,10,100")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(number_within(1e-4, 1e4));
  sub.add_option("--gamma-grid", training.gamma_grid, "values of gamma to try (inputs scaled to [-1, 1])")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(number_within(1e-6, 1e3));
  sub.add_option("--nu-grid", training.nu_grid, "values of nu to try")->delimiter(',')->allow_extra_args(false)->check(number_within(1e-4, 1));
  // The regressors' training time grows with the square of the samples.
  sub.add_option("--max-samples", training.max_samples, "training samples kept (evenly thinned beyond)")->check(integer_within(10, 100000));
  sub.add_option("--min-clusters", run.min_clusters, "n: informative clusters a sample needs")->check(integer_within(1, 100000));
  sub.add_option("--recent", run.recent_s, "a sample takes the clusters updated within this many seconds (0: every active cluster, paper)")
      ->check(number_within(0, 3600, "s"));
}

}  // namespace imd::cli
