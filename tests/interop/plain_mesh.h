// The document the plain-mesh readers (OBJ without objects, STL, PLY, OFF)
// promise, built by hand for the reader tests to compare against.
#pragma once

#include <aam/document.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace aam::interop::plain_mesh {

inline Triangle tri(uint32_t a, uint32_t b, uint32_t c, uint32_t smoothing = 0) {
  Triangle t;
  t.v = {a, b, c};
  t.smoothing = smoothing;
  return t;
}

/// Header Mesh, no SmGEnabled, one object "mesh" (id 0, parent -1, MatID
/// -1), one group 0 holding `triangles` (and layer-0 UVs `tex`).
inline Document expected(std::vector<Vec3> positions, std::vector<Triangle> triangles,
                         std::vector<Vec2> tex_coords = {}, std::vector<TexTriangle> tex = {}) {
  Document d;
  d.header = Header::Mesh;
  d.smoothing_groups_enabled = false;
  Object o;
  o.id = 0;
  o.name = "mesh";
  o.parent = -1;
  o.material_id = -1;
  o.positions = std::move(positions);
  o.tex_coords = std::move(tex_coords);
  Group g;
  g.id = 0;
  g.triangles = std::move(triangles);
  g.tex[0] = std::move(tex);
  o.groups.push_back(std::move(g));
  d.objects.push_back(std::move(o));
  return d;
}

} // namespace aam::interop::plain_mesh

#define EXPECT_DOC(actual, wanted) EXPECT_EQ(first_difference(actual, wanted), "")
