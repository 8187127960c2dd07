// The normals filter (filters/normals.h): smoothing-group normals with 3ds
// Max semantics, the crease angle without SmGEnabled, weighting, degenerate
// triangles, frames, materials, and the registration.
//
// Expected normals are worked out by hand in the comments beside each test
// (unit cubes and right angles keep the arithmetic exact), or analytically
// (the sphere), never taken from the filter's output.
#include "normals.h"

#include "core_filters.h"
#include "generators.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace aam {
namespace {

using filters::NormalsOptions;
using filters::NormalsReport;
using filters::NormalWeighting;

constexpr double kPi = 3.14159265358979323846;

// ---- building documents ---------------------------------------------------------

/// A document with one object (MatID -1) holding `positions` and one group
/// of `triangles` (v0 v1 v2 mask each), smoothing groups on.
Document one_object(std::vector<Vec3> positions, std::vector<Triangle> triangles) {
  Document doc;
  doc.header = Header::Mesh;
  Object& o = doc.objects.emplace_back();
  o.name = "Test";
  o.positions = std::move(positions);
  Group& g = o.groups.emplace_back();
  g.triangles = std::move(triangles);
  return doc;
}

Triangle tri(uint32_t a, uint32_t b, uint32_t c, uint32_t mask) {
  Triangle t;
  t.v = {a, b, c};
  t.smoothing = mask;
  return t;
}

/// Unit cube: vertex v = x + 2y + 4z at (x, y, z); faces as quads wound
/// outwards (counter-clockwise seen from outside), in the order
/// -Z, +Z, -Y, +Y, -X, +X.
const uint32_t kCubeFaces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                   {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
const Vec3 kCubeFaceNormals[6] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {-1, 0, 0}, {1, 0, 0}};

std::vector<Vec3> cube_positions() {
  std::vector<Vec3> p;
  for (int v = 0; v < 8; ++v)
    p.push_back({float(v & 1), float((v >> 1) & 1), float((v >> 2) & 1)});
  return p;
}

/// The cube's 12 triangles (face f gives triangles 2f and 2f+1), face f
/// with mask masks[f].
std::vector<Triangle> cube_triangles(const uint32_t (&masks)[6]) {
  std::vector<Triangle> t;
  for (int f = 0; f < 6; ++f) {
    const uint32_t* q = kCubeFaces[f];
    t.push_back(tri(q[0], q[1], q[2], masks[f]));
    t.push_back(tri(q[0], q[2], q[3], masks[f]));
  }
  return t;
}

Vec3 normal_of(const Object& o, size_t group, size_t triangle, int corner) {
  return o.normals[o.groups[group].normal_indices[triangle][static_cast<size_t>(corner)]];
}

double angle_deg(const Vec3& a, double bx, double by, double bz) {
  const double la = std::sqrt(double(a.x) * a.x + double(a.y) * a.y + double(a.z) * a.z);
  const double lb = std::sqrt(bx * bx + by * by + bz * bz);
  double c = (a.x * bx + a.y * by + a.z * bz) / (la * lb);
  c = std::max(-1.0, std::min(1.0, c));
  return std::acos(c) * 180.0 / kPi;
}

#define EXPECT_VEC_NEAR(v, X, Y, Z, tol)                                                                     \
  do {                                                                                                       \
    EXPECT_NEAR((v).x, (X), (tol));                                                                          \
    EXPECT_NEAR((v).y, (Y), (tol));                                                                          \
    EXPECT_NEAR((v).z, (Z), (tol));                                                                          \
  } while (0)

void run_normals(Document& doc, const NormalsOptions& options = filters::kNormalsDefaults,
                 NormalsReport* report = nullptr) {
  Status s = filters::normals(doc, options, report);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(check_document(doc), "");
}

// ---- smoothing groups -------------------------------------------------------------

TEST(Normals, CubeWithSixSmoothingGroupsGetsItsFaceNormalsExactly) {
  // Each face has its own group bit: no two faces share a bit, so every
  // corner averages only its own face's triangles, which are coplanar.
  Document doc = one_object(cube_positions(), cube_triangles({1, 2, 4, 8, 16, 32}));
  NormalsReport report;
  run_normals(doc, filters::kNormalsDefaults, &report);
  const Object& o = doc.objects[0];
  for (size_t t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 n = normal_of(o, 0, t, k);
      const Vec3& want = kCubeFaceNormals[t / 2];
      EXPECT_EQ(n.x, want.x) << "triangle " << t << " corner " << k;
      EXPECT_EQ(n.y, want.y) << "triangle " << t << " corner " << k;
      EXPECT_EQ(n.z, want.z) << "triangle " << t << " corner " << k;
    }
  // 8 corners of the cube x 3 faces meeting there: 24 distinct (position,
  // normal) pairs; the two triangles of a face share theirs on the diagonal.
  EXPECT_EQ(o.normals.size(), 24u);
  EXPECT_EQ(report.objects, 1u);
  EXPECT_EQ(report.corners, 36u);
  EXPECT_EQ(report.normals, 24u);
  EXPECT_EQ(report.degenerate_triangles, 0u);
  EXPECT_TRUE(report.smoothing_groups);
}

TEST(Normals, OneGroupOnACubeGivesTheDiagonalAtEveryCorner) {
  // One bit on every face: at a cube corner the three faces each bring a
  // total corner angle of 90 degrees (one triangle with 90, or two with
  // 45 each), so the average is (±1, ±1, ±1) / sqrt(3), pointing outwards.
  const uint32_t masks[6] = {1, 1, 1, 1, 1, 1};
  Document doc = one_object(cube_positions(), cube_triangles(masks));
  run_normals(doc);
  const Object& o = doc.objects[0];
  const double s = 1.0 / std::sqrt(3.0);
  for (size_t t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = o.positions[o.groups[0].triangles[t].v[static_cast<size_t>(k)]];
      EXPECT_VEC_NEAR(normal_of(o, 0, t, k), (p.x * 2 - 1) * s, (p.y * 2 - 1) * s, (p.z * 2 - 1) * s, 1e-6);
    }
  EXPECT_EQ(o.normals.size(), 8u); // one per position
}

TEST(Normals, PreSplitCubeSmoothsAcrossItsSeamsAsOneVertex) {
  // The same one-group cube, pre-split the way newer exporters write it:
  // every face has its own 4 vertices (24 in all, 3 at each position). The
  // positions are shared exactly, so the corners still average all three
  // faces, and corners at one position share one normal entry.
  const std::vector<Vec3> corners = cube_positions();
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  for (int f = 0; f < 6; ++f) {
    const uint32_t base = static_cast<uint32_t>(positions.size());
    for (int i = 0; i < 4; ++i)
      positions.push_back(corners[kCubeFaces[f][i]]);
    triangles.push_back(tri(base, base + 1, base + 2, 1));
    triangles.push_back(tri(base, base + 2, base + 3, 1));
  }
  Document doc = one_object(positions, triangles);
  run_normals(doc);
  const Object& o = doc.objects[0];
  const double s = 1.0 / std::sqrt(3.0);
  std::map<std::vector<float>, std::set<uint32_t>> entries_at; // position -> normal entries used there
  for (size_t t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = o.positions[o.groups[0].triangles[t].v[static_cast<size_t>(k)]];
      EXPECT_VEC_NEAR(normal_of(o, 0, t, k), (p.x * 2 - 1) * s, (p.y * 2 - 1) * s, (p.z * 2 - 1) * s, 1e-6);
      entries_at[{p.x, p.y, p.z}].insert(o.groups[0].normal_indices[t][static_cast<size_t>(k)]);
    }
  EXPECT_EQ(entries_at.size(), 8u);
  for (const auto& [p, entries] : entries_at)
    EXPECT_EQ(entries.size(), 1u);
  EXPECT_EQ(o.normals.size(), 8u);
}

/// A UV sphere of radius 2 around (1, 2, 3): `rings` rings of latitude,
/// `segments` of longitude, pre-split at the seam and the poles: vertex
/// (i, j) for ring i = 0..rings and segment j = 0..segments (j = segments
/// repeats j = 0 with another UV), so every seam and pole position has
/// several vertices. One smoothing group.
Document uv_sphere(int rings, int segments) {
  std::vector<Vec3> positions;
  std::vector<Vec2> uvs;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j <= segments; ++j) {
      const double theta = kPi * i / rings, phi = 2 * kPi * (j % segments) / segments;
      positions.push_back({static_cast<float>(1 + 2 * std::sin(theta) * std::cos(phi)),
                           static_cast<float>(2 + 2 * std::sin(theta) * std::sin(phi)),
                           static_cast<float>(3 + 2 * std::cos(theta))});
      uvs.push_back({static_cast<float>(double(j) / segments), static_cast<float>(double(i) / rings)});
    }
  auto at = [&](int i, int j) { return static_cast<uint32_t>(i * (segments + 1) + j); };
  std::vector<Triangle> triangles;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      // Quad (i, j) .. (i+1, j+1), wound outwards; the pole rows give one
      // real triangle each (the other would be degenerate, so it is left out).
      if (i != 0) triangles.push_back(tri(at(i, j), at(i + 1, j), at(i, j + 1), 1));
      if (i != rings - 1) triangles.push_back(tri(at(i, j + 1), at(i + 1, j), at(i + 1, j + 1), 1));
    }
  Document doc = one_object(positions, triangles);
  Object& o = doc.objects[0];
  o.tex_coords = uvs;
  for (const Triangle& t : o.groups[0].triangles)
    o.groups[0].tex[0].push_back(t.v); // pre-split: TI equal to I
  return doc;
}

