#include "egomotion/egomotion_model.hpp"


#include <algorithm>
#include <filesystem>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <Eigen/Dense>

#include "egomotion/model_folder.hpp"
#include "io/binary_input.hpp"
#include "version.hpp"

namespace imd {


void TrainingOptions::validate() const {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("impossible training option: " + what);
  };
  require(folds >= 2 && folds <= 50, "cross-validation folds must be within 2..50");
  require(!c_grid.empty() && !gamma_grid.empty() && !nu_grid.empty(), "every hyper-parameter grid needs a value");
  for (const double c : c_grid) require(c > 0, "C must be positive");
  for (const double g : gamma_grid) require(g > 0, "gamma must be positive");
  for (const double n : nu_grid) require(n > 0 && n <= 1, "nu must be within (0, 1]");
  require(max_samples >= 10, "at least 10 samples must be kept");
  require(variance_floor > 0, "the variance floor must be positive");
}

std::array<double, 5> EgoMotionModel::targets_of(const FlowStatistics& s, double variance_floor) {
  const auto l = covariance_to_cholesky(s.s_vx, s.s_vxvy, s.s_vy, variance_floor);
  return {s.mu_vx, s.mu_vy, l[0], l[1], l[2]};
}

std::vector<double> EgoMotionModel::scale_input(const std::vector<double>& v) const {
  if (v.size() != input_min_.size())
    throw std::invalid_argument("ego-motion model: " + std::to_string(v.size()) + " velocity values, the model takes " +
                                std::to_string(input_min_.size()));
  std::vector<double> x(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    // svm-scale's rule: a constant feature is left out (zero).
    const double span = input_max_[i] - input_min_[i];
    x[i] = span > 0 ? -1 + 2 * (v[i] - input_min_[i]) / span : 0;
  }
  return x;
}

namespace {

struct Choice {
  SvrHyperParameters h;
  double cv_mse = INFINITY;  // scaled units
};

// k-fold cross-validation of one regressor over the grid; folds are i mod k.
Choice cross_validate(const std::vector<std::vector<double>>& x, const std::vector<double>& y, const TrainingOptions& o) {
  Choice best;
  for (const double c : o.c_grid)
    for (const double g : o.gamma_grid)
      for (const double nu : o.nu_grid) {
        const SvrHyperParameters h{c, g, nu};
        double se = 0;
        for (int f = 0; f < o.folds; ++f) {
          std::vector<std::vector<double>> tx;
          std::vector<double> ty;
          for (std::size_t i = 0; i < x.size(); ++i)
            if (static_cast<int>(i % static_cast<std::size_t>(o.folds)) != f) {
              tx.push_back(x[i]);
              ty.push_back(y[i]);
            }
          const SvrRegressor r = SvrRegressor::train(tx, ty, h);
          for (std::size_t i = static_cast<std::size_t>(f); i < x.size(); i += static_cast<std::size_t>(o.folds)) {
            const double e = r.predict(x[i]) - y[i];
            se += e * e;
          }
        }
        const double mse = se / static_cast<double>(x.size());
        if (mse < best.cv_mse) best = {h, mse};
      }
  return best;
}

}  // namespace

