#pragma once
// The simulated world: textured rectangles (walls, posters, shelves, a table) that never move,
// and moving objects: a textured box held by the hand that turns about a vertical axis through
// the wrist (object 1), and any others the simulation adds.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace imd::sim {

// A greyscale reflectance image in [0, 1], sampled bilinearly (u, v in [0, 1]).
struct Texture {
  int width = 0;
  int height = 0;
  std::vector<float> texels;

  float sample(double u, double v) const;
};

// Which body a quad belongs to: 0 the background (never moves), else a moving rigid body 1..B.
// Each body is part of a moving object (1..N, as object_ids.imdarr numbers them; the box is 1):
// one body per object, but for an articulated one.
using BodyId = std::uint8_t;
inline constexpr BodyId kBackground = 0;

// A rectangle origin + s·axis_u + t·axis_v, s, t in [0, 1], in its body's frame; a disc quad is
// only the disc inscribed in it ((s − ½)² + (t − ½)² ≤ ¼).
struct Quad {
  Eigen::Vector3d origin;
  Eigen::Vector3d axis_u;
  Eigen::Vector3d axis_v;
  int texture = 0;
  BodyId body = kBackground;
  bool disc = false;
};

// The hand-held box: its quads are given in the wrist frame, whose origin is the pivot and whose
// y axis is the vertical axis the hand turns about.
struct HandObject {
  Eigen::Vector3d pivot{0.0, 0.0, 0.4};  // wrist position in the world (m)
  Eigen::Vector3d size{0.08, 0.12, 0.05};  // box width, height, depth (m)
  Eigen::Vector3d offset{0.0, 0.0, 0.0};   // box centre relative to the pivot, in the wrist frame
};

struct Scene {
  std::vector<Texture> textures;
  std::vector<Quad> quads;
  HandObject hand;
  float ambient = 0.02f;  // light added to every reflectance, so that log intensity stays finite
  // Per moving body (element k − 1 for body k): points in its frame whose images bound its
  // image (the box's eight corners).
  std::vector<std::vector<Eigen::Vector3d>> hulls;
  // Per moving body: the number of the object it is part of; empty: body k is object k.
  std::vector<BodyId> body_objects;
  BodyId object_of(BodyId body) const {
    return body == kBackground || body_objects.empty() ? body : body_objects[body - 1u];
  }

  // The object's quads' transform (wrist frame → world) when the hand is turned by `angle_deg`.
  Eigen::Isometry3d object_transform(double angle_deg) const;
};

// Where each moving body is at some time: element k − 1 for body k, its quads' transform
// (body frame → world), or nothing while it is out of the world (a ball between throws).
using ObjectPoses = std::vector<std::optional<Eigen::Isometry3d>>;

struct SceneParameters {
  double wall_distance = 2.5;   // m, the back wall
  int posters = 7;
  int shelf_boxes = 6;
  bool table = true;
  int texture_size = 512;       // texels per side of each texture
};

// Moving objects beside the box, each numbered after it in this order when present.
struct ExtraObjects {
  double ball_radius_m = 0;                                // a textured disc, centred on its frame's origin, facing −z; 0 none
  Eigen::Vector3d slider_size_m = Eigen::Vector3d::Zero();  // a textured box centred on its frame's origin; zero none
  // A two-link arm (one object, two bodies): each link a textured box reaching from its
  // frame's origin along +x (length, width, thickness); zero none.
  Eigen::Vector3d arm_upper_size_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d arm_fore_size_m = Eigen::Vector3d::Zero();
};

// A room rich in corners: back wall with posters, shelves with boxes at 1.2–1.8 m, a table
// below the hand, and the box (object 1), then the extra objects. Everything random from `seed`.
Scene make_scene(const SceneParameters& parameters, const HandObject& hand, std::uint64_t seed, const ExtraObjects& extras = {});

}  // namespace imd::sim
