#include "sim/true_corners.hpp"

#include <cmath>

namespace imd::sim {

namespace {

constexpr double kHiddenMargin = 2e-3;  // m: a quad this much nearer than the corner hides it

}  // namespace

std::vector<SceneCorner> scene_corners(const Scene& scene, double min_log_contrast) {
  std::vector<SceneCorner> corners;
  for (const Quad& q : scene.quads) {
    if (!q.disc)  // a disc's outline has no corners
      for (const double s : {0.0, 1.0})
        for (const double t : {0.0, 1.0}) corners.push_back({q.origin + s * q.axis_u + t * q.axis_v, q.body});
    const Texture& tex = scene.textures[static_cast<std::size_t>(q.texture)];
    const auto level = [&](int x, int y) {
      return std::log(static_cast<double>(tex.texels[static_cast<std::size_t>(y) * tex.width + x]) + scene.ambient);
    };
    const auto differ = [&](double a, double b) { return std::abs(a - b) >= min_log_contrast; };
    // Vertex (i, j) lies between texels i−1, i across and j−1, j down; the sampler puts texel
    // i's centre at u = i / (width − 1), so the vertex is at u = (i − 0.5) / (width − 1).
    for (int j = 1; j < tex.height; ++j)
      for (int i = 1; i < tex.width; ++i) {
        const double a = level(i - 1, j - 1), b = level(i, j - 1), c = level(i - 1, j), d = level(i, j);
        const bool uniform = !differ(a, b) && !differ(a, c) && !differ(a, d) && !differ(b, c) && !differ(b, d) && !differ(c, d);
        const bool horizontal_edge = !differ(a, b) && !differ(c, d);
        const bool vertical_edge = !differ(a, c) && !differ(b, d);
        if (uniform || horizontal_edge || vertical_edge) continue;
        const double u = (i - 0.5) / (tex.width - 1), v = (j - 0.5) / (tex.height - 1);
        if (q.disc && (u - 0.5) * (u - 0.5) + (v - 0.5) * (v - 0.5) > 0.25) continue;
        corners.push_back({q.origin + u * q.axis_u + v * q.axis_v, q.body});
      }
  }
  return corners;
}

std::vector<TrueCorner> visible_corners(const Scene& scene, const PinholeCamera& camera, const CameraPose& pose,
                                        const ObjectPoses& objects, const std::vector<SceneCorner>& corners) {
  // The quads in world coordinates at t, with what a ray test needs.
  struct Plane {
    Eigen::Vector3d origin, u, v, normal;
    double uu, vv;
  };
  std::vector<Plane> planes;
  planes.reserve(scene.quads.size());
  for (const Quad& q : scene.quads) {
    const bool moves = q.body != kBackground;
    if (moves && !(q.body <= objects.size() && objects[q.body - 1u])) continue;  // out of the world
    const Eigen::Vector3d o = moves ? *objects[q.body - 1u] * q.origin : q.origin;
    const Eigen::Vector3d u = moves ? objects[q.body - 1u]->linear() * q.axis_u : q.axis_u,
                          v = moves ? objects[q.body - 1u]->linear() * q.axis_v : q.axis_v;
    planes.push_back({o, u, v, u.cross(v), u.squaredNorm(), v.squaredNorm()});
  }
  std::vector<TrueCorner> seen;
  for (std::size_t id = 0; id < corners.size(); ++id) {
    const BodyId body = corners[id].body;
    if (body != kBackground && !(body <= objects.size() && objects[body - 1u])) continue;
    const Eigen::Vector3d p = body != kBackground ? *objects[body - 1u] * corners[id].point : corners[id].point;
    const auto image = camera.project(pose, p);
    if (!image || image->x() < 0 || image->y() < 0 || image->x() >= camera.width || image->y() >= camera.height) continue;
    // Along the ray from the optical centre, p is at λ = 1; any quad crossing it nearer hides p.
    const Eigen::Vector3d d = p - pose.center;
    bool hidden = false;
    for (const Plane& q : planes) {
      const double nd = q.normal.dot(d);
      if (std::abs(nd) < 1e-12) continue;
      const double lambda = q.normal.dot(q.origin - pose.center) / nd;
      if (lambda <= 0 || lambda >= 1 - kHiddenMargin / d.norm()) continue;
      const Eigen::Vector3d x = pose.center + lambda * d - q.origin;
      const double s = x.dot(q.u) / q.uu, t = x.dot(q.v) / q.vv;
      if (s >= 0 && s <= 1 && t >= 0 && t <= 1) {
        hidden = true;
        break;
      }
    }
    if (!hidden) seen.push_back({static_cast<int>(id), image->x(), image->y()});
  }
  return seen;
}

std::vector<TrueCorner> visible_corners(const World& world, const std::vector<SceneCorner>& corners, double t_s) {
  return visible_corners(world.scene(), world.camera(), world.pose(t_s), world.body_poses(t_s), corners);
}

}  // namespace imd::sim
