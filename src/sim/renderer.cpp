#include "sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace imd::sim {

namespace {
constexpr double kNear = 0.05;  // m: nothing closer is drawn
const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();
}

// A quad in camera coordinates, set up so that for the ray d = (x, y, 1) through a sample,
// depth λ = n·o / n·d and quad coordinates s = λ (d·us) − o·us, t = λ (d·vt) − o·vt.
struct Renderer::QuadInCamera {
  Eigen::Vector3d n, us, vt;
  double n_o, o_us, o_vt;
  int x0, x1, y0, y1;  // sample bounding box, inclusive-exclusive
  std::int32_t index;
  bool disc;
};

Renderer::Renderer(const Scene& scene, const PinholeCamera& camera, int supersampling, int threads)
    : scene_(scene), camera_(camera), ss_(std::max(1, supersampling)), threads_(std::max(1, threads)),
      sample_width_(camera.width * ss_), sample_height_(camera.height * ss_) {
  const std::size_t samples = static_cast<std::size_t>(sample_width_) * sample_height_;
  depth_.resize(samples);
  quad_.resize(samples);
  s_.resize(samples);
  t_.resize(samples);
}

void Renderer::render(const CameraPose& pose, const ObjectPoses& bodies, RenderedFrame& out) {
  std::vector<QuadInCamera> quads;
  quads.reserve(scene_.quads.size());
  for (std::size_t i = 0; i < scene_.quads.size(); ++i) {
    const Quad& q = scene_.quads[i];
    const bool moves = q.body != kBackground;
    if (moves && !bodies.at(q.body - 1u)) continue;  // out of the world
    const Eigen::Isometry3d& object = moves ? *bodies[q.body - 1u] : kIdentity;
    const Eigen::Vector3d origin_world = moves ? Eigen::Vector3d(object * q.origin) : q.origin;
    const Eigen::Vector3d a = pose.rotation.transpose() * (moves ? Eigen::Vector3d(object.linear() * q.axis_u) : q.axis_u);
    const Eigen::Vector3d b = pose.rotation.transpose() * (moves ? Eigen::Vector3d(object.linear() * q.axis_v) : q.axis_v);
    const Eigen::Vector3d o = pose.to_camera(origin_world);
    QuadInCamera c;
    c.n = a.cross(b);
    if (std::abs(c.n.dot(o)) < 1e-12) continue;  // seen edge-on
    c.us = b.cross(c.n) / a.dot(b.cross(c.n));
    c.vt = c.n.cross(a) / b.dot(c.n.cross(a));
    c.n_o = c.n.dot(o);
    c.o_us = o.dot(c.us);
    c.o_vt = o.dot(c.vt);
    c.index = static_cast<std::int32_t>(i);
    c.disc = q.disc;
    // Screen bounds from the corners; a quad reaching behind the camera gets the whole screen.
    double u0 = 1e18, u1 = -1e18, v0 = 1e18, v1 = -1e18;
    bool behind = false, all_behind = true;
    for (const Eigen::Vector3d& corner : {o, Eigen::Vector3d(o + a), Eigen::Vector3d(o + b), Eigen::Vector3d(o + a + b)}) {
      if (corner.z() <= kNear) {
        behind = true;
        continue;
      }
      all_behind = false;
      const auto p = camera_.project(corner);
      u0 = std::min(u0, p->x()), u1 = std::max(u1, p->x());
      v0 = std::min(v0, p->y()), v1 = std::max(v1, p->y());
    }
    if (all_behind) continue;
    if (behind) {
      c.x0 = 0, c.x1 = sample_width_, c.y0 = 0, c.y1 = sample_height_;
    } else {
      c.x0 = std::clamp(static_cast<int>(std::floor(u0 * ss_)) - 1, 0, sample_width_);
      c.x1 = std::clamp(static_cast<int>(std::ceil(u1 * ss_)) + 1, 0, sample_width_);
      c.y0 = std::clamp(static_cast<int>(std::floor(v0 * ss_)) - 1, 0, sample_height_);
      c.y1 = std::clamp(static_cast<int>(std::ceil(v1 * ss_)) + 1, 0, sample_height_);
    }
    if (c.x0 < c.x1 && c.y0 < c.y1) quads.push_back(c);
  }

  const int w = camera_.width, h = camera_.height;
  out.width = w;
  out.height = h;
  const std::size_t pixels = static_cast<std::size_t>(w) * h;
  out.log_intensity.resize(pixels);
  out.sees_object.resize(pixels);
  out.centre_quad.resize(pixels);
  out.centre_s.resize(pixels);
  out.centre_t.resize(pixels);
  // Each thread draws and shades its own band of pixel rows.
  const auto band = [&](int k) {
    const int y0 = h * k / threads_, y1 = h * (k + 1) / threads_;
    rasterize_rows(quads, y0 * ss_, y1 * ss_);
    shade_rows(out, y0, y1);
  };
  if (threads_ == 1) {
    band(0);
  } else {
    std::vector<std::thread> workers;
    for (int k = 0; k < threads_; ++k) workers.emplace_back(band, k);
    for (auto& worker : workers) worker.join();
  }
}