TEST(Normals, UvSpherePreSplitAtTheSeamIsWithinOneDegreeOfTheAnalyticNormals) {
  Document doc = uv_sphere(16, 32);
  run_normals(doc);
  const Object& o = doc.objects[0];
  double worst = 0;
  for (size_t t = 0; t < o.groups[0].triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = o.positions[o.groups[0].triangles[t].v[static_cast<size_t>(k)]];
      worst = std::max(worst, angle_deg(normal_of(o, 0, t, k), p.x - 1.0, p.y - 2.0, p.z - 3.0));
    }
  EXPECT_LT(worst, 1.0);
  // The seam's two vertices and the poles' 33 share their entry: one normal
  // per position, 15 rings x 32 positions + 2 poles.
  EXPECT_EQ(o.normals.size(), 15u * 32u + 2u);
}

TEST(Normals, TheRuleIsNotTransitive) {
  // A fan at the origin O (vertex 0) with X, Y, Z (vertices 1, 2, 3) the
  // unit points: A = (O, X, Y) lies in z = 0 with normal +Z, B = (O, Y, Z)
  // in x = 0 with normal +X, C = (O, Z, X) in y = 0 with normal +Y. Every
  // angle at O is 90 degrees; at X, Y, Z each triangle has 45 degrees.
  // Masks: A = 1, B = 1|2, C = 2.
  //   at O: A averages A, B: (1, 0, 1)/sqrt2; B averages all: (1, 1, 1)/sqrt3;
  //         C averages B, C: (1, 1, 0)/sqrt2 (transitive would give sqrt3 for all).
  //   at X: A and C share no bit: flat, +Z and +Y.
  //   at Y: A and B share bit 1, equal weights: (1, 0, 1)/sqrt2 for both.
  //   at Z: B and C share bit 2: (1, 1, 0)/sqrt2 for both.
  Document doc = one_object({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                            {tri(0, 1, 2, 1), tri(0, 2, 3, 1 | 2), tri(0, 3, 1, 2)});
  run_normals(doc);
  const Object& o = doc.objects[0];
  const double h = 1 / std::sqrt(2.0), t = 1 / std::sqrt(3.0);
  const double tol = 1e-6;
  EXPECT_VEC_NEAR(normal_of(o, 0, 0, 0), h, 0, h, tol); // A at O
  EXPECT_VEC_NEAR(normal_of(o, 0, 1, 0), t, t, t, tol); // B at O
  EXPECT_VEC_NEAR(normal_of(o, 0, 2, 0), h, h, 0, tol); // C at O
  EXPECT_VEC_NEAR(normal_of(o, 0, 0, 1), 0, 0, 1, 0);   // A at X: flat
  EXPECT_VEC_NEAR(normal_of(o, 0, 2, 2), 0, 1, 0, 0);   // C at X: flat
  EXPECT_VEC_NEAR(normal_of(o, 0, 0, 2), h, 0, h, tol); // A at Y
  EXPECT_VEC_NEAR(normal_of(o, 0, 1, 1), h, 0, h, tol); // B at Y
  EXPECT_VEC_NEAR(normal_of(o, 0, 1, 2), h, h, 0, tol); // B at Z
  EXPECT_VEC_NEAR(normal_of(o, 0, 2, 1), h, h, 0, tol); // C at Z
  // Shared entries: A and B at Y have the same normal at the same position.
  EXPECT_EQ(o.groups[0].normal_indices[0][2], o.groups[0].normal_indices[1][1]);
  // Entries: O 3, X 2, Y 1, Z 1.
  EXPECT_EQ(o.normals.size(), 7u);
}

TEST(Normals, MaskZeroIsFlat) {
  // The fan of TheRuleIsNotTransitive with A = 0 and B = C = 1: A is flat
  // (+Z at all its corners); B and C, sharing bit 1, average at O
  // (equal 90-degree angles: (1, 1, 0)/sqrt2) and at Z (45 each: the same),
  // and are alone elsewhere.
  Document doc = one_object({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                            {tri(0, 1, 2, 0), tri(0, 2, 3, 1), tri(0, 3, 1, 1)});
  run_normals(doc);
  const Object& o = doc.objects[0];
  const double h = 1 / std::sqrt(2.0);
  for (int k = 0; k < 3; ++k)
    EXPECT_VEC_NEAR(normal_of(o, 0, 0, k), 0, 0, 1, 0);
  EXPECT_VEC_NEAR(normal_of(o, 0, 1, 0), h, h, 0, 1e-6);
  EXPECT_VEC_NEAR(normal_of(o, 0, 2, 0), h, h, 0, 1e-6);
  EXPECT_VEC_NEAR(normal_of(o, 0, 1, 2), h, h, 0, 1e-6);
  EXPECT_VEC_NEAR(normal_of(o, 0, 1, 1), 1, 0, 0, 0); // B alone at Y
  EXPECT_VEC_NEAR(normal_of(o, 0, 2, 2), 0, 1, 0, 0); // C alone at X

  // Every face with mask 0: each corner gets its own face normal.
  for (Triangle& t : doc.objects[0].groups[0].triangles)
    t.smoothing = 0;
  run_normals(doc);
  const Vec3 want[3] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
  for (size_t t = 0; t < 3; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 n = normal_of(doc.objects[0], 0, t, k);
      EXPECT_EQ(n.x, want[t].x);
      EXPECT_EQ(n.y, want[t].y);
      EXPECT_EQ(n.z, want[t].z);
    }
}

// ---- crease angle -------------------------------------------------------------------

/// Two triangles hinged on the x axis with normals 30 degrees apart:
/// face 0 = (A, B, C) in z = 0, normal +Z; face 1 = (B, A, D) with
/// D = (0.5, -cos 30, sin 30), normal (0, sin 30, cos 30). Both have the
/// same angle at A and at B (atan2(1, 0.5)), so a smoothed A or B gets the
/// bisector (0, sin 15, cos 15). Masks differ (1 and 2), so smoothing groups
/// alone would keep them flat.
Document hinge() {
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  Document doc =
      one_object({{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, static_cast<float>(-c), static_cast<float>(s)}},
                 {tri(0, 1, 2, 1), tri(1, 0, 3, 2)});
  return doc;
}

TEST(Normals, CreaseAngleDecidesWithoutSmGEnabled) {
  const double s15 = std::sin(kPi / 12), c15 = std::cos(kPi / 12), s30 = 0.5, c30 = std::cos(kPi / 6);
  { // SmGEnabled: masks 1 and 2 share nothing: flat.
    Document doc = hinge();
    NormalsReport report;
    run_normals(doc, filters::kNormalsDefaults, &report);
    EXPECT_TRUE(report.smoothing_groups);
    EXPECT_VEC_NEAR(normal_of(doc.objects[0], 0, 0, 0), 0, 0, 1, 1e-7);
    EXPECT_VEC_NEAR(normal_of(doc.objects[0], 0, 1, 1), 0, s30, c30, 1e-6);
  }
  { // No SmGEnabled, default 45 degrees > 30: A and B smoothed; C and D alone.
    Document doc = hinge();
    doc.smoothing_groups_enabled = false;
    NormalsReport report;
    run_normals(doc, filters::kNormalsDefaults, &report);
    EXPECT_FALSE(report.smoothing_groups);
    const Object& o = doc.objects[0];
    EXPECT_VEC_NEAR(normal_of(o, 0, 0, 0), 0, s15, c15, 1e-6); // A in face 0
    EXPECT_VEC_NEAR(normal_of(o, 0, 0, 1), 0, s15, c15, 1e-6); // B in face 0
    EXPECT_VEC_NEAR(normal_of(o, 0, 1, 0), 0, s15, c15, 1e-6); // B in face 1
    EXPECT_VEC_NEAR(normal_of(o, 0, 1, 1), 0, s15, c15, 1e-6); // A in face 1
    EXPECT_VEC_NEAR(normal_of(o, 0, 0, 2), 0, 0, 1, 1e-7);     // C
    EXPECT_VEC_NEAR(normal_of(o, 0, 1, 2), 0, s30, c30, 1e-6); // D
    EXPECT_EQ(o.normals.size(), 4u);                           // A, B (shared by both faces), C, D
  }
  { // 20 degrees < 30: flat.
    Document doc = hinge();
    doc.smoothing_groups_enabled = false;
    NormalsOptions options;
    options.crease_angle = 20;
    run_normals(doc, options);
    EXPECT_VEC_NEAR(normal_of(doc.objects[0], 0, 0, 0), 0, 0, 1, 1e-7);
    EXPECT_VEC_NEAR(normal_of(doc.objects[0], 0, 1, 1), 0, s30, c30, 1e-6);
  }
  { // The fan of TheRuleIsNotTransitive (faces 90 degrees apart): 100
    // degrees averages all three at O, (1, 1, 1)/sqrt3; 45 keeps them flat.
    Document doc = one_object({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                              {tri(0, 1, 2, 0), tri(0, 2, 3, 0), tri(0, 3, 1, 0)});
    doc.smoothing_groups_enabled = false;
    NormalsOptions options;
    options.crease_angle = 100;
    run_normals(doc, options);
    const double t = 1 / std::sqrt(3.0);
    for (size_t f = 0; f < 3; ++f)
      EXPECT_VEC_NEAR(normal_of(doc.objects[0], 0, f, 0), t, t, t, 1e-6);
    run_normals(doc);
    EXPECT_VEC_NEAR(normal_of(doc.objects[0], 0, 0, 0), 0, 0, 1, 0);
  }
}

TEST(Normals, CreaseAngleOutsideItsRangeIsRefused) {
  Document doc = hinge();
  const Document before = doc;
  NormalsOptions options;
  options.crease_angle = 181;
  Status s = filters::normals(doc, options);
  EXPECT_EQ(s.code, Status::Code::InvalidInput);
  EXPECT_NE(s.message.find("crease_angle"), std::string::npos) << s.message;
  EXPECT_TRUE(doc == before);
}

// ---- weighting --------------------------------------------------------------------

TEST(Normals, AngleAndAreaWeightingGiveTheHandComputedValues) {
  // A = (0,0,0), B = (1,0,0), C = (0,1,0), D = (1,0,1), one group.
  // Face 0 = (A, B, C): normal +Z, area 1/2, angle 90 at A, 45 at B.
  // Face 1 = (B, A, D): normal (A-B) x (D-B) = (-1,0,0) x (0,0,1) = +Y,
  //   area 1/2, angle 45 at A (between AB and AD), 90 at B.
  // Angle weights: at A (pi/2) Z + (pi/4) Y ~ (0, 1, 2)/sqrt5;
  //                at B (pi/4) Z + (pi/2) Y ~ (0, 2, 1)/sqrt5.
  // Area weights (equal areas): (0, 1, 1)/sqrt2 at both.
  auto make = [] {
    return one_object({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1}}, {tri(0, 1, 2, 1), tri(1, 0, 3, 1)});
  };
  const double r5 = std::sqrt(5.0), h = 1 / std::sqrt(2.0);
  Document by_angle = make();
  run_normals(by_angle);
  EXPECT_VEC_NEAR(normal_of(by_angle.objects[0], 0, 0, 0), 0, 1 / r5, 2 / r5, 1e-6); // A
  EXPECT_VEC_NEAR(normal_of(by_angle.objects[0], 0, 1, 1), 0, 1 / r5, 2 / r5, 1e-6);
  EXPECT_VEC_NEAR(normal_of(by_angle.objects[0], 0, 0, 1), 0, 2 / r5, 1 / r5, 1e-6); // B
  EXPECT_VEC_NEAR(normal_of(by_angle.objects[0], 0, 1, 0), 0, 2 / r5, 1 / r5, 1e-6);

  Document by_area = make();
  NormalsOptions options;
  options.weighting = NormalWeighting::Area;
  run_normals(by_area, options);
  EXPECT_VEC_NEAR(normal_of(by_area.objects[0], 0, 0, 0), 0, h, h, 1e-6); // A
  EXPECT_VEC_NEAR(normal_of(by_area.objects[0], 0, 0, 1), 0, h, h, 1e-6); // B

  // Unequal areas: D' = (1, 0, 3) makes face 1 three times larger (area 3/2)
  // and its angle at A atan(3) = 71.565 degrees. Area at A: Z + 3Y, so
  // (0, 3, 1)/sqrt10. Angle at A: (pi/2) Z + atan(3) Y.
  Document big = one_object({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 3}}, {tri(0, 1, 2, 1), tri(1, 0, 3, 1)});
  Document big_angle = big;
  run_normals(big, options);
  const double r10 = std::sqrt(10.0);
  EXPECT_VEC_NEAR(normal_of(big.objects[0], 0, 0, 0), 0, 3 / r10, 1 / r10, 1e-6);
  run_normals(big_angle);
  const double a = std::atan(3.0), l = std::sqrt(a * a + kPi * kPi / 4);
  EXPECT_VEC_NEAR(normal_of(big_angle.objects[0], 0, 0, 0), 0, a / l, (kPi / 2) / l, 1e-6);
}

// ---- degenerate triangles ---------------------------------------------------------------

TEST(Normals, DegenerateTrianglesAddNothingAndTakeTheirNeighboursNormal) {
  // A flat square (z = 0, normal +Z, vertices 0..3, group bit 1) with two
  // degenerate triangles in the same group: (0, 0, 1) repeats an index and
  // (0, 1, 4) has vertex 4 = (2, 0, 0) on the line through 0 and 1. They
  // must not tilt the square's normal, and their corners take +Z (what a
  // mask-1 face gets at those positions; at vertex 4 nothing else is there
  // and the fallback is +Z as well). A lone degenerate triangle with mask 0
  // at other positions (5, 6, 7 collinear) gets +Z too.
  Document doc =
      one_object({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {5, 5, 5}, {6, 6, 6}, {7, 7, 7}},
                 {tri(0, 1, 2, 1), tri(0, 2, 3, 1), tri(0, 0, 1, 1), tri(0, 1, 4, 1), tri(5, 6, 7, 0)});
  NormalsReport report;
  run_normals(doc, filters::kNormalsDefaults, &report);
  EXPECT_EQ(report.degenerate_triangles, 3u);
  const Object& o = doc.objects[0];
  for (size_t t = 0; t < 5; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 n = normal_of(o, 0, t, k);
      EXPECT_EQ(n.x, 0.0f) << t << " " << k;
      EXPECT_EQ(n.y, 0.0f) << t << " " << k;
      EXPECT_EQ(n.z, 1.0f) << t << " " << k;
    }
  // The degenerate corners reuse the square's entries at 0 and 1.
  EXPECT_EQ(o.groups[0].normal_indices[2][0], o.groups[0].normal_indices[0][0]);
  EXPECT_EQ(o.groups[0].normal_indices[3][1], o.groups[0].normal_indices[0][1]);
}

TEST(Normals, BackToBackFacesTakeTheirOwnNormals) {
  // A double-sided triangle in one group: the two faces share positions and
  // their normals cancel, so the average is zero; each face keeps its own.
  Document doc = one_object({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {tri(0, 1, 2, 1), tri(0, 2, 1, 1)});
  run_normals(doc);
  for (int k = 0; k < 3; ++k) {
    EXPECT_VEC_NEAR(normal_of(doc.objects[0], 0, 0, k), 0, 0, 1, 0);
    EXPECT_VEC_NEAR(normal_of(doc.objects[0], 0, 1, k), 0, 0, -1, 0);
  }
}

TEST(Normals, HugeCoordinatesStillGiveTheFaceNormals) {
  // A cube 1e25 across: cross products overflow float (about 1e50), which
  // must not turn the faces degenerate. Six groups: the axis normals.
  std::vector<Vec3> positions = cube_positions();
  for (Vec3& p : positions)
    p = {p.x * 1e25f, p.y * 1e25f, p.z * 1e25f};
  for (NormalWeighting weighting : {NormalWeighting::Angle, NormalWeighting::Area}) {
    Document doc = one_object(positions, cube_triangles({1, 2, 4, 8, 16, 32}));
    NormalsOptions options;
    options.weighting = weighting;
    NormalsReport report;
    run_normals(doc, options, &report);
    EXPECT_EQ(report.degenerate_triangles, 0u);
    for (size_t t = 0; t < 12; ++t)
      for (int k = 0; k < 3; ++k) {
        const Vec3 n = normal_of(doc.objects[0], 0, t, k);
        EXPECT_EQ(n.x, kCubeFaceNormals[t / 2].x);
        EXPECT_EQ(n.y, kCubeFaceNormals[t / 2].y);
        EXPECT_EQ(n.z, kCubeFaceNormals[t / 2].z);
      }
  }
}

// ---- every kind of document ----------------------------------------------------------

TEST(Normals, FullAnimationKeepsItsFramesAndVertices) {
  Document doc = testing::make_full_animation(4, 12, 7);
  const Document before = doc;
  run_normals(doc);
  ASSERT_EQ(doc.frame_labels.size(), 4u);
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    const Object& o = doc.objects[i];
    EXPECT_EQ(o.positions.size(), before.objects[i].positions.size());
    ASSERT_EQ(o.frame_positions.size(), 3u);
    for (const auto& f : o.frame_positions)
      EXPECT_EQ(f.size(), o.positions.size());
    for (const Group& g : o.groups)
      EXPECT_EQ(g.normal_indices.size(), g.triangles.size());
  }
  // Only the normals were added.
  Document stripped = doc;
  for (Object& o : stripped.objects) {
    o.normals.clear();
    for (Group& g : o.groups)
      g.normal_indices.clear();
  }
  EXPECT_EQ(first_difference(stripped, before), "");
}

TEST(Normals, EveryNormalIsUnitLengthOnGeneratedDocuments) {
  for (Document doc : {testing::make_large_mesh(5000, 3), testing::make_nested_multimaterial(2, 3),
                       testing::make_character_all_tracks(5), testing::make_full_animation(4, 30, 2)}) {
    const Document before = doc;
    run_normals(doc);
    for (const Object& o : doc.objects) {
      for (const Vec3& n : o.normals)
        EXPECT_NEAR(std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z), 1.0, 1e-6);
      for (const Group& g : o.groups)
        EXPECT_EQ(g.normal_indices.size(), g.triangles.size());
    }
    // Groups keep their ids and triangles (so their sub-materials).
    for (size_t i = 0; i < doc.objects.size(); ++i)
      for (size_t g = 0; g < doc.objects[i].groups.size(); ++g) {
        EXPECT_EQ(doc.objects[i].groups[g].id, before.objects[i].groups[g].id);
        EXPECT_TRUE(doc.objects[i].groups[g].triangles.size() ==
                    before.objects[i].groups[g].triangles.size());
      }
  }
}