EgoMotionModel EgoMotionModel::train(const std::vector<TrainingSample>& all, const TrainingOptions& o) {
  o.validate();
  if (all.size() < static_cast<std::size_t>(2 * o.folds))
    throw std::invalid_argument("ego-motion model: " + std::to_string(all.size()) + " training samples, need at least " +
                                std::to_string(2 * o.folds) + " (was the scene moving, with enough informative clusters?)");
  const std::size_t dims = all.front().velocity.size();
  for (const auto& s : all)
    if (s.velocity.size() != dims) throw std::invalid_argument("ego-motion model: training samples of different velocity sizes");
  // Evenly thinned to bound the cost of cross-validation.
  std::vector<const TrainingSample*> used;
  const std::size_t step = (all.size() + o.max_samples - 1) / o.max_samples;
  for (std::size_t i = 0; i < all.size(); i += step) used.push_back(&all[i]);

  EgoMotionModel m;
  m.input_min_.assign(dims, INFINITY);
  m.input_max_.assign(dims, -INFINITY);
  for (const auto* s : used)
    for (std::size_t d = 0; d < dims; ++d) {
      m.input_min_[d] = std::min(m.input_min_[d], s->velocity[d]);
      m.input_max_[d] = std::max(m.input_max_[d], s->velocity[d]);
    }
  std::vector<std::vector<double>> x;
  std::vector<std::array<double, 5>> targets;
  for (const auto* s : used) {
    x.push_back(m.scale_input(s->velocity));
    targets.push_back(targets_of(s->statistics, o.variance_floor));
  }
  std::array<std::vector<double>, 5> y;
  for (int k = 0; k < 5; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    double mean = 0, var = 0;
    for (const auto& t : targets) mean += t[ku];
    mean /= static_cast<double>(targets.size());
    for (const auto& t : targets) var += (t[ku] - mean) * (t[ku] - mean);
    const double sd = std::sqrt(var / static_cast<double>(targets.size()));
    m.target_mean_[ku] = mean;
    m.target_scale_[ku] = sd > 1e-12 ? sd : 1.0;
    for (const auto& t : targets) y[ku].push_back((t[ku] - mean) / m.target_scale_[ku]);
  }
  // The five regressors are independent: cross-validate them on separate threads.
  std::array<Choice, 5> choices;
  std::vector<std::thread> workers;
  std::array<std::exception_ptr, 5> failures{};
  const unsigned threads = std::max(1u, std::min(5u, std::thread::hardware_concurrency()));
  for (unsigned w = 0; w < threads; ++w)
    workers.emplace_back([&, w] {
      for (unsigned k = w; k < 5; k += threads) try {
          choices[k] = cross_validate(x, y[k], o);
        } catch (...) {
          failures[k] = std::current_exception();
        }
    });
  for (auto& t : workers) t.join();
  for (const auto& f : failures)
    if (f) std::rethrow_exception(f);
  nlohmann::json report_targets = nlohmann::json::array();
  for (int k = 0; k < 5; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    m.regressors_.push_back(SvrRegressor::train(x, y[ku], choices[ku].h).as_saved());
    report_targets.push_back({{"name", kTargets[ku]},
                              {"mean", m.target_mean_[ku]},
                              {"scale", m.target_scale_[ku]},
                              {"c", choices[ku].h.c},
                              {"gamma", choices[ku].h.gamma},
                              {"nu", choices[ku].h.nu},
                              {"cv_rmse", std::sqrt(choices[ku].cv_mse) * m.target_scale_[ku]},
                              {"support_vectors", m.regressors_.back().support_vectors()}});
  }
  m.report_ = {{"format", "imd ego-motion model"},
               {"version", 1},
               {"kind", "svr"},
               {"program", std::string("imd ") + kImdVersion},
               {"input_dimensions", dims},
               {"variance_floor", o.variance_floor},
               {"folds", o.folds},
               {"grid", {{"c", o.c_grid}, {"gamma", o.gamma_grid}, {"nu", o.nu_grid}}},
               {"targets", report_targets},
               {"training", {{"samples", all.size()}, {"samples_used", used.size()},
                             {"first_us", all.front().t}, {"last_us", all.back().t}}}};
  return m;
}

EgoMotionModel EgoMotionModel::train_with_position(const std::vector<TrainingSample>& samples, SensorGeometry g,
                                                   const TrainingOptions& o) {
  if (!g.valid()) throw std::invalid_argument("ego-motion model: impossible sensor size " + g.to_string());
  const FlowField frame = FlowField::normalised_for(g.width, g.height);
  std::vector<TrainingSample> rows;
  for (const TrainingSample& s : samples)
    for (const ClusterObservation& c : s.clusters) {
      const auto [u, w] = frame.normalise(c.x, c.y);
      std::vector<double> inputs = c.velocity;
      inputs.push_back(u);
      inputs.push_back(w);
      FlowStatistics target = s.statistics;
      target.mu_vx = c.vx;
      target.mu_vy = c.vy;
      rows.push_back({s.t, std::move(inputs), target, {}});
    }
  EgoMotionModel m = train(rows, o);
  m.position_sensor_ = g;
  m.report_["kind"] = "svr-position";
  m.report_["position_inputs"] = {{"width", g.width}, {"height", g.height}};
  return m;
}

