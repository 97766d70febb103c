#pragma once
// Renders the scene's irradiance as seen by the camera: per pixel the log intensity (the
// average of s x s samples, so that edges are anti-aliased and move smoothly from pixel to
// pixel), whether any sample saw the object, and which surface point the centre sample saw.

#include <cstdint>
#include <vector>

#include "sim/head_kinematics.hpp"
#include "sim/pinhole_camera.hpp"
#include "sim/scene.hpp"

namespace imd::sim {

struct RenderedFrame {
  int width = 0, height = 0;
  std::vector<float> log_intensity;        // per pixel, natural log
  std::vector<BodyId> sees_object;         // per pixel: the nearest moving object any sample hit, 0 none
  std::vector<std::int32_t> centre_quad;   // per pixel: quad seen by the sample nearest the centre, -1 none
  std::vector<float> centre_s, centre_t;   // and where on it (quad coordinates in [0, 1])
};

class Renderer {
 public:
  Renderer(const Scene& scene, const PinholeCamera& camera, int supersampling = 2, int threads = 2);
  // The scene from `pose` with the moving bodies where `bodies` puts them (one per body, at
  // least as many as the scene has).
  void render(const CameraPose& pose, const ObjectPoses& bodies, RenderedFrame& out);

 private:
  struct QuadInCamera;
  void rasterize_rows(const std::vector<QuadInCamera>& quads, int row_begin, int row_end);  // sample rows
  void shade_rows(RenderedFrame& out, int row_begin, int row_end) const;                   // pixel rows

  const Scene& scene_;
  PinholeCamera camera_;
  int ss_;
  int threads_;
  int sample_width_, sample_height_;
  std::vector<float> depth_;
  std::vector<std::int32_t> quad_;
  std::vector<float> s_, t_;
};

}  // namespace imd::sim
