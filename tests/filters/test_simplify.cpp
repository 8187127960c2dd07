// The simplify filter (filters/simplify.h): planar regions and their
// borders, smoothing-group corners, UV seams of both layers, Full frames,
// sub-materials, flips, the stop rules (ratio, target, max_error), scopes,
// skins, normals, options, cancellation and determinism.
//
// Expected values come from geometry and counting, worked out in the
// comments beside each test (a planar polygon triangulates into its corner
// count minus two triangles, locked corners never move, a seam wedge keeps
// the UV of its side, ...), never from the filter's output.
#include "simplify.h"

#include "common/remap.h"
#include "core_filters.h"
#include "generators.h"
#include "normals.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace aam {
namespace {

using filters::SimplifyOptions;
using filters::SimplifyReport;
using filters::SimplifyScope;

constexpr double kPi = 3.14159265358979323846;

// ---- small geometry ----------------------------------------------------------------

using P = std::tuple<float, float, float>;
P key(const Vec3& v) {
  return {v.x + 0.0f, v.y + 0.0f, v.z + 0.0f};
}

struct D3 {
  double x, y, z;
};
D3 d3(const Vec3& v) {
  return {v.x, v.y, v.z};
}
D3 sub(D3 a, D3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
D3 cross(D3 a, D3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double dot(D3 a, D3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
double length(D3 a) {
  return std::sqrt(dot(a, a));
}

/// The triangle's (unnormalised, twice the area) normal in `frame` (0: V_List).
D3 face_normal(const Object& o, const Triangle& t, size_t frame = 0) {
  const std::vector<Vec3>& p = frame == 0 ? o.positions : o.frame_positions[frame - 1];
  return cross(sub(d3(p[t.v[1]]), d3(p[t.v[0]])), sub(d3(p[t.v[2]]), d3(p[t.v[0]])));
}
D3 centroid(const Object& o, const Triangle& t) {
  D3 c{0, 0, 0};
  for (uint32_t v : t.v) {
    c.x += o.positions[v].x / 3.0;
    c.y += o.positions[v].y / 3.0;
    c.z += o.positions[v].z / 3.0;
  }
  return c;
}

/// A deterministic value in [0, 1) from integers (no libm, no <random>).
double hash01(uint32_t a, uint32_t b) {
  uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u;
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return double(h >> 8) / double(1u << 24);
}

// ---- building documents -------------------------------------------------------------

Triangle tri(uint32_t a, uint32_t b, uint32_t c, uint32_t mask) {
  Triangle t;
  t.v = {a, b, c};
  t.smoothing = mask;
  return t;
}

Document one_object_doc(Object o) {
  Document doc;
  doc.header = Header::Mesh;
  doc.objects.push_back(std::move(o));
  return doc;
}

/// nx x ny quads over [x0, x0 + w] x [y0, y0 + h] at z, two triangles per quad
/// wound counter-clockwise seen from +z, one group (id 0), mask `mask`.
Object grid_object(int nx, int ny, float w = 1, float h = 1, float x0 = 0, float y0 = 0, float z = 0,
                   uint32_t mask = 1) {
  Object o;
  o.name = "Grid";
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      o.positions.push_back({x0 + w * float(i) / float(nx), y0 + h * float(j) / float(ny), z});
  Group& g = o.groups.emplace_back();
  auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      g.triangles.push_back(tri(at(i, j), at(i + 1, j), at(i + 1, j + 1), mask));
      g.triangles.push_back(tri(at(i, j), at(i + 1, j + 1), at(i, j + 1), mask));
    }
  return o;
}

/// A UV sphere of radius about 1 around `center`: a pole at each end, `stacks`
/// - 1 rings of `slices` vertices, 2 * slices * (stacks - 1) triangles wound
/// outwards, one group, mask 1, closed (no seam: one vertex per position).
/// The radius at each vertex is 1 + noise * (hash - 0.5) + bump * sin(4 theta)
/// sin(3 phi).
Object sphere_object(int slices, int stacks, double noise, double bump = 0, D3 center = {0, 0, 0},
                     uint32_t seed = 1) {
  Object o;
  o.name = "Sphere";
  auto push = [&](double phi, double theta, uint32_t id) {
    const double r = 1 + noise * (hash01(seed, id) - 0.5) + bump * std::sin(4 * theta) * std::sin(3 * phi);
    o.positions.push_back({float(center.x + r * std::sin(phi) * std::cos(theta)),
                           float(center.y + r * std::sin(phi) * std::sin(theta)),
                           float(center.z + r * std::cos(phi))});
  };
  push(0, 0, 0);
  for (int k = 1; k < stacks; ++k)
    for (int j = 0; j < slices; ++j)
      push(kPi * k / stacks, 2 * kPi * j / slices, static_cast<uint32_t>(1 + (k - 1) * slices + j));
  push(kPi, 0, static_cast<uint32_t>(1 + (stacks - 1) * slices));
  const uint32_t south = static_cast<uint32_t>(o.positions.size() - 1);
  auto ring = [&](int k, int j) { return static_cast<uint32_t>(1 + (k - 1) * slices + (j % slices)); };
  Group& g = o.groups.emplace_back();
  for (int j = 0; j < slices; ++j) {
    g.triangles.push_back(tri(0, ring(1, j), ring(1, j + 1), 1));
    for (int k = 1; k + 1 < stacks; ++k) {
      g.triangles.push_back(tri(ring(k, j), ring(k + 1, j), ring(k + 1, j + 1), 1));
      g.triangles.push_back(tri(ring(k, j), ring(k + 1, j + 1), ring(k, j + 1), 1));
    }
    g.triangles.push_back(tri(ring(stacks - 1, j), south, ring(stacks - 1, j + 1), 1));
  }
  return o;
}

Material textured(int id) {
  Material m;
  m.id = id;
  m.name = "M" + std::to_string(id);
  m.class_name = "Standard";
  m.primary.flag = Flag::Yes;
  m.primary.texture.file = "wood.png";
  m.secondary.flag = Flag::Yes;
  m.secondary.texture.file = "light.png";
  return m;
}

/// The layer each TI: stream of a group addresses (-1: none).
std::array<int, 2> layers_of(const Document& doc, const Object& o, const Group& g) {
  std::array<int, 2> l{-1, -1};
  const int n = g.tex_stream_count();
  for (int s = 0; s < n; ++s)
    l[static_cast<size_t>(s)] = texture_layer_of_stream(group_material(doc, o, g), n, s);
  return l;
}

SimplifyReport run(Document& doc, const SimplifyOptions& options) {
  SimplifyReport r;
  const Status s = filters::simplify(doc, options, &r);
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(check_document(doc), "");
  EXPECT_EQ(r.triangles_after, doc.triangle_count());
  return r;
}

SimplifyOptions with_ratio(double ratio) {
  SimplifyOptions o;
  o.ratio = ratio;
  return o;
}

std::set<P> positions_of(const Object& o) {
  std::set<P> s;
  for (const Vec3& v : o.positions)
    s.insert(key(v));
  return s;
}

// ---- planar regions ------------------------------------------------------------------

TEST(Simplify, PlanarGridCollapsesToTwoTrianglesOnItsCorners) {
  // 10 x 10 quads = 200 triangles in z = 0, one smoothing group, one group.
  // ratio 0.01 -> target 2. Every collapse inside the plane and along the
  // straight border lines costs nothing, and they reach 2 triangles; moving
  // one of the square's 4 corners (where the border turns by 90 degrees)
  // costs error (see SquareCornersCostErrorSoMaxErrorKeepsThem), so they
  // stay. A square with its 4 corners and no other vertex is exactly 2
  // triangles of total area 1.
  Document doc = one_object_doc(grid_object(10, 10));
  ASSERT_EQ(check_document(doc), "");
  const SimplifyReport r = run(doc, with_ratio(0.01));
  EXPECT_EQ(r.triangles_before, 200u);
  EXPECT_EQ(r.target, 2u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.triangle_count(), 2u);
  const std::set<P> corners = {{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, {1.f, 1.f, 0.f}};
  std::set<P> used;
  for (const Triangle& t : o.groups[0].triangles)
    for (uint32_t v : t.v)
      used.insert(key(o.positions[v]));
  EXPECT_EQ(used, corners);
  // No vertex left the border (nor the plane).
  for (const Vec3& v : o.positions) {
    EXPECT_EQ(v.z, 0.0f);
    const bool on_border = v.x == 0 || v.x == 1 || v.y == 0 || v.y == 1;
    EXPECT_TRUE(on_border && v.x >= 0 && v.x <= 1 && v.y >= 0 && v.y <= 1) << v.x << " " << v.y << " " << v.z;
  }
  // The triangles tile the square: all face +z, their areas sum to 1.
  double area = 0;
  for (const Triangle& t : o.groups[0].triangles) {
    const D3 n = face_normal(o, t);
    EXPECT_GT(n.z, 0);
    area += 0.5 * n.z;
  }
  EXPECT_NEAR(area, 1.0, 1e-6);
  EXPECT_EQ(o.groups[0].triangles[0].smoothing, 1u);
}

TEST(Simplify, PlanarGridWithLockedBordersKeepsEveryBorderVertex) {
  // lock_borders: the 40 border vertices of the 10 x 10 grid never move;
  // the 81 interior vertices all collapse for free (in the plane). A
  // polygon of 40 vertices without interior vertices is 38 triangles.
  Document doc = one_object_doc(grid_object(10, 10));
  SimplifyOptions options = with_ratio(0.01);
  options.lock_borders = true;
  const SimplifyReport r = run(doc, options);
  const Object& o = doc.objects[0];
  std::set<P> border;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      if (i == 0 || j == 0 || i == 10 || j == 10) border.insert({float(i) / 10.f, float(j) / 10.f, 0.f});
  ASSERT_EQ(border.size(), 40u);
  EXPECT_EQ(positions_of(o), border);
  EXPECT_EQ(o.triangle_count(), 38u);
  EXPECT_EQ(r.locked_vertices, 40u);
  double area = 0;
  for (const Triangle& t : o.groups[0].triangles) {
    const D3 n = face_normal(o, t);
    EXPECT_GT(n.z, 0);
    area += 0.5 * n.z;
  }
  EXPECT_NEAR(area, 1.0, 1e-6);
}

/// A sheet folded at a right angle: parameter s in [-1, 1] (20 columns) and
/// y in [0, 1] (10 rows); (s, y, 0) for s >= 0 and (0, y, -s) for s < 0.
/// Triangles with s >= 0 get mask `flat_mask`, the others `wall_mask`.
Object folded_sheet(uint32_t flat_mask, uint32_t wall_mask) {
  Object o;
  o.name = "Fold";
  const int ns = 20, ny = 10;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= ns; ++i) {
      const int s10 = i - 10; // s * 10
      const float y = float(j) / float(ny);
      if (s10 >= 0)
        o.positions.push_back({float(s10) / 10.f, y, 0.f});
      else
        o.positions.push_back({0.f, y, float(-s10) / 10.f});
    }
  Group& g = o.groups.emplace_back();
  auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (ns + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < ns; ++i) {
      const uint32_t m = i >= 10 ? flat_mask : wall_mask;
      g.triangles.push_back(tri(at(i, j), at(i + 1, j), at(i + 1, j + 1), m));
      g.triangles.push_back(tri(at(i, j), at(i + 1, j + 1), at(i, j + 1), m));
    }
  return o;
}

void expect_folded_sheet_minimal(const Document& doc) {
  // Two planar rectangles (z = 0: x in [0, 1]; x = 0: z in [0, 1]) sharing
  // the fold line x = z = 0: 6 corners, 2 triangles each, area 1 each.
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.triangle_count(), 4u);
  const std::set<P> corners = {{1.f, 0.f, 0.f}, {1.f, 1.f, 0.f}, {0.f, 0.f, 0.f},
                               {0.f, 1.f, 0.f}, {0.f, 0.f, 1.f}, {0.f, 1.f, 1.f}};
  EXPECT_EQ(positions_of(o), corners);
  int flat = 0, wall = 0;
  double flat_area = 0, wall_area = 0;
  for (const Triangle& t : o.groups[0].triangles) {
    bool in_flat = true, in_wall = true;
    for (uint32_t v : t.v) {
      in_flat = in_flat && o.positions[v].z == 0;
      in_wall = in_wall && o.positions[v].x == 0;
    }
    const D3 n = face_normal(o, t);
    EXPECT_TRUE(in_flat != in_wall) << "a triangle across the fold";
    if (in_flat) {
      ++flat;
      EXPECT_GT(n.z, 0);
      flat_area += 0.5 * length(n);
    } else if (in_wall) {
      ++wall;
      EXPECT_GT(n.x, 0);
      wall_area += 0.5 * length(n);
    }
  }
  EXPECT_EQ(flat, 2);
  EXPECT_EQ(wall, 2);
  EXPECT_NEAR(flat_area, 1.0, 1e-6);
  EXPECT_NEAR(wall_area, 1.0, 1e-6);
}

TEST(Simplify, FoldedGridAlongASmoothingBorderKeepsTwoTrianglesPerPlane) {
  // 400 triangles, ratio 0.01 -> 4. The fold is a smoothing border (masks
  // 1 and 2 share no bit): a feature line whose ends (on the open border)
  // have 3 feature edges and are locked.
  Document doc = one_object_doc(folded_sheet(1, 2));
  ASSERT_EQ(check_document(doc), "");
  const SimplifyReport r = run(doc, with_ratio(0.01));
  EXPECT_EQ(r.target, 4u);
  expect_folded_sheet_minimal(doc);
}

TEST(Simplify, FoldedGridWithOneSmoothingGroupKeepsTheCrease) {
  // The same sheet with one mask: the fold is only a geometric crease,
  // whose plane quadrics (z = 0 and x = 0) make any move off it costly.
  Document doc = one_object_doc(folded_sheet(1, 1));
  const SimplifyReport r = run(doc, with_ratio(0.01));
  EXPECT_EQ(r.target, 4u);
  expect_folded_sheet_minimal(doc);
}

TEST(Simplify, FlatShadedPlanesSimplifyAsSmoothOnes) {
  // Every mask 0 (3ds Max with smoothing off): each face is flat-shaded, so
  // an edge between two faces shows only where they are not coplanar. The
  // two planes of the sheet render the same at 4 triangles; the fold stays.
  Document doc = one_object_doc(folded_sheet(0, 0));
  ASSERT_TRUE(doc.smoothing_groups_enabled);
  const SimplifyReport r = run(doc, with_ratio(0.01));
  EXPECT_EQ(r.target, 4u);
  expect_folded_sheet_minimal(doc);
  for (const Triangle& t : doc.objects[0].groups[0].triangles)
    EXPECT_EQ(t.smoothing, 0u);
}

TEST(Simplify, EdgesBetweenFlatFacesAreGeometryNotShadingBorders) {
  // A faceted sphere, every mask 0 (flat-shaded): each face's normal follows
  // its plane, and so will each face of the result, so an edge between two
  // flat faces carries no shading of its own (its dihedral angle is in the
  // quadrics). It simplifies as the smooth sphere does, and stays flat.
  Object o = sphere_object(16, 8, 0.0);
  for (Triangle& t : o.groups[0].triangles)
    t.smoothing = 0;
  Document doc = one_object_doc(o);
  const size_t before = doc.triangle_count();
  const SimplifyReport r = run(doc, with_ratio(0.25));
  EXPECT_GT(r.collapses, 0u);
  EXPECT_LE(doc.triangle_count(), before / 4 + 1);
  EXPECT_EQ(r.smoothing_edges, 0u);
  EXPECT_EQ(r.limit, "") << "the target was reached";
  for (const Triangle& t : doc.objects[0].groups[0].triangles)
    EXPECT_EQ(t.smoothing, 0u);
}

TEST(Simplify, ABorderBetweenFlatAndSmoothFacesStaysAFeatureLine) {
  // A flat 10 x 10 grid, the left half (x < 0.5) mask 0 (flat), the right
  // half mask 1 (smooth): they shade apart, so x = 0.5 is a feature line as
  // between two smoothing groups (SmoothingBorderInAPlaneIsAFeatureLine).
  Document doc = one_object_doc(grid_object(10, 10));
  for (Triangle& t : doc.objects[0].groups[0].triangles) {
    float x = 0;
    for (uint32_t v : t.v)
      x += doc.objects[0].positions[v].x / 3;
    t.smoothing = x < 0.5f ? 0u : 1u;
  }
  SimplifyOptions options;
  options.ratio = 0;
  options.target_triangles = 1;
  options.max_error = 0.01;
  const SimplifyReport r = run(doc, options);
  EXPECT_EQ(doc.triangle_count(), 4u);
  EXPECT_EQ(r.smoothing_edges, 10u) << "the ten grid edges on x = 0.5";
}

TEST(Simplify, SquareCornersCostErrorSoMaxErrorKeepsThem) {
  // With target_triangles 1 only the error can stop before the square loses
  // a corner: every collapse in the plane and along the straight borders
  // costs nothing, while moving a corner onto a neighbour on one border
  // moves it off the other border's line (its constraint plane), by at
  // least a tenth of the side, far beyond 1% of the diagonal.
  Document doc = one_object_doc(grid_object(10, 10));
  SimplifyOptions options;
  options.ratio = 0;
  options.target_triangles = 1;
  options.max_error = 0.01;
  const SimplifyReport r = run(doc, options);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.triangle_count(), 2u);
  const std::set<P> corners = {{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, {1.f, 1.f, 0.f}};
  EXPECT_EQ(positions_of(o), corners);
  EXPECT_LE(r.quadric_error, 0.01);
}

TEST(Simplify, SmoothingBorderInAPlaneIsAFeatureLine) {
  // A flat 10 x 10 grid, the left half (x < 0.5) mask 1, the right half
  // mask 2: the line x = 0.5 is a smoothing border. Its ends meet the open
  // border (3 feature edges: locked); inside, it is straight. The least it
  // can be is two rectangles of 2 triangles each, with 6 corners.
  auto make = [] {
    Document doc = one_object_doc(grid_object(10, 10));
    for (Triangle& t : doc.objects[0].groups[0].triangles) {
      float x = 0;
      for (uint32_t v : t.v)
        x += doc.objects[0].positions[v].x / 3;
      t.smoothing = x < 0.5f ? 1u : 2u;
    }
    return doc;
  };
  SimplifyOptions options;
  options.ratio = 0;
  options.target_triangles = 1;
  options.max_error = 0.01; // keeps the square's corners (see above)
  {
    Document doc = make();
    run(doc, options);
    const Object& o = doc.objects[0];
    EXPECT_EQ(o.triangle_count(), 4u);
    const std::set<P> corners = {{0.f, 0.f, 0.f}, {0.5f, 0.f, 0.f}, {1.f, 0.f, 0.f},
                                 {0.f, 1.f, 0.f}, {0.5f, 1.f, 0.f}, {1.f, 1.f, 0.f}};
    EXPECT_EQ(positions_of(o), corners);
    for (const Triangle& t : o.groups[0].triangles) {
      const D3 c = centroid(o, t);
      EXPECT_EQ(t.smoothing, c.x < 0.5 ? 1u : 2u);
      EXPECT_GT(face_normal(o, t).z, 0);
    }
  }
  // Without keep_smoothing, or without SmGEnabled, the line is no feature:
  // the square is 2 triangles.
  for (int variant = 0; variant < 2; ++variant) {
    SCOPED_TRACE(variant == 0 ? "keep_smoothing false" : "SmGEnabled off");
    Document doc = make();
    SimplifyOptions o = options;
    if (variant == 0) o.keep_smoothing = false;
    if (variant == 1) doc.smoothing_groups_enabled = false;
    run(doc, o);
    EXPECT_EQ(doc.triangle_count(), 2u);
  }
}

// ---- smoothing groups --------------------------------------------------------------

// Unit cube: vertex v = x + 2y + 4z; faces wound outwards, order
// -Z, +Z, -Y, +Y, -X, +X (face f is the plane coordinate 2 - f / 2 = f % 2).
const uint32_t kCubeFaces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                   {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

/// The cube, face f with mask 1 << f; `presplit`: every face its own 4
/// vertices (24), as exporters write hard edges.
Document six_group_cube(bool presplit) {
  Object o;
  o.name = "Cube";
  auto corner = [](uint32_t v) { return Vec3{float(v & 1), float((v >> 1) & 1), float((v >> 2) & 1)}; };
  if (!presplit)
    for (uint32_t v = 0; v < 8; ++v)
      o.positions.push_back(corner(v));
  Group& g = o.groups.emplace_back();
  for (int f = 0; f < 6; ++f) {
    uint32_t q[4];
    for (int k = 0; k < 4; ++k) {
      if (presplit) {
        q[k] = static_cast<uint32_t>(o.positions.size());
        o.positions.push_back(corner(kCubeFaces[f][k]));
      } else {
        q[k] = kCubeFaces[f][k];
      }
    }
    g.triangles.push_back(tri(q[0], q[1], q[2], 1u << f));
    g.triangles.push_back(tri(q[0], q[2], q[3], 1u << f));
  }
  return one_object_doc(std::move(o));
}

TEST(Simplify, ATargetMissedByMoreThanATenthSaysWhatHeldIt) {
  // The cube with six smoothing groups keeps its 12 triangles whatever the
  // target (every edge is a smoothing border): the report says so and names
  // the parameter that releases it.
  Document doc = six_group_cube(false);
  const SimplifyReport r = run(doc, with_ratio(0.25));
  EXPECT_EQ(doc.triangle_count(), 12u);
  EXPECT_EQ(r.smoothing_edges, 12u) << "the cube's 12 edges; each face's diagonal lies inside its group";
  EXPECT_NE(r.limit.find("smoothing-border edges (keep_smoothing=false releases them)"), std::string::npos)
      << r.limit;
  // With max_error as the stop, the limit names max_error instead.
  Document bump = one_object_doc(sphere_object(16, 8, 0.0));
  SimplifyOptions tight = with_ratio(0.05);
  tight.max_error = 1e-6;
  const SimplifyReport t = run(bump, tight);
  EXPECT_NE(t.limit.find("max_error"), std::string::npos) << t.limit;
}

TEST(Simplify, CubeWithSixSmoothingGroupsKeepsItsCorners) {
  // Each corner meets 3 smoothing borders (3 feature edges): locked. No
  // vertex can move, so nothing collapses, whatever the target.
  std::set<P> corners;
  for (uint32_t v = 0; v < 8; ++v)
    corners.insert({float(v & 1), float((v >> 1) & 1), float((v >> 2) & 1)});
  for (bool presplit : {false, true})
    for (int variant = 0; variant < 3; ++variant) {
      SCOPED_TRACE(std::string(presplit ? "24 vertices" : "8 vertices") + ", variant " +
                   std::to_string(variant));
      Document doc = six_group_cube(presplit);
      ASSERT_EQ(check_document(doc), "");
      SimplifyOptions options;
      if (variant == 0) options.ratio = 0.5;
      if (variant == 1) options.ratio = 0.1;
      if (variant == 2) {
        options.ratio = 0;
        options.target_triangles = 1;
      }
      const SimplifyReport r = run(doc, options);
      const Object& o = doc.objects[0];
      EXPECT_EQ(o.triangle_count(), 12u);
      // V_List minimal: the 24 split corners are 8 positions.
      EXPECT_EQ(o.positions.size(), 8u);
      EXPECT_EQ(positions_of(o), corners);
      EXPECT_EQ(r.locked_vertices, 8u);
      EXPECT_EQ(r.collapses, 0u);
      // Each face keeps its two triangles, its mask and its outward winding.
      int per_face[6] = {};
      for (const Triangle& t : o.groups[0].triangles) {
        int f = 0;
        while (f < 6 && t.smoothing != (1u << f))
          ++f;
        ASSERT_LT(f, 6) << "mask " << t.smoothing;
        ++per_face[f];
        const int axis = 2 - f / 2;
        const float side = float(f % 2);
        const D3 n = face_normal(o, t);
        const double ncomp[3] = {n.x, n.y, n.z};
        for (uint32_t v : t.v) {
          const float c[3] = {o.positions[v].x, o.positions[v].y, o.positions[v].z};
          EXPECT_EQ(c[axis], side);
        }
        EXPECT_GT(side == 1 ? ncomp[axis] : -ncomp[axis], 0);
      }
      for (int f = 0; f < 6; ++f)
        EXPECT_EQ(per_face[f], 2) << "face " << f;
    }
}

// ---- UV seams -------------------------------------------------------------------

constexpr int kCylN = 48, kCylM = 6;

/// An open cylinder (radius 1, z in [0, 1]): kCylN columns, kCylM rows,
/// outward winding, one smoothing group. Layer 0 (Tx): u = theta / 2 pi,
/// v = z, seam at theta = 0, pre-split (column kCylN repeats column 0's
/// positions; TI equal to I). Layer 1 (TS): u = (theta - pi) / 2 pi mod 1,
/// v = 0.25 + 0.5 z, seam at theta = pi (column kCylN / 2), in its own
/// texture vertices.
Document seamed_cylinder() {
  Document doc;
  doc.header = Header::Mesh;
  doc.materials.push_back(textured(0));
  Object& o = doc.objects.emplace_back();
  o.name = "Cylinder";
  o.material_id = 0;
  auto at = [](int j, int i) { return static_cast<uint32_t>(j * (kCylM + 1) + i); };
  for (int j = 0; j <= kCylN; ++j)
    for (int i = 0; i <= kCylM; ++i) {
      const int jj = j % kCylN;
      const double theta = 2 * kPi * jj / kCylN;
      float x = float(std::cos(theta)), y = float(std::sin(theta));
      if (jj == kCylN / 2) y = 0; // exactly on the x axis
      o.positions.push_back({x, y, float(i) / float(kCylM)});
      o.tex_coords.push_back({float(j) / float(kCylN), float(i) / float(kCylM)});
    }
  auto layer1 = [&](int j, int i, bool right_side) {
    const int k = (j - kCylN / 2 + kCylN) % kCylN;
    const float u = (k == 0 && right_side) ? 1.0f : float(k) / float(kCylN);
    const Vec2 uv{u, 0.25f + 0.5f * float(i) / float(kCylM)};
    for (size_t t = o.positions.size(); t < o.tex_coords.size(); ++t)
      if (o.tex_coords[t].x == uv.x && o.tex_coords[t].y == uv.y) return static_cast<uint32_t>(t);
    o.tex_coords.push_back(uv);
    return static_cast<uint32_t>(o.tex_coords.size() - 1);
  };
  Group& g = o.groups.emplace_back();
  for (int j = 0; j < kCylN; ++j)
    for (int i = 0; i < kCylM; ++i) {
      // corners (j, i) (j+1, i) (j+1, i+1) and (j, i) (j+1, i+1) (j, i+1);
      // the corners in column j + 1 are on the face's right side.
      const uint32_t a = at(j, i), b = at(j + 1, i), c = at(j + 1, i + 1), d = at(j, i + 1);
      g.triangles.push_back(tri(a, b, c, 1));
      g.tex[0].push_back({a, b, c});
      g.tex[1].push_back({layer1(j, i, false), layer1(j + 1, i, true), layer1(j + 1, i + 1, true)});
      g.triangles.push_back(tri(a, c, d, 1));
      g.tex[0].push_back({a, c, d});
      g.tex[1].push_back({layer1(j, i, false), layer1(j + 1, i + 1, true), layer1(j, i + 1, false)});
    }
  return doc;
}

TEST(Simplify, UvSeamsOfBothLayersStayOnTheirSides) {
  Document doc = seamed_cylinder();
  ASSERT_EQ(check_document(doc), "");
  {
    const Object& o = doc.objects[0];
    const std::array<int, 2> layer = layers_of(doc, o, o.groups[0]);
    ASSERT_EQ(layer[0], 0);
    ASSERT_EQ(layer[1], 1);
  }
  // The seams' input positions.
  std::set<P> seam0, seam1;
  for (const Vec3& p : doc.objects[0].positions) {
    if (p.y == 0 && p.x > 0) seam0.insert(key(p));
    if (p.y == 0 && p.x < 0) seam1.insert(key(p));
  }
  ASSERT_EQ(seam0.size(), size_t(kCylM + 1));
  ASSERT_EQ(seam1.size(), size_t(kCylM + 1));

  const size_t before = doc.triangle_count();
  const SimplifyReport r = run(doc, with_ratio(0.25));
  const Object& o = doc.objects[0];
  const Group& g = o.groups[0];
  EXPECT_LE(o.triangle_count(), r.target);
  EXPECT_LT(o.triangle_count(), before / 2);
  ASSERT_EQ(g.tex_stream_count(), 2);
  const std::array<int, 2> layer = layers_of(doc, o, g);
  ASSERT_EQ(layer[0], 0);
  ASSERT_EQ(layer[1], 1);
  const size_t s0 = layer[0] == 0 ? 0 : 1, s1 = 1 - s0;

  std::set<P> out_positions = positions_of(o);
  // The seams' ends meet the open borders: 3 feature edges, locked; a
  // locked vertex never moves, so it is still there.
  for (float z : {0.f, 1.f}) {
    EXPECT_TRUE(out_positions.count({1.f, 0.f, z})) << "seam 0 end at z = " << z;
    EXPECT_TRUE(out_positions.count({-1.f, 0.f, z})) << "seam 1 end at z = " << z;
  }

  for (size_t t = 0; t < g.triangles.size(); ++t) {
    const Triangle& tr = g.triangles[t];
    const D3 c = centroid(o, tr);
    double theta_c = std::atan2(c.y, c.x);
    if (theta_c < 0) theta_c += 2 * kPi;
    float u0min = 2, u0max = -1, u1min = 2, u1max = -1;
    for (size_t k = 0; k < 3; ++k) {
      const Vec3& p = o.positions[tr.v[k]];
      const Vec2 uv0 = o.tex_coords[g.tex[s0][t][k]];
      const Vec2 uv1 = o.tex_coords[g.tex[s1][t][k]];
      u0min = std::min(u0min, uv0.x);
      u0max = std::max(u0max, uv0.x);
      u1min = std::min(u1min, uv1.x);
      u1max = std::max(u1max, uv1.x);
      // At a seam position, the corner has the UV of its triangle's side.
      if (seam0.count(key(p))) {
        EXPECT_EQ(uv0.x, theta_c < kPi ? 0.0f : 1.0f) << "layer 0 at the seam, triangle " << t;
        EXPECT_EQ(uv0.y, p.z);
      }
      if (seam1.count(key(p))) {
        EXPECT_EQ(uv1.x, theta_c < kPi ? 1.0f : 0.0f) << "layer 1 at the seam, triangle " << t;
        EXPECT_EQ(uv1.y, 0.25f + 0.5f * p.z);
      }
      // A seam wedge (u exactly 0 or 1 on its layer) never leaves the seam
      // line, and moves only onto a neighbour on it: an input seam position.
      if (uv0.x == 0 || uv0.x == 1) {
        EXPECT_TRUE(seam0.count(key(p))) << p.x << " " << p.y << " " << p.z;
      }
      if (uv1.x == 0 || uv1.x == 1) {
        EXPECT_TRUE(seam1.count(key(p))) << p.x << " " << p.y << " " << p.z;
      }
      // Elsewhere the UVs still follow the surface: u is the angle, v the
      // height (the vertices stay on the cylinder's lines or between them).
      double theta = std::atan2(double(p.y), double(p.x));
      if (theta < 0) theta += 2 * kPi;
      if (!seam0.count(key(p))) {
        EXPECT_NEAR(uv0.x, theta / (2 * kPi), 0.25 / kCylN) << "triangle " << t;
        double u1 = theta / (2 * kPi) - 0.5;
        if (u1 < 0) u1 += 1;
        if (!seam1.count(key(p))) {
          EXPECT_NEAR(uv1.x, u1, 0.25 / kCylN) << "triangle " << t;
        }
      }
      EXPECT_NEAR(uv0.y, p.z, 1e-4);
      EXPECT_NEAR(uv1.y, 0.25 + 0.5 * p.z, 1e-4);
    }
    // No triangle spans a seam (from u near 0 to u near 1).
    EXPECT_LT(u0max - u0min, 0.5f) << "layer 0, triangle " << t;
    EXPECT_LT(u1max - u1min, 0.5f) << "layer 1, triangle " << t;
    // Outward.
    const D3 n = face_normal(o, tr);
    EXPECT_GT(n.x * c.x + n.y * c.y, 0) << "triangle " << t;
  }
}

// ---- Full animation -------------------------------------------------------------

TEST(Simplify, FullAnimationKeepsEveryFrame) {
  // A 16 x 16 grid (512 triangles) flat in frame 0, a different height
  // field in each later frame (positions differ only in z, slopes below 1).
  Document doc = one_object_doc(grid_object(16, 16));
  doc.header = Header::MeshMultiframe;
  doc.animation_mode = AnimationMode::Full;
  doc.frame_count = 4;
  doc.frame_labels = {0, 1, 2, 3};
  Object& o = doc.objects[0];
  for (int f = 1; f < 4; ++f) {
    std::vector<Vec3> p = o.positions;
    for (Vec3& v : p) {
      const double x = v.x, y = v.y;
      if (f == 1) v.z = float(0.15 * std::sin(kPi * x) * std::sin(kPi * y));
      if (f == 2) v.z = float(0.1 * std::sin(2 * kPi * x));
      if (f == 3) v.z = float(0.1 * std::cos(2 * kPi * y) * x);
    }
    o.frame_positions.push_back(std::move(p));
  }
  ASSERT_EQ(check_document(doc), "");
  const SimplifyReport r = run(doc, with_ratio(0.25));
  EXPECT_EQ(r.target, 128u);
  const Object& out = doc.objects[0];
  EXPECT_EQ(doc.animation_mode, AnimationMode::Full);
  EXPECT_EQ(doc.frame_labels, (std::vector<int32_t>{0, 1, 2, 3}));
  ASSERT_EQ(out.frame_positions.size(), 3u);
  for (const std::vector<Vec3>& frame : out.frame_positions)
    EXPECT_EQ(frame.size(), out.positions.size());
  // The target is reached (a collapse removes 1 or 2 triangles).
  EXPECT_LE(out.triangle_count(), 128u);
  EXPECT_GE(out.triangle_count(), 126u);
  // One triangle list for all frames; in every frame each triangle still
  // faces +z (its xy projection keeps its orientation: no flip in any frame).
  for (size_t f = 0; f < 4; ++f)
    for (const Triangle& t : out.groups[0].triangles)
      EXPECT_GT(face_normal(out, t, f).z, 0) << "frame " << f;
}

TEST(Simplify, MaxErrorMeansTheSameWhateverTheFrameCount) {
  // The same curved sheet as 1 frame and as a Full animation of 4 equal
  // frames: per frame the errors are equal, so a max_error (a distance)
  // must stop both at the same place, and report the same error.
  auto sheet = [] {
    Object o = grid_object(16, 16);
    for (Vec3& v : o.positions)
      v.z = float(0.2 * std::sin(kPi * v.x) * std::sin(kPi * v.y));
    return o;
  };
  Document one = one_object_doc(sheet());
  Document four = one_object_doc(sheet());
  four.header = Header::MeshMultiframe;
  four.animation_mode = AnimationMode::Full;
  four.frame_count = 4;
  four.frame_labels = {0, 1, 2, 3};
  for (int f = 1; f < 4; ++f)
    four.objects[0].frame_positions.push_back(four.objects[0].positions);
  ASSERT_EQ(check_document(four), "");
  SimplifyOptions options;
  options.ratio = 0;
  options.max_error = 0.004;
  const SimplifyReport r1 = run(one, options);
  const SimplifyReport r4 = run(four, options);
  EXPECT_LT(one.triangle_count(), 512u) << "the limit must allow some collapses";
  EXPECT_GT(one.triangle_count(), 2u) << "and stop some";
  EXPECT_EQ(four.triangle_count(), one.triangle_count());
  EXPECT_NEAR(r4.quadric_error, r1.quadric_error, 1e-6);
  EXPECT_LE(r4.quadric_error, options.max_error);
}

TEST(Simplify, AFullSceneOfTwoObjectsKeepsFourFramesInBoth) {
  // Two grids, each moving differently over 4 frames, simplified in one
  // scene call: both keep 4 frames of equal size and one topology.
  Document doc;
  doc.header = Header::MeshMultiframe;
  doc.animation_mode = AnimationMode::Full;
  doc.frame_count = 4;
  doc.frame_labels = {0, 1, 2, 3};
  for (int k = 0; k < 2; ++k) {
    Object o = grid_object(12, 12, 1, 1, float(2 * k), 0);
    o.id = k;
    o.name = "Grid" + std::to_string(k);
    for (int f = 1; f < 4; ++f) {
      std::vector<Vec3> p = o.positions;
      for (Vec3& v : p)
        v.z = float(0.1 * f * std::sin(kPi * (v.x - 2 * k)) * (k == 0 ? 1.0 : std::cos(kPi * v.y)));
      o.frame_positions.push_back(std::move(p));
    }
    doc.objects.push_back(std::move(o));
  }
  ASSERT_EQ(check_document(doc), "");
  const SimplifyReport r = run(doc, with_ratio(0.25));
  EXPECT_EQ(r.objects_simplified, 2u);
  EXPECT_LE(doc.triangle_count(), r.target);
  for (const Object& o : doc.objects) {
    SCOPED_TRACE(o.name);
    ASSERT_EQ(o.frame_positions.size(), 3u);
    for (const std::vector<Vec3>& frame : o.frame_positions)
      EXPECT_EQ(frame.size(), o.positions.size());
    EXPECT_GE(o.triangle_count(), 2u);
    EXPECT_LT(o.triangle_count(), 288u);
    for (size_t f = 0; f < 4; ++f)
      for (const Triangle& t : o.groups[0].triangles)
        EXPECT_GT(face_normal(o, t, f).z, 0) << "frame " << f;
  }
}

TEST(Simplify, CharacterObjectsAreSimplifiedOneByOneAndKeepTheirFrames) {
  // A character's objects live in their own local frames: per object, each
  // to its share, with pivots, transforms and parents untouched.
  Document doc;
  doc.header = Header::Character;
  doc.animation_mode = AnimationMode::Keyframe;
  for (int k = 0; k < 2; ++k) {
    Object o = sphere_object(16, 9, 0.05, 0.0, {0, 0, 0}, uint32_t(k + 1));
    o.id = k;
    o.name = "Part" + std::to_string(k);
    o.parent = k - 1;
    o.pivot = std::array<float, 7>{float(k), 0, 0, 0, 0, 0, 1};
    o.mirror = 0;
    o.transform = std::array<float, 15>{1, 0, 0, 0, 1, 0, 0, 0, 1, float(3 * k), 0, 0, 1, 1, 1};
    doc.objects.push_back(std::move(o));
  }
  ASSERT_EQ(check_document(doc), "");
  const Document before = doc;
  SimplifyOptions options = with_ratio(0.5);
  options.scope = SimplifyScope::Scene; // asked for, but characters go per object
  run(doc, options);
  for (size_t k = 0; k < 2; ++k) {
    const Object &o = doc.objects[k], &b = before.objects[k];
    SCOPED_TRACE(o.name);
    EXPECT_EQ(o.pivot, b.pivot);
    EXPECT_EQ(o.transform, b.transform);
    EXPECT_EQ(o.parent, b.parent);
    // Each object its own half (both spheres are alike, but per object the
    // split cannot drift from one to the other).
    EXPECT_LE(o.triangle_count(), b.triangle_count() / 2);
    EXPECT_GE(o.triangle_count() + 1, b.triangle_count() / 2);
  }
}

TEST(Simplify, PerVertexColorsFollowTheirVertices) {
  // C_List with one color per vertex, a function of the position: every
  // output vertex that did not move keeps the color of its position, and
  // every color is one of the input's.
  // (jittered, so that no moved vertex lands exactly on another's position)
  Object o = grid_object(10, 10);
  for (size_t i = 0; i < o.positions.size(); ++i) {
    Vec3& v = o.positions[i];
    v.x += float(0.02 * (hash01(uint32_t(i), 1) - 0.5));
    v.y += float(0.02 * (hash01(uint32_t(i), 2) - 0.5));
    v.z = float(0.2 * v.x * v.x);
  }
  o.colors.emplace();
  for (const Vec3& v : o.positions)
    o.colors->push_back({v.x, v.y, 0.5f});
  std::map<P, Color> color_at;
  for (size_t i = 0; i < o.positions.size(); ++i)
    color_at[key(o.positions[i])] = (*o.colors)[i];
  Document doc = one_object_doc(o);
  ASSERT_EQ(check_document(doc), "");
  run(doc, with_ratio(0.3));
  const Object& out = doc.objects[0];
  ASSERT_TRUE(out.colors.has_value());
  ASSERT_EQ(out.colors->size(), out.positions.size());
  size_t unmoved = 0;
  for (size_t i = 0; i < out.positions.size(); ++i) {
    const Color& c = (*out.colors)[i];
    bool known = false;
    for (const auto& [p, col] : color_at)
      known = known || (col.r == c.r && col.g == c.g && col.b == c.b);
    EXPECT_TRUE(known) << "vertex " << i << " has a color no input vertex had";
    auto at = color_at.find(key(out.positions[i]));
    if (at == color_at.end()) continue;
    ++unmoved;
    EXPECT_EQ(at->second.r, c.r);
    EXPECT_EQ(at->second.g, c.g);
  }
  EXPECT_GT(unmoved, 4u);
}

// ---- UV islands -------------------------------------------------------------------

TEST(Simplify, ASmallUvIslandIsNeverCollapsedAway) {
  // An 8 x 8 grid mapped by position (u = x, v = y), except one quad in the
  // middle whose two triangles are an island of their own in the atlas
  // (u + 10): its outline is a seam loop of 4 edges. At the smallest
  // targets the loop may shrink to a triangle, never to nothing.
  Object o = grid_object(8, 8);
  const size_t island_quad = 3 * 8 + 4; // quad (4, 3)
  Group& g = o.groups[0];
  for (size_t t = 0; t < g.triangles.size(); ++t) {
    const bool island = t / 2 == island_quad;
    TexTriangle ti;
    for (size_t c = 0; c < 3; ++c) {
      const Vec3& p = o.positions[g.triangles[t].v[c]];
      ti[c] = static_cast<uint32_t>(o.tex_coords.size());
      o.tex_coords.push_back({p.x + (island ? 10.f : 0.f), p.y});
    }
    g.tex[0].push_back(ti);
  }
  for (double ratio : {0.25, 0.05, 0.01}) {
    SCOPED_TRACE("ratio " + std::to_string(ratio));
    Document doc = one_object_doc(o);
    ASSERT_EQ(check_document(doc), "");
    run(doc, with_ratio(ratio));
    const Object& out = doc.objects[0];
    size_t island_triangles = 0;
    for (size_t t = 0; t < out.groups[0].triangles.size(); ++t) {
      int on_island = 0;
      for (uint32_t ti : out.groups[0].tex[0][t])
        on_island += out.tex_coords[ti].x >= 5.f;
      EXPECT_TRUE(on_island == 0 || on_island == 3) << "a triangle straddles the island's seam";
      island_triangles += on_island == 3;
    }
    EXPECT_GE(island_triangles, 1u);
  }
}

// ---- pathological valence -----------------------------------------------------------

TEST(Simplify, AHubOfThousandsOfTrianglesStaysAndTheRestSimplifies) {
  // A disk fan of 3000 triangles around one hub vertex, next to an 8 x 8
  // grid: the hub and its ring are locked (no quadratic search around it),
  // the grid still simplifies, the result is valid.
  Object o = grid_object(8, 8, 1, 1, 5, 0);
  const uint32_t hub = static_cast<uint32_t>(o.positions.size());
  o.positions.push_back({0, 0, 0});
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    o.positions.push_back({float(std::cos(a)), float(std::sin(a)), 0});
  }
  for (int i = 0; i < n; ++i)
    o.groups[0].triangles.push_back(tri(hub, hub + 1 + uint32_t(i), hub + 1 + uint32_t((i + 1) % n), 1));
  Document doc = one_object_doc(o);
  ASSERT_EQ(check_document(doc), "");
  SimplifyOptions options;
  options.ratio = 0;
  options.target_triangles = n + 64; // the grid's half, if the fan gives nothing
  const SimplifyReport r = run(doc, options);
  EXPECT_GE(r.locked_vertices, size_t(n) + 1);
  // (a collapse removes one or two triangles: the target may be undershot by one)
  EXPECT_LE(doc.triangle_count(), size_t(n) + 64);
  EXPECT_GE(doc.triangle_count(), size_t(n) + 63);
  EXPECT_TRUE(positions_of(doc.objects[0]).count(key(Vec3{0, 0, 0})));
  size_t grid_triangles = 0;
  for (const Triangle& t : doc.objects[0].groups[0].triangles)
    grid_triangles += doc.objects[0].positions[t.v[0]].x >= 5.f;
  EXPECT_GE(grid_triangles, 63u);
  EXPECT_LE(grid_triangles, 64u);
}

// ---- sub-materials ----------------------------------------------------------------

/// A unit box, each face an n x n grid of its own vertices (shared positions
/// along the box's edges), one group per face (id f, sub-material f of a
/// 6-sub multi-material), one smoothing group. Face f: axis f / 2, side f % 2.
Document multi_material_box(int n) {
  Document doc;
  doc.header = Header::Mesh;
  Material multi;
  multi.id = 0;
  multi.name = "Multi";
  multi.class_name = "Multi";
  multi.sub_materials.emplace();
  for (int s = 0; s < 6; ++s) {
    Material sub;
    sub.id = s;
    sub.name = "Face" + std::to_string(s);
    sub.class_name = "Standard";
    multi.sub_materials->push_back(sub);
  }
  doc.materials.push_back(multi);
  Object& o = doc.objects.emplace_back();
  o.name = "Box";
  o.material_id = 0;
  for (int f = 0; f < 6; ++f) {
    const int axis = f / 2, side = f % 2;
    // u, v with u x v = the outward normal.
    int ua = (axis + 1) % 3, va = (axis + 2) % 3;
    if (side == 0) std::swap(ua, va);
    const uint32_t base = static_cast<uint32_t>(o.positions.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        float c[3];
        c[axis] = float(side);
        c[ua] = float(i) / float(n);
        c[va] = float(j) / float(n);
        o.positions.push_back({c[0], c[1], c[2]});
      }
    Group& g = o.groups.emplace_back();
    g.id = f;
    auto at = [&](int i, int j) { return base + static_cast<uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        g.triangles.push_back(tri(at(i, j), at(i + 1, j), at(i + 1, j + 1), 1));
        g.triangles.push_back(tri(at(i, j), at(i + 1, j + 1), at(i, j + 1), 1));
      }
  }
  return doc;
}

void expect_groups_on_their_faces(const Document& doc) {
  const Object& o = doc.objects[0];
  ASSERT_EQ(o.groups.size(), 6u);
  for (size_t gi = 0; gi < 6; ++gi) {
    const Group& g = o.groups[gi];
    EXPECT_EQ(g.id, int(gi));
    EXPECT_GE(g.triangles.size(), 2u) << "group " << gi;
    const int axis = g.id / 2;
    const double side = g.id % 2;
    for (const Triangle& t : g.triangles) {
      const D3 c = centroid(o, t);
      const double cc[3] = {c.x, c.y, c.z};
      EXPECT_NEAR(cc[axis], side, 1e-5) << "group " << gi;
      const D3 n = face_normal(o, t);
      const double nn[3] = {n.x, n.y, n.z};
      EXPECT_GT(side == 1 ? nn[axis] : -nn[axis], 0) << "group " << gi;
    }
  }
}

TEST(Simplify, MultiMaterialBoxKeepsEveryGroupOnItsFace) {
  // 6 faces x 4 x 4 quads = 192 triangles; group borders (the box's edges)
  // are feature lines, the box's corners (3 of them) locked.
  for (double ratio : {0.5, 0.1}) {
    SCOPED_TRACE("ratio " + std::to_string(ratio));
    Document doc = multi_material_box(4);
    ASSERT_EQ(check_document(doc), "");
    const SimplifyReport r = run(doc, with_ratio(ratio));
    EXPECT_LE(doc.triangle_count(), r.target);
    EXPECT_GE(doc.triangle_count() + 1, r.target);
    EXPECT_EQ(doc.objects[0].material_id, 0);
    expect_groups_on_their_faces(doc);
  }
}

TEST(Simplify, MultiMaterialBoxAtTheSmallestTargetIsTwoTrianglesPerFace) {
  // Every face is planar and its edges straight: the least a face can be
  // is its 4 corners, 2 triangles; the 8 box corners are all that remain.
  Document doc = multi_material_box(4);
  SimplifyOptions options;
  options.ratio = 0;
  options.target_triangles = 1;
  run(doc, options);
  EXPECT_EQ(doc.triangle_count(), 12u);
  EXPECT_EQ(doc.objects[0].positions.size(), 8u);
  expect_groups_on_their_faces(doc);
  for (const Group& g : doc.objects[0].groups)
    EXPECT_EQ(g.triangles.size(), 2u) << "group " << g.id;
}

// ---- no flips ---------------------------------------------------------------------

TEST(Simplify, NoTriangleFlipsOnANoisySphere) {
  // 50 slices x 51 stacks: 2 * 50 * 50 = 5000 triangles, radius 1 +- 0.005.
  // The input faces outwards everywhere (its normals within a few degrees
  // of the radial direction); an output triangle facing inwards would be a
  // flip.
  for (double ratio : {0.5, 0.1, 0.02}) {
    SCOPED_TRACE("ratio " + std::to_string(ratio));
    Document doc = one_object_doc(sphere_object(50, 51, 0.01));
    ASSERT_EQ(doc.triangle_count(), 5000u);
    const SimplifyReport r = run(doc, with_ratio(ratio));
    EXPECT_EQ(r.target, size_t(std::llround(5000 * ratio)));
    EXPECT_LE(doc.triangle_count(), r.target);
    EXPECT_GE(doc.triangle_count() + 2, r.target);
    const Object& o = doc.objects[0];
    for (const Triangle& t : o.groups[0].triangles) {
      const D3 c = centroid(o, t);
      const D3 n = face_normal(o, t);
      EXPECT_GT(dot(n, c) / (length(n) * length(c)), 0.0);
    }
    // Still a closed surface: every edge in exactly two triangles, once in
    // each direction.
    std::set<std::pair<uint32_t, uint32_t>> edges;
    for (const Triangle& t : o.groups[0].triangles)
      for (int k = 0; k < 3; ++k)
        EXPECT_TRUE(edges.insert({t.v[k], t.v[(k + 1) % 3]}).second);
    for (const auto& e : edges)
      EXPECT_TRUE(edges.count({e.second, e.first})) << e.first << " " << e.second;
    // Euler: a closed genus-0 surface has V - E + F = 2.
    EXPECT_EQ(long(o.positions.size()) - long(edges.size() / 2) + long(o.triangle_count()), 2);
  }
}

TEST(Simplify, ClosedSurfaceStaysAClosedManifoldAtTheSmallestTarget) {
  // target 1 on a closed sphere: nothing but validity stops it. The
  // smallest closed manifold surface is a tetrahedron (4 triangles); every
  // collapse keeps the surface manifold (link condition), so the result is
  // closed, each directed edge once with its opposite, V - E + F = 2.
  for (double noise : {0.0, 0.05}) {
    SCOPED_TRACE("noise " + std::to_string(noise));
    Document doc = one_object_doc(sphere_object(24, 25, noise));
    SimplifyOptions options;
    options.ratio = 0;
    options.target_triangles = 1;
    run(doc, options);
    const Object& o = doc.objects[0];
    EXPECT_GE(o.triangle_count(), 4u);
    std::set<std::pair<uint32_t, uint32_t>> edges;
    for (const Triangle& t : o.groups[0].triangles)
      for (int k = 0; k < 3; ++k)
        EXPECT_TRUE(edges.insert({t.v[k], t.v[(k + 1) % 3]}).second);
    for (const auto& e : edges)
      EXPECT_TRUE(edges.count({e.second, e.first})) << e.first << " " << e.second;
    EXPECT_EQ(long(o.positions.size()) - long(edges.size() / 2) + long(o.triangle_count()), 2);
    for (const Triangle& t : o.groups[0].triangles)
      EXPECT_GT(dot(face_normal(o, t), centroid(o, t)), 0);
  }
}

TEST(Simplify, TorusKeepsItsGenus) {
  // Collapses that keep the link condition keep the topology: a torus
  // (major radius 1, minor 0.3, 24 x 8 quads = 384 triangles) stays a
  // closed surface of genus 1, V - E + F = 0, however low the target.
  for (int minor : {8, 3}) {
    SCOPED_TRACE("minor segments " + std::to_string(minor));
    Object o;
    o.name = "Torus";
    const int major = 24;
    for (int i = 0; i < major; ++i)
      for (int j = 0; j < minor; ++j) {
        const double a = 2 * kPi * i / major, b = 2 * kPi * j / minor;
        const double r = 1 + 0.3 * std::cos(b);
        o.positions.push_back({float(r * std::cos(a)), float(r * std::sin(a)), float(0.3 * std::sin(b))});
      }
    auto at = [&](int i, int j) { return static_cast<uint32_t>((i % major) * minor + (j % minor)); };
    Group& g = o.groups.emplace_back();
    for (int i = 0; i < major; ++i)
      for (int j = 0; j < minor; ++j) {
        g.triangles.push_back(tri(at(i, j), at(i + 1, j), at(i + 1, j + 1), 1));
        g.triangles.push_back(tri(at(i, j), at(i + 1, j + 1), at(i, j + 1), 1));
      }
    Document doc = one_object_doc(std::move(o));
    ASSERT_EQ(check_document(doc), "");
    SimplifyOptions options;
    options.ratio = 0;
    options.target_triangles = 1;
    run(doc, options);
    const Object& out = doc.objects[0];
    std::set<std::pair<uint32_t, uint32_t>> edges;
    for (const Triangle& t : out.groups[0].triangles)
      for (int k = 0; k < 3; ++k)
        EXPECT_TRUE(edges.insert({t.v[k], t.v[(k + 1) % 3]}).second);
    for (const auto& e : edges)
      EXPECT_TRUE(edges.count({e.second, e.first})) << e.first << " " << e.second;
    EXPECT_EQ(long(out.positions.size()) - long(edges.size() / 2) + long(out.triangle_count()), 0);
  }
}

// ---- stops: max_error ----------------------------------------------------------------

TEST(Simplify, MaxErrorLimitsTheReportedError) {
  // Only the error stops (ratio 0, no target). Without UVs the quadric
  // error is the geometric one.
  size_t previous = 0;
  for (double max_error : {0.0005, 0.002, 0.01}) {
    SCOPED_TRACE("max_error " + std::to_string(max_error));
    Document doc = one_object_doc(sphere_object(50, 51, 0.0));
    const double diagonal = aam::document_diagonal(doc);
    SimplifyOptions options;
    options.ratio = 0;
    options.max_error = max_error;
    const SimplifyReport r = run(doc, options);
    EXPECT_EQ(r.target, 0u);
    EXPECT_LE(r.quadric_error, max_error);
    EXPECT_LE(r.error, r.quadric_error * (1 + 1e-6));
    EXPECT_GT(r.collapses, 0u);
    EXPECT_LT(doc.triangle_count(), 5000u);
    EXPECT_GT(doc.triangle_count(), 20u); // a sphere is not 20 triangles within 1% of its diagonal
    // A larger limit allows at least as much.
    if (previous) {
      EXPECT_LE(doc.triangle_count(), previous);
    }
    previous = doc.triangle_count();
    // The diagonal the error is measured against: the input document's.
    EXPECT_EQ(r.diagonal, diagonal);
  }
}

// ---- scopes -----------------------------------------------------------------------

/// Object 0: a dense flat 40 x 40 grid (3200 triangles) at z = -2; object 1:
/// a bumpy sphere (40 slices x 41 stacks = 3200 triangles).
Document grid_and_sphere() {
  Document doc;
  doc.header = Header::Mesh;
  doc.objects.push_back(grid_object(40, 40, 4, 4, -2, -2, -2));
  Object s = sphere_object(40, 41, 0.02, 0.08, {0, 0, 0}, 5);
  s.id = 1;
  doc.objects.push_back(std::move(s));
  return doc;
}

TEST(Simplify, SceneScopeTakesFromTheCheapObject) {
  // One error order for the scene: the flat grid's collapses cost nothing,
  // the sphere's cost something, so the grid gives away more than its half.
  Document doc = grid_and_sphere();
  ASSERT_EQ(check_document(doc), "");
  ASSERT_EQ(doc.objects[0].triangle_count(), 3200u);
  ASSERT_EQ(doc.objects[1].triangle_count(), 3200u);
  SimplifyOptions options = with_ratio(0.5);
  options.scope = SimplifyScope::Scene;
  const SimplifyReport r = run(doc, options);
  EXPECT_EQ(r.target, 3200u);
  EXPECT_EQ(r.objects_simplified, 2u);
  EXPECT_LE(doc.triangle_count(), 3200u);
  EXPECT_LT(doc.objects[0].triangle_count(), 1600u);
  EXPECT_GT(doc.objects[1].triangle_count(), 1600u);
  // The objects stay apart (their vertices never join).
  for (const Vec3& p : doc.objects[0].positions)
    EXPECT_EQ(p.z, -2.0f);
  for (const Vec3& p : doc.objects[1].positions)
    EXPECT_GT(p.z, -1.5f);
}

TEST(Simplify, ObjectScopeHalvesEachObject) {
  Document doc = grid_and_sphere();
  SimplifyOptions options = with_ratio(0.5);
  options.scope = SimplifyScope::Object;
  const SimplifyReport r = run(doc, options);
  EXPECT_EQ(r.target, 3200u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_LE(doc.objects[i].triangle_count(), 1600u) << "object " << i;
    EXPECT_GE(doc.objects[i].triangle_count(), 1520u) << "object " << i; // within 5%
  }
}

// ---- what is left alone, and what is dropped ---------------------------------------

TEST(Simplify, SkinnedObjectsAreLeftUnchanged) {
  Document doc;
  doc.header = Header::Mesh;
  doc.objects.push_back(grid_object(10, 10));
  Object skinned = grid_object(10, 10, 1, 1, 2, 0, 0);
  skinned.id = 1;
  skinned.name = "Skinned";
  skinned.skin.flag = Flag::Yes;
  skinned.skin.lines = {"weights"};
  doc.objects.push_back(skinned);
  ASSERT_EQ(check_document(doc), "");
  const Document before = doc;
  const SimplifyReport r = run(doc, with_ratio(0.5));
  EXPECT_EQ(r.objects_skipped, 1u);
  EXPECT_EQ(r.objects_simplified, 1u);
  EXPECT_EQ(r.target, 100u); // the skinned object's triangles are not in it
  // A collapse removes 2 triangles inside the grid, 1 on its border: the
  // target, or one below.
  EXPECT_LE(doc.objects[0].triangle_count(), 100u);
  EXPECT_GE(doc.objects[0].triangle_count(), 99u);
  Document only_skinned = doc, skinned_before = before;
  only_skinned.objects.erase(only_skinned.objects.begin());
  skinned_before.objects.erase(skinned_before.objects.begin());
  EXPECT_TRUE(only_skinned == skinned_before) << first_difference(only_skinned, skinned_before);
  EXPECT_EQ(r.triangles_before, 400u);
  EXPECT_EQ(r.triangles_after, 200u + doc.objects[0].triangle_count());
}

TEST(Simplify, NormalsAreCleared) {
  Document doc = one_object_doc(sphere_object(20, 21, 0.01));
  ASSERT_TRUE(filters::normals(doc, filters::kNormalsDefaults).ok());
  ASSERT_FALSE(doc.objects[0].normals.empty());
  ASSERT_FALSE(doc.objects[0].groups[0].normal_indices.empty());
  const SimplifyReport r = run(doc, with_ratio(0.5));
  EXPECT_EQ(r.normals_dropped, 1u);
  EXPECT_TRUE(doc.objects[0].normals.empty());
  for (const Group& g : doc.objects[0].groups)
    EXPECT_TRUE(g.normal_indices.empty());
  EXPECT_LT(doc.triangle_count(), 800u);
}

// ---- options, cancellation, determinism --------------------------------------------

TEST(Simplify, InvalidOptionsLeaveTheDocumentUnchanged) {
  const Document original = one_object_doc(grid_object(6, 6));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<std::string, SimplifyOptions>> cases;
  auto add = [&](std::string name, auto change) {
    SimplifyOptions o;
    change(o);
    cases.emplace_back(std::move(name), o);
  };
  add("ratio 1.5", [](SimplifyOptions& o) { o.ratio = 1.5; });
  add("ratio -0.1", [](SimplifyOptions& o) { o.ratio = -0.1; });
  add("ratio NaN", [&](SimplifyOptions& o) { o.ratio = nan; });
  add("max_error -1", [](SimplifyOptions& o) { o.max_error = -1; });
  add("max_error 2", [](SimplifyOptions& o) { o.max_error = 2; });
  add("uv_weight -1", [](SimplifyOptions& o) { o.uv_weight = -1; });
  add("lightmap_weight inf", [&](SimplifyOptions& o) { o.lightmap_weight = inf; });
  add("nothing stops", [](SimplifyOptions& o) {
    o.ratio = 0;
    o.target_triangles = 0;
    o.max_error = 0;
  });
  for (const auto& [name, options] : cases) {
    SCOPED_TRACE(name);
    Document doc = original;
    SimplifyReport r;
    r.objects_simplified = 77;
    const Status s = filters::simplify(doc, options, &r);
    EXPECT_EQ(s.code, Status::Code::InvalidInput) << s.message;
    EXPECT_FALSE(s.message.empty());
    EXPECT_TRUE(doc == original) << first_difference(doc, original);
  }
  // A document check_document rejects (an index past the V_List).
  Document bad = original;
  bad.objects[0].groups[0].triangles[0].v[0] = 1000;
  const Document bad_before = bad;
  EXPECT_EQ(filters::simplify(bad, SimplifyOptions{}).code, Status::Code::InvalidInput);
  EXPECT_TRUE(bad == bad_before);
}

class StopAt final : public Progress {
public:
  explicit StopAt(int call) : stop_(call) {}
  bool update(double fraction) override {
    EXPECT_GE(fraction, last_);
    last_ = fraction;
    return ++calls_ < stop_;
  }
  int calls() const { return calls_; }

private:
  int stop_, calls_ = 0;
  double last_ = 0;
};

TEST(Simplify, CancellationLeavesTheDocumentUnchanged) {
  for (int call : {1, 3}) {
    SCOPED_TRACE("cancelled at call " + std::to_string(call));
    Document doc = grid_and_sphere();
    const Document before = doc;
    StopAt progress(call);
    SimplifyReport r;
    const Status s = filters::simplify(doc, with_ratio(0.1), &r, &progress);
    EXPECT_EQ(s.code, Status::Code::Cancelled) << s.message;
    EXPECT_EQ(progress.calls(), call);
    EXPECT_TRUE(doc == before) << first_difference(doc, before);
  }
  // Never cancelled: it runs to the end and reports 1 last.
  Document doc = grid_and_sphere();
  StopAt never(1 << 30);
  EXPECT_TRUE(filters::simplify(doc, with_ratio(0.1), nullptr, &never).ok());
  EXPECT_GT(never.calls(), 1);
}

TEST(Simplify, DeterministicAndValidOnAGeneratedScene) {
  // The generators' mesh: two UV layers with different seams, 6 groups on
  // 4 sub-materials, varied smoothing masks.
  const Document input = testing::make_large_mesh(6000, 7);
  Document a = input, b = input;
  const SimplifyReport ra = run(a, with_ratio(0.3));
  const SimplifyReport rb = run(b, with_ratio(0.3));
  EXPECT_TRUE(a == b) << first_difference(a, b);
  EXPECT_EQ(ra.collapses, rb.collapses);
  EXPECT_LT(a.triangle_count(), input.triangle_count());
  EXPECT_LE(a.triangle_count(), ra.target);
  // Groups keep their ids and their triangles' masks come from the input.
  ASSERT_EQ(a.objects.size(), input.objects.size());
  for (size_t gi = 0; gi < input.objects[0].groups.size(); ++gi) {
    const Group& gin = input.objects[0].groups[gi];
    const Group& gout = a.objects[0].groups[gi];
    EXPECT_EQ(gout.id, gin.id);
    std::set<uint32_t> masks;
    for (const Triangle& t : gin.triangles)
      masks.insert(t.smoothing);
    for (const Triangle& t : gout.triangles)
      EXPECT_TRUE(masks.count(t.smoothing)) << "group " << gi << " mask " << t.smoothing;
    EXPECT_EQ(gout.tex_stream_count(), gin.tex_stream_count());
  }
}

TEST(Simplify, RegisteredFilterRunsWithItsParameters) {
  const Filter& f = filters::simplify_filter();
  EXPECT_EQ(f.info().id, "simplify");
  ParamSet params = ParamSet::defaults(f.info());
  ASSERT_EQ(params.set_text(f.info(), "ratio", "0.25"), "");
  Document doc = one_object_doc(grid_object(10, 10));
  Progress progress;
  const FilterResult result = f.apply(doc, params, progress);
  ASSERT_TRUE(result.status.ok()) << result.status.message;
  EXPECT_EQ(check_document(doc), "");
  // 200 * 0.25; a collapse removes 2 triangles (1 on the border).
  EXPECT_LE(doc.triangle_count(), 50u);
  EXPECT_GE(doc.triangle_count(), 49u);
}

} // namespace
} // namespace aam