FlowField EgoMotionModel::field(const std::vector<double>& velocity) const {
  if (!position_inputs()) return FlowField::uniform(predict(velocity));
  // Least squares of the quadratic basis through the 3 x 3 grid: (BᵀB)⁻¹Bᵀ, computed once.
  static const Eigen::Matrix<double, 6, 9> fit = [] {
    Eigen::Matrix<double, 9, 6> b;
    for (int i = 0; i < 9; ++i) {
      const auto row = FlowField::basis(i % 3 - 1.0, i / 3 - 1.0);
      for (int k = 0; k < 6; ++k) b(i, k) = row[static_cast<std::size_t>(k)];
    }
    return Eigen::Matrix<double, 6, 9>((b.transpose() * b).ldlt().solve(b.transpose()));
  }();
  FlowField f = FlowField::normalised_for(position_sensor_.width, position_sensor_.height);
  std::vector<double> inputs = velocity;
  inputs.resize(velocity.size() + 2);
  for (std::size_t i = 0; i < 9; ++i) {
    inputs[velocity.size()] = static_cast<double>(i % 3) - 1.0;
    inputs[velocity.size() + 1] = static_cast<double>(i / 3) - 1.0;
    const FlowPrediction p = predict(inputs);
    for (std::size_t k = 0; k < 6; ++k) {
      f.mean_x[k] += fit(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) * p.mu_vx;
      f.mean_y[k] += fit(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) * p.mu_vy;
    }
    f.constant[0] += p.s_vx / 9;
    f.constant[1] += p.s_vxvy / 9;
    f.constant[2] += p.s_vy / 9;
  }
  return f;
}

FlowPrediction EgoMotionModel::predict(const std::vector<double>& velocity) const {
  const std::vector<double> x = scale_input(velocity);
  std::array<double, 5> t;
  for (int k = 0; k < 5; ++k) t[static_cast<std::size_t>(k)] = unscale_target(k, regressors_[static_cast<std::size_t>(k)].predict(x));
  const auto s = cholesky_to_covariance({t[2], t[3], t[4]});
  return {t[0], t[1], s[0], s[1], s[2]};
}

namespace {

// The model's files besides model.json: the five regressors and svm-scale's range file.
std::vector<std::string> model_files() {
  std::vector<std::string> names;
  for (const char* target : EgoMotionModel::kTargets) names.push_back(std::string(target) + ".svm");
  names.push_back("inputs.range");
  return names;
}

// svm-scale's range file of `dims` inputs, all of it: "x", "-1 1", then "d min max" per input,
// each line ending in a newline, finite bounds with min <= max. Throws FormatError naming the line.
void read_range_file(const std::string& path, std::size_t dims, std::vector<double>& min, std::vector<double>& max) {
  if (std::filesystem::exists(path)) require_regular_file(path);  // a FIFO would block the open
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError::in_file(path, "missing");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream lines(text);
  std::string line;
  std::uint64_t n = 0;
  const auto next = [&] {
    if (!std::getline(lines, line)) return false;
    ++n;
    if (lines.eof()) throw FormatError::at_line(path, n, "cut short (no end of line)");
    return true;
  };
  if (!next() || line != "x") throw FormatError::at_line(path, 1, "expected svm-scale's \"x\"");
  if (!next() || line != "-1 1") throw FormatError::at_line(path, 2, "expected svm-scale's range \"-1 1\"");
  min.assign(dims, 0);
  max.assign(dims, 0);
  for (std::size_t d = 0; d < dims; ++d) {
    const std::string expected = "expected \"" + std::to_string(d + 1) + " min max\" (model.json: " + std::to_string(dims) + " inputs)";
    if (!next()) throw FormatError::at_line(path, n + 1, expected + ", found the end of the file");
    std::istringstream fields(line);
    std::size_t index = 0;
    std::string rest;
    if (!(fields >> index >> min[d] >> max[d]) || index != d + 1 || (fields >> rest)) throw FormatError::at_line(path, n, expected);
    if (!std::isfinite(min[d]) || !std::isfinite(max[d]) || min[d] > max[d])
      throw FormatError::at_line(path, n, "bounds must be finite with min <= max");
  }
  if (next()) throw FormatError::at_line(path, n, "more lines than model.json's " + std::to_string(dims) + " inputs");
}

}  // namespace