TEST(Normals, OutputRoundTripsThroughAamWithoutItsNormals) {
  // AAM has no normals: the written file reads back as the document minus
  // its normals.
  Document doc = testing::make_nested_multimaterial(1, 4);
  run_normals(doc);
  ReadResult r = read_memory(write_string(doc));
  ASSERT_TRUE(r.ok());
  Document stripped = doc;
  for (Object& o : stripped.objects) {
    o.normals.clear();
    for (Group& g : o.groups)
      g.normal_indices.clear();
  }
  EXPECT_EQ(first_difference(*r.document, stripped), "");
}

TEST(Normals, TheResultDoesNotDependOnARerun) {
  Document a = testing::make_large_mesh(20000, 9);
  Document b = a;
  run_normals(a);
  run_normals(b);
  run_normals(b); // replaces, does not accumulate
  EXPECT_EQ(first_difference(a, b), "");
}

// ---- registration -------------------------------------------------------------------

class Cancel : public Progress {
public:
  bool update(double) override { return false; }
};

TEST(Normals, FilterDescribesItsParametersAndReportsOutputs) {
  const Filter& f = filters::normals_filter();
  const FilterInfo& info = f.info();
  EXPECT_EQ(info.id, "normals");
  EXPECT_EQ(info.category, FilterCategory::Normals);
  const ParamSpec* weighting = info.find_param("weighting");
  ASSERT_NE(weighting, nullptr);
  EXPECT_EQ(weighting->type, ParamType::Enum);
  EXPECT_EQ(std::get<std::string>(weighting->default_value), "angle");
  EXPECT_EQ(weighting->choices, (std::vector<std::string>{"angle", "area"}));
  const ParamSpec* crease = info.find_param("crease_angle");
  ASSERT_NE(crease, nullptr);
  EXPECT_EQ(std::get<double>(crease->default_value), filters::kNormalsDefaults.crease_angle);
  EXPECT_EQ(crease->min, 0.0);
  EXPECT_EQ(crease->max, 180.0);

  Document doc = one_object(cube_positions(), cube_triangles({1, 2, 4, 8, 16, 32}));
  ParamSet params = ParamSet::defaults(info);
  EXPECT_EQ(params.set_text(info, "weighting", "area"), "");
  Progress progress;
  FilterResult result = f.apply(doc, params, progress);
  ASSERT_TRUE(result.status.ok()) << result.status.message;
  std::map<std::string, OutputValue> out;
  for (const FilterOutput& o : result.outputs)
    out[o.name] = o.value;
  EXPECT_EQ(std::get<int64_t>(out.at("objects")), 1);
  EXPECT_EQ(std::get<int64_t>(out.at("corners")), 36);
  EXPECT_EQ(std::get<int64_t>(out.at("normals")), 24);
  EXPECT_EQ(std::get<int64_t>(out.at("degenerate_triangles")), 0);
  EXPECT_EQ(std::get<std::string>(out.at("mode")), "smoothing_groups");
  EXPECT_NE(result.summary.find("24 normals"), std::string::npos) << result.summary;

  // Cancelled: the document is unchanged.
  Document other = one_object(cube_positions(), cube_triangles({1, 1, 1, 1, 1, 1}));
  const Document before = other;
  Cancel cancel;
  result = f.apply(other, ParamSet::defaults(info), cancel);
  EXPECT_EQ(result.status.code, Status::Code::Cancelled);
  EXPECT_TRUE(other == before);
}

} // namespace
} // namespace aam