void Renderer::shade_rows(RenderedFrame& out, int row_begin, int row_end) const {
  // The average of the samples' intensities per pixel, then its log.
  const int w = camera_.width;
  const int centre = ss_ / 2;
  const float inverse = 1.0f / static_cast<float>(ss_ * ss_);
  for (int y = row_begin; y < row_end; ++y)
    for (int x = 0; x < w; ++x) {
      float sum = 0;
      BodyId object_seen = kBackground;
      float object_depth = std::numeric_limits<float>::infinity();
      for (int sy = 0; sy < ss_; ++sy)
        for (int sx = 0; sx < ss_; ++sx) {
          const std::size_t k = static_cast<std::size_t>(y * ss_ + sy) * sample_width_ + (x * ss_ + sx);
          const std::int32_t q = quad_[k];
          if (q < 0) continue;
          const Quad& quad = scene_.quads[static_cast<std::size_t>(q)];
          sum += scene_.textures[static_cast<std::size_t>(quad.texture)].sample(s_[k], t_[k]);
          if (quad.body != kBackground && depth_[k] < object_depth) object_seen = scene_.object_of(quad.body), object_depth = depth_[k];
        }
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      out.log_intensity[p] = std::log(sum * inverse + scene_.ambient);
      out.sees_object[p] = object_seen;
      const std::size_t k = static_cast<std::size_t>(y * ss_ + centre) * sample_width_ + (x * ss_ + centre);
      out.centre_quad[p] = quad_[k];
      out.centre_s[p] = s_[k];
      out.centre_t[p] = t_[k];
    }
}

void Renderer::rasterize_rows(const std::vector<QuadInCamera>& quads, int row_begin, int row_end) {
  const auto first = static_cast<std::ptrdiff_t>(row_begin) * sample_width_, last = static_cast<std::ptrdiff_t>(row_end) * sample_width_;
  std::fill(depth_.begin() + first, depth_.begin() + last, std::numeric_limits<float>::infinity());
  std::fill(quad_.begin() + first, quad_.begin() + last, -1);
  const double step = 1.0 / ss_;
  for (const QuadInCamera& q : quads) {
    const int y0 = std::max(q.y0, row_begin), y1 = std::min(q.y1, row_end);
    for (int sy = y0; sy < y1; ++sy) {
      const double dy = ((sy + 0.5) * step - camera_.cy) / camera_.fy;
      // Along a row everything is linear in dx: n·d, d·us and d·vt.
      const double nd_row = q.n.y() * dy + q.n.z(), us_row = q.us.y() * dy + q.us.z(), vt_row = q.vt.y() * dy + q.vt.z();
      for (int sx = q.x0; sx < q.x1; ++sx) {
        const double dx = ((sx + 0.5) * step - camera_.cx) / camera_.fx;
        const double nd = q.n.x() * dx + nd_row;
        if (nd == 0.0) continue;
        const double depth = q.n_o / nd;
        const std::size_t k = static_cast<std::size_t>(sy) * sample_width_ + sx;
        if (depth <= kNear || depth >= depth_[k]) continue;
        const double s = depth * (q.us.x() * dx + us_row) - q.o_us;
        const double t = depth * (q.vt.x() * dx + vt_row) - q.o_vt;
        if (s < 0.0 || s > 1.0 || t < 0.0 || t > 1.0) continue;
        if (q.disc && (s - 0.5) * (s - 0.5) + (t - 0.5) * (t - 0.5) > 0.25) continue;
        depth_[k] = static_cast<float>(depth);
        quad_[k] = q.index;
        s_[k] = static_cast<float>(s);
        t_[k] = static_cast<float>(t);
      }
    }
  }
}

}  // namespace imd::sim