void EgoMotionModel::save(const std::string& folder) const {
  write_model_folder(folder, [&](const std::string& temporary) {
    for (int k = 0; k < 5; ++k)
      regressors_[static_cast<std::size_t>(k)].save(temporary + "/" + kTargets[static_cast<std::size_t>(k)] + ".svm");
    std::ofstream range(temporary + "/inputs.range");
    range.precision(17);
    range << "x\n-1 1\n";
    for (std::size_t d = 0; d < input_min_.size(); ++d) range << d + 1 << ' ' << input_min_[d] << ' ' << input_max_[d] << '\n';
    range.close();
    if (!range) throw std::runtime_error(folder + ": cannot write the model's files");
    nlohmann::json with_files = report_;
    with_files["files"] = model_file_records(temporary, model_files());
    std::ofstream json(temporary + "/model.json");
    json << with_files.dump(2) << '\n';
    json.close();
    if (!json) throw std::runtime_error(folder + ": cannot write the model's files");
  });
}

EgoMotionModel EgoMotionModel::load(const std::string& folder) {
  EgoMotionModel m;
  m.report_ = read_model_json(folder);
  const JsonFields r(m.report_, folder + "/model.json");
  const std::string kind = r.string("kind");
  if (kind != "svr" && kind != "svr-position") throw r.error("kind", "a model of kind " + kind + ", not svr or svr-position");
  verify_model_files(folder, m.report_, model_files(), true);
  // Inputs: up to 63 velocity values (a motion log's most) and two position inputs.
  const std::size_t dims = r.count("input_dimensions", 65);
  if (dims == 0) throw r.error("input_dimensions", "0: a model takes at least one input");
  const std::vector<JsonFields> targets = r.objects("targets");
  if (targets.size() != 5) throw r.error("targets", std::to_string(targets.size()) + " targets, expected five");
  std::array<int, 5> support_vectors{};
  std::array<double, 5> gamma{};
  for (std::size_t k = 0; k < 5; ++k) {
    const JsonFields& t = targets[k];
    if (t.string("name") != kTargets[k]) throw t.error("name", std::string("should be ") + kTargets[k]);
    m.target_mean_[k] = t.number("mean");
    m.target_scale_[k] = t.number("scale");
    if (!(m.target_scale_[k] > 0)) throw t.error("scale", "must be positive");
    gamma[k] = t.number("gamma");
    if (!(gamma[k] > 0)) throw t.error("gamma", "must be positive");
    support_vectors[k] = static_cast<int>(t.count("support_vectors", 100'000'000));
  }
  read_range_file(folder + "/inputs.range", dims, m.input_min_, m.input_max_);
  for (std::size_t k = 0; k < 5; ++k)
    m.regressors_.push_back(SvrRegressor::load(folder + "/" + kTargets[k] + ".svm", static_cast<int>(dims), support_vectors[k], gamma[k]));
  if (kind == "svr-position") {
    const JsonFields p = r.object("position_inputs");
    m.position_sensor_ = {static_cast<std::uint32_t>(p.count("width", UINT32_MAX)), static_cast<std::uint32_t>(p.count("height", UINT32_MAX))};
    if (!m.position_sensor_.valid() || dims < 3)
      throw r.error("position_inputs", "needs a sensor size and the velocity before two position inputs");
  }
  return m;
}

}  // namespace imd
