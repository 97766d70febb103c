#pragma once
// One nu-SVR regressor with an RBF kernel, through libsvm (svm_type NU_SVR, kernel RBF), on
// inputs already scaled. Owns its libsvm model; saves and loads libsvm's own model files, so
// that libsvm's tools read them too.

#include <memory>
#include <string>
#include <vector>

struct svm_model;
struct svm_node;

namespace imd {

struct SvrHyperParameters {
  double c = 1;      // C
  double gamma = 1;  // RBF width: exp(−gamma·|x − x'|²)
  double nu = 0.5;
};

class SvrRegressor {
 public:
  // Trains on rows of `inputs` (all of one length) and their `targets`.
  static SvrRegressor train(const std::vector<std::vector<double>>& inputs, const std::vector<double>& targets,
                            const SvrHyperParameters& h);
  // Reads libsvm's model file after checking all of it with imd's own parser, so that libsvm
  // (whose loader prints its own errors and accepts NaNs) only ever sees a well-formed file: a
  // nu-SVR with an RBF kernel of this `gamma` (to 1e-12 relative), `support_vectors` vectors,
  // every number finite, feature indices increasing within 1..`inputs`, each line whole.
  // Throws FormatError naming the file and the line.
  static SvrRegressor load(const std::string& path, int inputs, int support_vectors, double gamma);

  // The same model as libsvm's model file holds it (support vectors rounded as libsvm writes
  // them), so that predictions from memory and from the saved file agree exactly. libsvm's
  // model I/O switches the process's locale: call it from one thread at a time.
  SvrRegressor as_saved() const;

  double predict(const std::vector<double>& input) const;
  // Writes libsvm's model file (to a temporary name first, then renamed).
  void save(const std::string& path) const;
  int support_vectors() const;
  int input_dimensions() const { return dimensions_; }

 private:
  struct Free {
    void operator()(svm_model* m) const;
  };
  explicit SvrRegressor(svm_model* model, int dimensions) : model_(model), dimensions_(dimensions) {}
  // A trained model points into its training rows (libsvm's rule), so they live as long; a
  // loaded one owns its vectors.
  std::shared_ptr<const std::vector<std::vector<svm_node>>> rows_;
  std::unique_ptr<svm_model, Free> model_;
  int dimensions_ = 0;
};

}  // namespace imd
