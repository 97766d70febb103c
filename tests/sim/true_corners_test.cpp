// The scene's true corners: found exactly where painted rectangles and chequers put them, and
// hidden where a nearer quad covers them.

#include "sim/true_corners.hpp"

#include <gtest/gtest.h>

namespace imd::sim {
namespace {

// A 1 m square quad at depth z facing the camera, texture `texture`.
Quad square(double z, int texture, BodyId body = kBackground) {
  return {Eigen::Vector3d(-0.5, 0.5, z), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0), texture, body};
}

Texture blank(int size, float level) { return {size, size, std::vector<float>(static_cast<std::size_t>(size) * size, level)}; }

TEST(SceneCorners, APaintedRectangleHasItsFourCornersOnTexelVertices) {
  Scene s;
  Texture t = blank(11, 0.2f);
  for (int y = 3; y < 7; ++y)  // texels x 2..5, y 3..6
    for (int x = 2; x < 6; ++x) t.texels[static_cast<std::size_t>(y) * 11 + x] = 0.8f;
  s.textures.push_back(t);
  s.quads.push_back(square(1.0, 0));
  const auto corners = scene_corners(s, 0.2);
  ASSERT_EQ(corners.size(), 4u + 4u);  // the quad's own four, then the rectangle's
  // Vertices between texels 1|2 and 5|6 across, 2|3 and 6|7 down: u = (i − 0.5)/10.
  std::vector<Eigen::Vector2d> want = {{1.5, 2.5}, {5.5, 2.5}, {1.5, 6.5}, {5.5, 6.5}};
  for (std::size_t k = 4; k < corners.size(); ++k) {
    const Eigen::Vector3d p = corners[k].point;
    const Eigen::Vector2d texel((p.x() + 0.5) * 10, (0.5 - p.y()) * 10);
    bool found = false;
    for (const auto& w : want) found |= (texel - w).norm() < 1e-9;
    EXPECT_TRUE(found) << texel.transpose();
  }
}

TEST(SceneCorners, ChequersGiveTheirInnerCrossingsAndFaintStepsNothing) {
  Scene s;
  Texture chequer = blank(8, 0.2f), faint = blank(8, 0.5f);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      if ((x / 2 + y / 2) % 2) chequer.texels[static_cast<std::size_t>(y) * 8 + x] = 0.8f;
      if (x >= 4 && y >= 4) faint.texels[static_cast<std::size_t>(y) * 8 + x] = 0.52f;  // log step 0.04
    }
  s.textures = {chequer, faint};
  s.quads.push_back(square(1.0, 0));
  EXPECT_EQ(scene_corners(s, 0.2).size(), 4u + 9u);  // 4 x 4 squares cross at 3 x 3 vertices
  s.quads[0].texture = 1;
  EXPECT_EQ(scene_corners(s, 0.2).size(), 4u);
}

TEST(VisibleCorners, ProjectsCornersAndHidesThoseBehindANearerQuad) {
  Scene s;
  s.textures.push_back(blank(4, 0.5f));
  s.quads.push_back(square(2.0, 0));                                                       // far, 1 m wide
  s.quads.push_back({Eigen::Vector3d(-0.1, 0.1, 1.0), Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d(0, -0.2, 0), 0});  // near, covers the centre
  const PinholeCamera camera = PinholeCamera::with_fov(200, 200, 90);  // f = 100
  std::vector<SceneCorner> corners = scene_corners(s, 0.2);
  corners.push_back({Eigen::Vector3d(0, 0, 2.0), kBackground});      // behind the near quad
  corners.push_back({Eigen::Vector3d(0.3, 0.0, 2.0), kBackground});   // beside it
  const auto seen = visible_corners(s, camera, CameraPose{}, ObjectPoses{}, corners);
  // The far quad's corners (±0.5, ±0.5) at z 2 project to 100 ± 25; the near one's to 100 ± 10.
  std::vector<int> ids;
  for (const TrueCorner& c : seen) ids.push_back(c.id);
  EXPECT_EQ(ids, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 9}));
  for (const TrueCorner& c : seen)
    if (c.id == 9) {
      EXPECT_NEAR(c.x, 100 + 100 * 0.3 / 2.0, 1e-9);
      EXPECT_NEAR(c.y, 100, 1e-9);
    }
}

}  // namespace
}  // namespace imd::sim
