#include "egomotion/svr_regressor.hpp"

#include <libsvm/svm.h>
#include <unistd.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "io/format_error.hpp"

namespace imd {

namespace {

void quiet(const char*) {}

// A number of a libsvm model file, parsed as libsvm writes it; finite.
bool parse_finite(std::string_view text, double& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

// Splits at single spaces, as libsvm writes its lines; an empty field (two spaces) is kept, so
// that it is refused.
std::vector<std::string_view> fields_of(std::string_view line) {
  std::vector<std::string_view> out;
  while (!line.empty()) {
    const std::size_t space = line.find(' ');
    out.push_back(line.substr(0, space));
    if (space == std::string_view::npos) break;
    line.remove_prefix(space + 1);
  }
  return out;
}

// The whole of a libsvm nu-SVR model file as svm_save_model writes it: header lines svm_type,
// kernel_type, gamma, nr_class, total_sv, rho, then "SV" and one line per support vector
// ("coef index:value ... "). Throws FormatError naming the line.
void check_model_file(const std::string& path, int inputs, int support_vectors, double gamma) {
  constexpr std::uintmax_t kMaxBytes = std::uintmax_t{1} << 30;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw FormatError::in_file(path, "missing");
  if (size == 0) throw FormatError::in_file(path, "empty file (0 bytes): expected a libsvm model");
  if (size > kMaxBytes) throw FormatError::in_file(path, std::to_string(size) + " bytes: more than a model file of 1 GiB");
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(size))) throw FormatError::in_file(path, "cannot be read");
  std::string_view rest(text);
  std::uint64_t line_number = 0;
  std::string_view line;
  const auto next = [&] {
    if (rest.empty()) return false;
    const std::size_t end = rest.find('\n');
    ++line_number;
    if (end == std::string_view::npos) throw FormatError::at_line(path, line_number, "cut short (no end of line)");
    line = rest.substr(0, end);
    rest.remove_prefix(end + 1);
    return true;
  };
  const auto fail = [&](const std::string& what) { return FormatError::at_line(path, line_number, what); };
  const auto ends = [&](const std::string& what) { return FormatError::at_line(path, line_number + 1, "the file ends " + what); };
  // The header: each key once, in libsvm's order.
  const std::array<std::string_view, 6> keys = {"svm_type", "kernel_type", "gamma", "nr_class", "total_sv", "rho"};
  for (const std::string_view key : keys) {
    if (!next()) throw ends("before its header's \"" + std::string(key) + "\" line");
    const std::size_t space = line.find(' ');
    const std::string_view name = line.substr(0, space), value = space == std::string_view::npos ? "" : line.substr(space + 1);
    if (name != key) throw fail("expected \"" + std::string(key) + " ...\" of a libsvm nu-SVR model, found \"" + std::string(line.substr(0, 40)) + "\"");
    double number = 0;
    if (key == "svm_type" && value != "nu_svr") throw fail("svm_type " + std::string(value) + ", expected nu_svr");
    if (key == "kernel_type" && value != "rbf") throw fail("kernel_type " + std::string(value) + ", expected rbf");
    if (key == "gamma" && (!parse_finite(value, number) || std::abs(number - gamma) > 1e-12 * std::abs(gamma)))
      throw fail("gamma " + std::string(value) + ", model.json says " + std::to_string(gamma));
    if (key == "nr_class" && value != "2") throw fail("nr_class " + std::string(value) + ", expected 2 (a regression model)");
    if (key == "total_sv" && value != std::to_string(support_vectors))
      throw fail("total_sv " + std::string(value) + ", model.json says " + std::to_string(support_vectors) + " support vectors");
    if (key == "rho" && !parse_finite(value, number)) throw fail("rho \"" + std::string(value) + "\" is not a finite number");
  }
  if (!next()) throw ends("before \"SV\"");
  if (line != "SV") throw fail("expected \"SV\" after the header");
  for (int i = 0; i < support_vectors; ++i) {
    if (!next()) throw ends("after " + std::to_string(i) + " of its " + std::to_string(support_vectors) + " support vectors");
    std::vector<std::string_view> f = fields_of(line);
    if (!f.empty() && f.back().empty()) f.pop_back();  // libsvm ends each line with a space
    double value = 0;
    if (f.empty() || !parse_finite(f[0], value))
      throw fail("coefficient \"" + std::string(f.empty() ? "" : f[0]) + "\" is not a finite number");
    int last = 0;
    for (std::size_t k = 1; k < f.size(); ++k) {
      const std::size_t colon = f[k].find(':');
      int index = 0;
      const std::string_view index_text = f[k].substr(0, colon);
      const auto [end, error] = std::from_chars(index_text.data(), index_text.data() + index_text.size(), index);
      if (colon == std::string_view::npos || error != std::errc() || end != index_text.data() + index_text.size())
        throw fail("\"" + std::string(f[k]) + "\" is not index:value");
      if (index <= last || index > inputs)
        throw fail("feature index " + std::to_string(index) + " after " + std::to_string(last) + ": expected increasing indices within 1.." +
                   std::to_string(inputs) + " (the model's inputs)");
      if (!parse_finite(f[k].substr(colon + 1), value)) throw fail("feature value \"" + std::string(f[k].substr(colon + 1)) + "\" is not a finite number");
      last = index;
    }
  }
  if (next()) throw fail("more than the " + std::to_string(support_vectors) + " support vectors of total_sv");
}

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

SvrRegressor SvrRegressor::load(const std::string& path, int inputs, int support_vectors, double gamma) {
  check_model_file(path, inputs, support_vectors, gamma);
  svm_set_print_string_function(quiet);
  svm_model* m = svm_load_model(path.c_str());
  if (!m) throw FormatError::in_file(path, "libsvm cannot read it");
  SvrRegressor r(m, inputs);
  // What libsvm made of it, against what the file was checked to hold.
  bool finite = std::isfinite(m->rho[0]);
  for (int i = 0; i < m->l; ++i) finite = finite && std::isfinite(m->sv_coef[0][i]);
  if (svm_get_svm_type(m) != NU_SVR || m->param.kernel_type != RBF || m->l != support_vectors || m->nr_class != 2 || !finite)
    throw FormatError::in_file(path, "libsvm read it as another model than the file holds");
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
