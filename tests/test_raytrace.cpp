// aam_raytrace: hits, distances, barycentrics and occlusion on scenes whose
// answers follow from the geometry (a unit square, two parallel planes).
#include <aam/raytrace.h>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace aam::raytrace;

/// The unit square in z = 0 as triangles 0: (0,0,0) (1,0,0) (1,1,0) and
/// 1: (0,0,0) (1,1,0) (0,1,0); with `second`, the same square at z = 2.
TriangleSoup squares(bool second) {
  TriangleSoup s;
  for (float z : {0.0f, 2.0f}) {
    if (z > 0 && !second) break;
    const uint32_t b = static_cast<uint32_t>(s.positions.size() / 3);
    for (float p : {0.f, 0.f, z, 1.f, 0.f, z, 1.f, 1.f, z, 0.f, 1.f, z})
      s.positions.push_back(p);
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u})
      s.indices.push_back(b + i);
  }
  return s;
}

Ray down(float x, float y, float z) {
  Ray r;
  r.org[0] = x;
  r.org[1] = y;
  r.org[2] = z;
  r.dir[0] = r.dir[1] = 0;
  r.dir[2] = -1;
  return r;
}

TEST(Raytrace, AHitHasItsTriangleDistanceAndBarycentrics) {
  std::string error;
  auto scene = Scene::build(squares(false), &error);
  ASSERT_TRUE(scene) << error;
  EXPECT_EQ(scene->triangle_count(), 2u);
  // (0.75, 0.25) lies in triangle 0: p = (1-u-v) p0 + u p1 + v p2 gives
  // u = 0.5, v = 0.25.
  Hit h = scene->intersect(down(0.75f, 0.25f, 5));
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.triangle, 0u);
  EXPECT_FLOAT_EQ(h.t, 5.0f);
  EXPECT_NEAR(h.u, 0.5f, 1e-6);
  EXPECT_NEAR(h.v, 0.25f, 1e-6);
  EXPECT_GT(h.ng[2], 0) << "counter-clockwise seen from +z";
  EXPECT_EQ(scene->intersect(down(0.25f, 0.75f, 5)).triangle, 1u);
  EXPECT_FALSE(scene->intersect(down(1.5f, 0.5f, 5)).hit) << "beside the square";
  Ray short_ray = down(0.5f, 0.25f, 5);
  short_ray.tfar = 4.5f;
  EXPECT_FALSE(scene->intersect(short_ray).hit) << "the square is beyond tfar";
}

TEST(Raytrace, TheClosestHitAndOcclusion) {
  std::string error;
  auto scene = Scene::build(squares(true), &error);
  ASSERT_TRUE(scene) << error;
  Hit h = scene->intersect(down(0.75f, 0.25f, 5));
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.triangle, 2u) << "the upper square is closer";
  EXPECT_FLOAT_EQ(h.t, 3.0f);
  // From between the planes upwards: blocked by the upper one; with tfar
  // below 1 it is not reached.
  Ray up;
  up.org[0] = 0.5f;
  up.org[1] = 0.5f;
  up.org[2] = 1.0f;
  up.dir[2] = 1;
  EXPECT_TRUE(scene->occluded(up));
  up.tfar = 0.9f;
  EXPECT_FALSE(scene->occluded(up));
}

TEST(Raytrace, StreamsGiveWhatSingleRaysGive) {
  std::string error;
  auto scene = Scene::build(squares(true), &error);
  ASSERT_TRUE(scene) << error;
  std::vector<Ray> rays;
  for (int i = 0; i < 200; ++i) {
    // note: irregular steps, so that no ray runs exactly along the squares' shared
    // diagonal, where either triangle is a correct hit.
    Ray r = down(-0.2f + 0.00713f * i, 0.3f + 0.00317f * i, 5);
    r.dir[0] = 0.01f * (i % 7 - 3);
    rays.push_back(r);
  }
  std::vector<Hit> hits(rays.size());
  std::unique_ptr<bool[]> blocked(new bool[rays.size()]);
  scene->intersect(rays.data(), rays.size(), hits.data());
  scene->occluded(rays.data(), rays.size(), blocked.get());
  for (size_t i = 0; i < rays.size(); ++i) {
    const Hit one = scene->intersect(rays[i]);
    EXPECT_EQ(hits[i].hit, one.hit) << i;
    EXPECT_EQ(hits[i].triangle, one.triangle) << i;
    EXPECT_EQ(hits[i].t, one.t) << i;
    EXPECT_EQ(blocked[i], scene->occluded(rays[i])) << i;
  }
}

TEST(Raytrace, BadIndicesAreRefused) {
  TriangleSoup s = squares(false);
  s.indices[4] = 99;
  std::string error;
  EXPECT_FALSE(Scene::build(s, &error));
  EXPECT_NE(error.find("index"), std::string::npos) << error;
  EXPECT_TRUE(Scene::build(TriangleSoup{}, &error)) << "an empty scene traces nothing";
}

} // namespace
