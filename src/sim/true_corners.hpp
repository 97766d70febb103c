#pragma once
// Where the simulated scene's corners are, and where they project at any time: the ground truth
// for the corner stage.
//
// Every texture is piecewise constant on its texel grid (painted rectangles, a chequerboard), so
// its corners lie on texel vertices: a vertex is a corner when its four texels are neither one
// region nor two regions split by a straight edge, telling regions apart by a log-contrast step
// an event pixel would fire on. The four corners of every quad (the outlines of posters, boxes,
// the table and the hand-held box) are corners too.

#include <vector>

#include <Eigen/Core>

#include "events/ground_truth.hpp"
#include "sim/scene.hpp"
#include "sim/world.hpp"

namespace imd::sim {

struct SceneCorner {
  Eigen::Vector3d point;  // in the frame of its quad's body (the wrist frame for the box)
  BodyId body = kBackground;
};

// The corners of the scene's textures and quads; regions differ when their log reflectances
// (with the scene's ambient term) differ by at least `min_log_contrast`.
std::vector<SceneCorner> scene_corners(const Scene& scene, double min_log_contrast);

// The corners seen from `pose` with the moving objects at `objects`: in front of the camera, on
// the sensor, and not hidden behind a nearer quad; ids index `corners`.
std::vector<TrueCorner> visible_corners(const Scene& scene, const PinholeCamera& camera, const CameraPose& pose,
                                        const ObjectPoses& objects, const std::vector<SceneCorner>& corners);
// The same at time t of a simulated world.
std::vector<TrueCorner> visible_corners(const World& world, const std::vector<SceneCorner>& corners, double t_s);

}  // namespace imd::sim
