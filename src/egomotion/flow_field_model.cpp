#include "egomotion/flow_field_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "egomotion/model_folder.hpp"
#include "version.hpp"

namespace imd {

namespace {

constexpr std::size_t kBasis = 6;

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The covariance parts made positive (semi-)definite: variances at least `floor` (constant) or
// 0 (speed part), correlations within ±0.95.
std::array<double, 3> positive(std::array<double, 3> s, double floor) {
  s[0] = std::max(s[0], floor);
  s[2] = std::max(s[2], floor);
  const double bound = 0.95 * std::sqrt(s[0] * s[2]);
  s[1] = std::clamp(s[1], -bound, bound);
  return s;
}

}  // namespace

FlowFieldModel FlowFieldModel::train(const std::vector<TrainingSample>& samples, SensorGeometry geometry, const FlowFieldOptions& o) {
  if (!geometry.valid()) throw std::invalid_argument("flow-field model: impossible sensor size " + geometry.to_string());
  FlowFieldModel m;
  m.geometry_ = geometry;
  std::vector<const ClusterObservation*> rows;
  for (const auto& s : samples)
    for (const auto& c : s.clusters) rows.push_back(&c);
  if (rows.empty()) throw std::invalid_argument("flow-field model: no cluster observations (was the scene moving, with informative clusters?)");
  const std::size_t dims = rows.front()->velocity.size();
  const std::size_t features = kBasis * (dims + 1);
  if (rows.size() < 4 * features)
    throw std::invalid_argument("flow-field model: " + std::to_string(rows.size()) + " cluster observations, need at least " +
                                std::to_string(4 * features));
  m.input_scale_.assign(dims, 0);
  for (const auto* r : rows) {
    if (r->velocity.size() != dims) throw std::invalid_argument("flow-field model: observations of different velocity sizes");
    for (std::size_t j = 0; j < dims; ++j) m.input_scale_[j] = std::max(m.input_scale_[j], std::abs(r->velocity[j]));
  }
  for (double& s : m.input_scale_) s = s > 0 ? s : 1;
  const FlowField frame = FlowField::normalised_for(geometry.width, geometry.height);
  Eigen::MatrixXd phi(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(features));
  Eigen::VectorXd yx(static_cast<Eigen::Index>(rows.size())), yy(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ClusterObservation& r = *rows[i];
    const auto [u, w] = frame.normalise(r.x, r.y);
    const auto b = FlowField::basis(u, w);
    const auto row = static_cast<Eigen::Index>(i);
    for (std::size_t j = 0; j <= dims; ++j) {
      const double v = j < dims ? r.velocity[j] / m.input_scale_[j] : 1.0;
      for (std::size_t k = 0; k < kBasis; ++k) phi(row, static_cast<Eigen::Index>(j * kBasis + k)) = v * b[k];
    }
    yx(row) = r.vx;
    yy(row) = r.vy;
  }
  // Huber-weighted least squares, reweighted from the residuals' robust scale each round.
  Eigen::VectorXd w = Eigen::VectorXd::Ones(phi.rows()), bx, by;
  Eigen::VectorXd residual(phi.rows());
  for (int round = 0; round <= o.reweighting_rounds; ++round) {
    const Eigen::MatrixXd a = phi.transpose() * w.asDiagonal() * phi;
    const double ridge = 1e-9 * a.trace() / static_cast<double>(features);
    const Eigen::LDLT<Eigen::MatrixXd> solver(a + ridge * Eigen::MatrixXd::Identity(a.rows(), a.cols()));
    bx = solver.solve(phi.transpose() * w.asDiagonal() * yx);
    by = solver.solve(phi.transpose() * w.asDiagonal() * yy);
    const Eigen::VectorXd rx = yx - phi * bx, ry = yy - phi * by;
    residual = (rx.array().square() + ry.array().square()).sqrt();
    const double scale = std::max(1.4826 * median_of(std::vector<double>(residual.data(), residual.data() + residual.size())), 1e-6);
    for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = residual(i) <= o.huber_k * scale ? 1.0 : o.huber_k * scale / residual(i);
  }
  m.coef_x_.assign(bx.data(), bx.data() + bx.size());
  m.coef_y_.assign(by.data(), by.data() + by.size());
  // The residual covariance against the predicted speed squared, with the same weights.
  const Eigen::VectorXd px = phi * bx, py = phi * by;
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  Eigen::Matrix<double, 2, 3> rhs = Eigen::Matrix<double, 2, 3>::Zero();
  double sum_w = 0, se_x = 0, se_y = 0;
  for (Eigen::Index i = 0; i < phi.rows(); ++i) {
    const double rx = yx(i) - px(i), ry = yy(i) - py(i), s2 = px(i) * px(i) + py(i) * py(i);
    const Eigen::Vector2d f(1.0, s2);
    normal += w(i) * f * f.transpose();
    rhs += w(i) * f * Eigen::RowVector3d(rx * rx, rx * ry, ry * ry);
    sum_w += w(i);
    se_x += w(i) * rx * rx;
    se_y += w(i) * ry * ry;
  }
  const Eigen::Matrix<double, 2, 3> cov = normal.ldlt().solve(rhs);
  m.constant_ = positive({cov(0, 0), cov(0, 1), cov(0, 2)}, o.variance_floor);
  m.per_speed2_ = positive({cov(1, 0), cov(1, 1), cov(1, 2)}, 0.0);
  m.build_report(rows.size(), samples.size(), std::sqrt(se_x / sum_w), std::sqrt(se_y / sum_w));
  return m;
}

FlowField FlowFieldModel::field(const std::vector<double>& velocity) const {
  if (velocity.size() != input_scale_.size())
    throw std::invalid_argument("flow-field model: " + std::to_string(velocity.size()) + " velocity values, the model takes " +
                                std::to_string(input_scale_.size()));
  FlowField f = FlowField::normalised_for(geometry_.width, geometry_.height);
  if (coef_x_.empty()) return f;
  const std::size_t dims = input_scale_.size();
  for (std::size_t j = 0; j <= dims; ++j) {
    const double v = j < dims ? velocity[j] / input_scale_[j] : 1.0;
    for (std::size_t k = 0; k < kBasis; ++k) {
      f.mean_x[k] += coef_x_[j * kBasis + k] * v;
      f.mean_y[k] += coef_y_[j * kBasis + k] * v;
    }
  }
  f.constant = constant_;
  f.per_speed2 = per_speed2_;
  return f;
}

void FlowFieldModel::build_report(std::size_t rows, std::size_t samples, double rmse_x, double rmse_y) {
  report_ = {{"format", "imd ego-motion model"},
             {"version", 1},
             {"kind", "flow-field"},
             {"program", std::string("imd ") + kImdVersion},
             {"input_dimensions", input_scale_.size()},
             {"sensor", {{"width", geometry_.width}, {"height", geometry_.height}}},
             {"basis", "1, u, w, u^2, u*w, w^2 with u = (x - width/2) / (width/2), w = (y - height/2) / (height/2)"},
             {"input_scale", input_scale_},
             {"mean_x", coef_x_},
             {"mean_y", coef_y_},
             {"covariance_constant", constant_},
             {"covariance_per_speed2", per_speed2_},
             {"training", {{"samples", samples}, {"cluster_observations", rows}, {"weighted_rmse_vx", rmse_x}, {"weighted_rmse_vy", rmse_y}}}};
}

void FlowFieldModel::save(const std::string& folder) const {
  write_model_folder(folder, [&](const std::string& temporary) {
    nlohmann::json with_files = report_;
    with_files["files"] = model_file_records(temporary, {});  // model.json is its only file
    std::ofstream json(temporary + "/model.json");
    json << with_files.dump(2) << '\n';
    json.close();
    if (!json) throw std::runtime_error(folder + ": cannot write model.json");
  });
}

FlowFieldModel FlowFieldModel::load(const std::string& folder) {
  FlowFieldModel m;
  m.report_ = read_model_json(folder);
  const JsonFields r(m.report_, folder + "/model.json");
  if (r.string("kind") != "flow-field") throw r.error("kind", "not a flow-field model");
  // Its one file is model.json, every field of which is checked here: a hand-written one
  // without "files" is accepted.
  verify_model_files(folder, m.report_, {}, false);
  const std::size_t dims = r.count("input_dimensions", 63);
  const JsonFields sensor = r.object("sensor");
  m.geometry_ = {static_cast<std::uint32_t>(sensor.count("width", UINT32_MAX)), static_cast<std::uint32_t>(sensor.count("height", UINT32_MAX))};
  if (!m.geometry_.valid()) throw r.error("sensor", "impossible sensor size " + m.geometry_.to_string());
  m.input_scale_ = r.numbers("input_scale");
  m.coef_x_ = r.numbers("mean_x");
  m.coef_y_ = r.numbers("mean_y");
  const auto three = [&](const char* name) {
    const std::vector<double> v = r.numbers(name);
    if (v.size() != 3) throw r.error(name, std::to_string(v.size()) + " numbers, expected 3 (xx, xy, yy)");
    return std::array<double, 3>{v[0], v[1], v[2]};
  };
  m.constant_ = three("covariance_constant");
  m.per_speed2_ = three("covariance_per_speed2");
  if (m.input_scale_.size() != dims) throw r.error("input_scale", "should have input_dimensions (" + std::to_string(dims) + ") values");
  for (const double s : m.input_scale_)
    if (!(s > 0)) throw r.error("input_scale", "input scales must be positive");
  if (m.coef_x_.size() != kBasis * (dims + 1)) throw r.error("mean_x", "should have 6 x (input_dimensions + 1) values");
  if (m.coef_y_.size() != kBasis * (dims + 1)) throw r.error("mean_y", "should have 6 x (input_dimensions + 1) values");
  if (positive(m.constant_, 1e-12) != m.constant_) throw r.error("covariance_constant", "must be positive definite");
  if (positive(m.per_speed2_, 0.0) != m.per_speed2_) throw r.error("covariance_per_speed2", "must be positive semi-definite");
  return m;
}

}  // namespace imd
