#include "egomotion/svr_regressor.hpp"

#include <libsvm/svm.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace imd {

namespace {

void quiet(const char*) {}

// A row as libsvm nodes: index 1..d, then the −1 terminator.
std::vector<svm_node> nodes(const std::vector<double>& x) {
  std::vector<svm_node> n(x.size() + 1);
  for (std::size_t i = 0; i < x.size(); ++i) n[i] = {static_cast<int>(i) + 1, x[i]};
  n[x.size()] = {-1, 0};
  return n;
}

svm_parameter parameters(const SvrHyperParameters& h) {
  svm_parameter p{};
  p.svm_type = NU_SVR;
  p.kernel_type = RBF;
  p.gamma = h.gamma;
  p.C = h.c;
  p.nu = h.nu;
  p.cache_size = 100;
  p.eps = 1e-3;
  p.shrinking = 1;
  p.probability = 0;
  return p;
}

}  // namespace

void SvrRegressor::Free::operator()(svm_model* m) const { svm_free_and_destroy_model(&m); }

SvrRegressor SvrRegressor::train(const std::vector<std::vector<double>>& inputs, const std::vector<double>& targets,
                                 const SvrHyperParameters& h) {
  if (inputs.empty() || inputs.size() != targets.size()) throw std::invalid_argument("SVR: no training samples, or inputs and targets differ in number");
  svm_set_print_string_function(quiet);
  auto rows = std::make_shared<std::vector<std::vector<svm_node>>>();
  for (const auto& x : inputs) rows->push_back(nodes(x));
  std::vector<svm_node*> pointers;
  for (auto& r : *rows) pointers.push_back(r.data());
  std::vector<double> y = targets;
  svm_problem problem{};
  problem.l = static_cast<int>(inputs.size());
  problem.x = pointers.data();
  problem.y = y.data();
  const svm_parameter param = parameters(h);
  if (const char* error = svm_check_parameter(&problem, &param)) throw std::invalid_argument(std::string("SVR: ") + error);
  SvrRegressor r(svm_train(&problem, &param), static_cast<int>(inputs.front().size()));
  r.rows_ = std::move(rows);
  return r;
}

SvrRegressor SvrRegressor::load(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": missing");
  svm_model* m = svm_load_model(path.c_str());
  if (!m) throw std::runtime_error(path + ": not a libsvm model file");
  SvrRegressor r(m, 0);
  if (svm_get_svm_type(m) != NU_SVR || m->param.kernel_type != RBF)
    throw std::runtime_error(path + ": a libsvm model, but not a nu-SVR with an RBF kernel");
  // The input dimension: the largest feature index of any support vector.
  for (int i = 0; i < m->l; ++i)
    for (const svm_node* n = m->SV[i]; n->index != -1; ++n) r.dimensions_ = std::max(r.dimensions_, n->index);
  return r;
}

SvrRegressor SvrRegressor::as_saved() const {
  char name[] = "/tmp/imd-svr-XXXXXX";
  const int fd = mkstemp(name);
  if (fd < 0) throw std::runtime_error("SVR: cannot make a temporary file");
  close(fd);
  svm_model* m = svm_save_model(name, model_.get()) == 0 ? svm_load_model(name) : nullptr;
  std::filesystem::remove(name);
  if (!m) throw std::runtime_error("SVR: libsvm could not write and read back its model");
  return SvrRegressor(m, dimensions_);
}

double SvrRegressor::predict(const std::vector<double>& input) const {
  const std::vector<svm_node> x = nodes(input);
  return svm_predict(model_.get(), x.data());
}

void SvrRegressor::save(const std::string& path) const {
  const std::string temporary = path + ".partial";
  if (svm_save_model(temporary.c_str(), model_.get()) != 0) {
    std::filesystem::remove(temporary);
    throw std::runtime_error(path + ": cannot write the libsvm model");
  }
  std::filesystem::rename(temporary, path);
}

int SvrRegressor::support_vectors() const { return model_->l; }

}  // namespace imd
