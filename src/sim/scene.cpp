#include "sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace imd::sim {

float Texture::sample(double u, double v) const {
  const double x = std::clamp(u, 0.0, 1.0) * (width - 1);
  const double y = std::clamp(v, 0.0, 1.0) * (height - 1);
  const int x0 = std::min(static_cast<int>(x), width - 2), y0 = std::min(static_cast<int>(y), height - 2);
  const auto fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* row0 = texels.data() + static_cast<std::size_t>(y0) * width + x0;
  const float* row1 = row0 + width;
  return (row0[0] * (1 - fx) + row0[1] * fx) * (1 - fy) + (row1[0] * (1 - fx) + row1[1] * fx) * fy;
}

Eigen::Isometry3d Scene::object_transform(double angle_deg) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(hand.pivot);
  t.rotate(Eigen::AngleAxisd(angle_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  return t;
}

namespace {

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

// Painted rectangles of random grey levels on a base colour: posters, labels, book spines.
// Corners everywhere, edges of every orientation through the rotation of the planes.
Texture painted_texture(Rng& rng, int size, int rectangles, float base) {
  Texture t{size, size, std::vector<float>(static_cast<std::size_t>(size) * size, base)};
  for (int r = 0; r < rectangles; ++r) {
    const int w = static_cast<int>(uniform(rng, 0.06, 0.4) * size), h = static_cast<int>(uniform(rng, 0.06, 0.4) * size);
    const int x0 = static_cast<int>(uniform(rng, 0, size - w)), y0 = static_cast<int>(uniform(rng, 0, size - h));
    const auto level = static_cast<float>(uniform(rng, 0.05, 0.95));
    for (int y = y0; y < y0 + h; ++y)
      std::fill_n(t.texels.begin() + static_cast<std::ptrdiff_t>(y) * size + x0, w, level);
  }
  return t;
}

// A checkerboard (the table cloth): regular corners.
Texture checker_texture(int size, int squares, float dark, float light) {
  Texture t{size, size, std::vector<float>(static_cast<std::size_t>(size) * size)};
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      t.texels[static_cast<std::size_t>(y) * size + x] = ((x * squares / size + y * squares / size) % 2) ? light : dark;
  return t;
}

// A wall-parallel rectangle facing the camera (−z), centre c, width w, height h.
Quad facing_quad(const Eigen::Vector3d& c, double w, double h, int texture, BodyId body = kBackground) {
  // u runs to the right, v downwards, as the texture's rows do.
  return {c + Eigen::Vector3d(-w / 2, h / 2, 0), Eigen::Vector3d(w, 0, 0), Eigen::Vector3d(0, -h, 0), texture, body, false};
}

int add_texture(Scene& s, Texture t) {
  s.textures.push_back(std::move(t));
  return static_cast<int>(s.textures.size()) - 1;
}

}  // namespace

Scene make_scene(const SceneParameters& p, const HandObject& hand, std::uint64_t seed, const ExtraObjects& extras) {
  Rng rng(seed);
  Scene s;
  s.hand = hand;
  const int n = p.texture_size;
  const double d = p.wall_distance;
  // Back wall, mildly textured, 6 x 4 m.
  s.quads.push_back(facing_quad({0, 0.3, d}, 6.0, 4.0, add_texture(s, painted_texture(rng, n, 12, 0.55f))));
  // Posters on it, slightly in front so that they win the depth test.
  for (int i = 0; i < p.posters; ++i) {
    const double w = uniform(rng, 0.35, 0.9), h = uniform(rng, 0.4, 1.0);
    const Eigen::Vector3d c(uniform(rng, -1.6, 1.6), uniform(rng, -0.4, 1.2), d - 0.01 - 0.001 * i);
    s.quads.push_back(facing_quad(c, w, h, add_texture(s, painted_texture(rng, n, 25, static_cast<float>(uniform(rng, 0.2, 0.9))))));
  }
  // Shelves: boxes at 1.2–1.8 m, left and right of the view, front faces and one side each.
  for (int i = 0; i < p.shelf_boxes; ++i) {
    const double side = i % 2 == 0 ? -1.0 : 1.0;
    const double w = uniform(rng, 0.15, 0.35), h = uniform(rng, 0.15, 0.4), depth = uniform(rng, 0.1, 0.25);
    const Eigen::Vector3d c(side * uniform(rng, 0.35, 0.9), uniform(rng, -0.3, 0.5), uniform(rng, 1.2, 1.8));
    const int front = add_texture(s, painted_texture(rng, n / 2, 10, static_cast<float>(uniform(rng, 0.1, 0.9))));
    s.quads.push_back(facing_quad(c, w, h, front));
    // The side facing the centre of the view.
    const double x = c.x() - side * w / 2;
    s.quads.push_back({Eigen::Vector3d(x, c.y() + h / 2, c.z()), Eigen::Vector3d(0, 0, depth), Eigen::Vector3d(0, -h, 0),
                       add_texture(s, painted_texture(rng, n / 4, 4, static_cast<float>(uniform(rng, 0.1, 0.9))))});
  }
  if (p.table) {
    // Table top 0.25 m below the hand, from 0.25 m to 1.1 m ahead.
    const double y = hand.pivot.y() - 0.25;
    s.quads.push_back({Eigen::Vector3d(-0.6, y, 0.25), Eigen::Vector3d(1.2, 0, 0), Eigen::Vector3d(0, 0, 0.85),
                       add_texture(s, checker_texture(n, 12, 0.25f, 0.75f))});
  }
  // The box: six faces in the wrist frame, each with a printed pattern (a tea box).
  const Eigen::Vector3d half = hand.size / 2.0;
  const Eigen::Vector3d o = hand.offset;
  const auto face_texture = [&] { return add_texture(s, painted_texture(rng, n / 2, 14, static_cast<float>(uniform(rng, 0.3, 0.95)))); };
  const double w = hand.size.x(), h = hand.size.y(), dz = hand.size.z();
  const BodyId b = 1;
  s.quads.push_back({o + Eigen::Vector3d(-half.x(), half.y(), -half.z()), {w, 0, 0}, {0, -h, 0}, face_texture(), b});   // front
  s.quads.push_back({o + Eigen::Vector3d(half.x(), half.y(), half.z()), {-w, 0, 0}, {0, -h, 0}, face_texture(), b});   // back
  s.quads.push_back({o + Eigen::Vector3d(half.x(), half.y(), -half.z()), {0, 0, dz}, {0, -h, 0}, face_texture(), b});  // right
  s.quads.push_back({o + Eigen::Vector3d(-half.x(), half.y(), half.z()), {0, 0, -dz}, {0, -h, 0}, face_texture(), b}); // left
  s.quads.push_back({o + Eigen::Vector3d(-half.x(), half.y(), half.z()), {w, 0, 0}, {0, 0, -dz}, face_texture(), b});  // top
  s.quads.push_back({o + Eigen::Vector3d(-half.x(), -half.y(), -half.z()), {w, 0, 0}, {0, 0, dz}, face_texture(), b}); // bottom
  std::vector<Eigen::Vector3d> hull;
  for (int k = 0; k < 8; ++k)
    hull.push_back(o + Eigen::Vector3d(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(), k & 4 ? half.z() : -half.z()));
  s.hulls.push_back(std::move(hull));
  if (extras.ball_radius_m > 0) {
    // A disc, densely painted, bounded by 16 points on a polygon around its rim.
    const double r = extras.ball_radius_m;
    const auto body = static_cast<BodyId>(s.hulls.size() + 1);
    const int texture = add_texture(s, painted_texture(rng, n / 4, 12, static_cast<float>(uniform(rng, 0.3, 0.9))));
    s.quads.push_back({Eigen::Vector3d(-r, r, 0), {2 * r, 0, 0}, {0, -2 * r, 0}, texture, body, true});
    std::vector<Eigen::Vector3d> rim;
    const double outer = r / std::cos(M_PI / 16);
    for (int k = 0; k < 16; ++k)
      rim.emplace_back(outer * std::cos(2 * M_PI * k / 16), outer * std::sin(2 * M_PI * k / 16), 0.0);
    s.hulls.push_back(std::move(rim));
  }
  if ((extras.slider_size_m.array() > 0).all()) {
    const Eigen::Vector3d size = extras.slider_size_m, e = size / 2.0;
    const auto body = static_cast<BodyId>(s.hulls.size() + 1);
    const auto texture = [&] { return add_texture(s, painted_texture(rng, n / 2, 14, static_cast<float>(uniform(rng, 0.2, 0.9)))); };
    s.quads.push_back({Eigen::Vector3d(-e.x(), e.y(), -e.z()), {size.x(), 0, 0}, {0, -size.y(), 0}, texture(), body});   // front
    s.quads.push_back({Eigen::Vector3d(e.x(), e.y(), e.z()), {-size.x(), 0, 0}, {0, -size.y(), 0}, texture(), body});    // back
    s.quads.push_back({Eigen::Vector3d(e.x(), e.y(), -e.z()), {0, 0, size.z()}, {0, -size.y(), 0}, texture(), body});    // right
    s.quads.push_back({Eigen::Vector3d(-e.x(), e.y(), e.z()), {0, 0, -size.z()}, {0, -size.y(), 0}, texture(), body});   // left
    s.quads.push_back({Eigen::Vector3d(-e.x(), e.y(), e.z()), {size.x(), 0, 0}, {0, 0, -size.z()}, texture(), body});    // top
    s.quads.push_back({Eigen::Vector3d(-e.x(), -e.y(), -e.z()), {size.x(), 0, 0}, {0, 0, size.z()}, texture(), body});   // bottom
    std::vector<Eigen::Vector3d> corners;
    for (int k = 0; k < 8; ++k) corners.emplace_back(k & 1 ? e.x() : -e.x(), k & 2 ? e.y() : -e.y(), k & 4 ? e.z() : -e.z());
    s.hulls.push_back(std::move(corners));
  }
  if ((extras.arm_upper_size_m.array() > 0).all() && (extras.arm_fore_size_m.array() > 0).all()) {
    // Two links of one object: give every body so far its own object first.
    for (std::size_t k = s.body_objects.size(); k < s.hulls.size(); ++k) s.body_objects.push_back(static_cast<BodyId>(k + 1));
    const auto object = static_cast<BodyId>(s.hulls.size() + 1);
    for (const Eigen::Vector3d& size : {extras.arm_upper_size_m, extras.arm_fore_size_m}) {
      const auto body = static_cast<BodyId>(s.hulls.size() + 1);
      const double l = size.x(), hy = size.y() / 2, hz = size.z() / 2;
      const auto texture = [&] { return add_texture(s, painted_texture(rng, n / 4, 8, static_cast<float>(uniform(rng, 0.2, 0.9)))); };
      s.quads.push_back({Eigen::Vector3d(0, hy, -hz), {l, 0, 0}, {0, -2 * hy, 0}, texture(), body});    // front
      s.quads.push_back({Eigen::Vector3d(0, hy, hz), {l, 0, 0}, {0, -2 * hy, 0}, texture(), body});     // back
      s.quads.push_back({Eigen::Vector3d(0, hy, -hz), {l, 0, 0}, {0, 0, 2 * hz}, texture(), body});     // top
      s.quads.push_back({Eigen::Vector3d(0, -hy, -hz), {l, 0, 0}, {0, 0, 2 * hz}, texture(), body});    // bottom
      s.quads.push_back({Eigen::Vector3d(l, hy, -hz), {0, 0, 2 * hz}, {0, -2 * hy, 0}, texture(), body}); // end
      std::vector<Eigen::Vector3d> corners;
      for (int k = 0; k < 8; ++k) corners.emplace_back(k & 1 ? l : 0.0, k & 2 ? hy : -hy, k & 4 ? hz : -hz);
      s.hulls.push_back(std::move(corners));
      s.body_objects.push_back(object);
    }
  }
  return s;
}

}  // namespace imd::sim
