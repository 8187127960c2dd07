// aam_measure: surface distances and UV stretch on meshes made by hand,
// whose values follow from geometry worked out in the comments (never from
// the library's output): parallel and tilted squares, a half square, a
// non-manifold fin soup; isometric, scaled, anisotropic and tilted UVs.
#include "surface_distance.h"
#include "uv_stretch.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace aam {
namespace {

using measure::DistanceOptions;
using measure::DistanceResult;
using measure::surface_distance;
using measure::TriangleSoup;
using measure::uv_stretch;
using measure::UvStretch;

/// A soup from corner positions, three per triangle (no shared vertices).
TriangleSoup soup(const std::vector<std::array<Vec3, 3>>& triangles) {
  TriangleSoup s;
  for (const auto& t : triangles)
    for (const Vec3& p : t) {
      s.indices.push_back(static_cast<uint32_t>(s.positions.size()));
      s.positions.push_back(p);
    }
  return s;
}

/// The square [0,1]^2 at height z, split along the diagonal (0,0)-(1,1).
TriangleSoup square(float z) {
  TriangleSoup s;
  s.positions = {{0, 0, z}, {1, 0, z}, {1, 1, z}, {0, 1, z}};
  s.indices = {0, 1, 2, 0, 2, 3};
  return s;
}

DistanceResult measure_ok(const TriangleSoup& a, const TriangleSoup& b, const DistanceOptions& o = {}) {
  DistanceResult r = surface_distance(a, b, o);
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  return r;
}

// With the defaults the Hausdorff error bound is 1e-5 of A's diagonal;
// every test mesh here has a diagonal below 3, so 3e-5 covers it.
constexpr double kHausdorffTolerance = 3e-5;
// Where the midpoint rule is exact (a distance linear on every triangle),
// only rounding remains.
constexpr double kRounding = 1e-9;

// ---- distances ----------------------------------------------------------------

TEST(SurfaceDistance, ParallelSquaresAreTheirOffsetApart) {
  // Every point of one square is exactly 0.25 above (or below) a point of
  // the other, its nearest: all distances are 0.25, both ways.
  DistanceResult r = measure_ok(square(0), square(0.25f));
  const auto& d = r.distance;
  for (const auto* dir : {&d.a_to_b, &d.b_to_a}) {
    EXPECT_NEAR(dir->hausdorff, 0.25, kHausdorffTolerance);
    EXPECT_NEAR(dir->mean, 0.25, kRounding);
    EXPECT_NEAR(dir->rms, 0.25, kRounding);
  }
  EXPECT_NEAR(d.symmetric.hausdorff, 0.25, kHausdorffTolerance);
  EXPECT_NEAR(d.symmetric.mean, 0.25, kRounding);
  // A's box is the unit square itself: diagonal sqrt(2).
  EXPECT_NEAR(d.diagonal, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(d.a.area, 1.0, 1e-12);
  EXPECT_EQ(d.a.triangle_count, 2u);
  EXPECT_EQ(d.a.degenerate_count, 0u);
  EXPECT_NEAR(d.fraction(d.symmetric).hausdorff, 0.25 / std::sqrt(2.0), kHausdorffTolerance);
  EXPECT_NEAR(d.fraction(d.symmetric).mean, 0.25 / std::sqrt(2.0), kRounding);
  EXPECT_NEAR(d.hausdorff_error_bound, 1e-5 * std::sqrt(2.0), 1e-15);
}

TEST(SurfaceDistance, TiltedSquareHasTheAnalyticDistancesInEachDirection) {
  // A: the unit square at z = 0. B: the plane z = h x over the same (x, y)
  // range, corners (0,0,0) (1,0,h) (1,1,h) (0,1,0); h = 1 (45 degrees).
  //
  // A -> B: the point (x, y, 0) is h x / sqrt(1 + h^2) from B's plane; its
  // foot (x / (1 + h^2), y, h x / (1 + h^2)) lies inside B, so that is the
  // distance. Over A (area 1, uniform in x): max h / sqrt(1 + h^2), mean
  // h / (2 sqrt(1 + h^2)), RMS h / sqrt(3 (1 + h^2)).
  //
  // B -> A: the point (x, y, h x) is h x above (x, y, 0), inside A. B's area
  // element is uniform in x too, so: max h, mean h / 2, RMS h / sqrt(3).
  const double h = 1.0, s = std::sqrt(1 + h * h);
  TriangleSoup b;
  b.positions = {{0, 0, 0}, {1, 0, 1}, {1, 1, 1}, {0, 1, 0}};
  b.indices = {0, 1, 2, 0, 2, 3};
  DistanceResult r = measure_ok(square(0), b);
  const auto& d = r.distance;
  EXPECT_NEAR(d.a_to_b.hausdorff, h / s, kHausdorffTolerance);
  EXPECT_NEAR(d.b_to_a.hausdorff, h, kHausdorffTolerance);
  // The distance is linear on every triangle: the centroid rule is exact.
  EXPECT_NEAR(d.a_to_b.mean, h / (2 * s), kRounding);
  EXPECT_NEAR(d.b_to_a.mean, h / 2, kRounding);
  // Its square is not: the RMS is within the reported bound, which the
  // default sampling keeps small (a triangle's circumradius about its
  // centroid, below 1, over m ~ 316).
  EXPECT_NEAR(d.a_to_b.rms, h / std::sqrt(3 * s * s), d.a_to_b.rms_error_bound);
  EXPECT_NEAR(d.b_to_a.rms, h / std::sqrt(3.0), d.b_to_a.rms_error_bound);
  EXPECT_LT(d.a_to_b.rms_error_bound, 5e-3);
  EXPECT_LT(d.b_to_a.rms_error_bound, 5e-3);
  // Symmetric: the worse direction, B -> A, for every measure.
  EXPECT_NEAR(d.symmetric.hausdorff, h, kHausdorffTolerance);
  EXPECT_NEAR(d.symmetric.mean, h / 2, kRounding);
  EXPECT_DOUBLE_EQ(d.symmetric.rms, d.b_to_a.rms);
  // B's area: a 1 x sqrt(2) rectangle.
  EXPECT_NEAR(d.b.area, s, 1e-12);
}

TEST(SurfaceDistance, SwappingTheInputsSwapsTheDirections) {
  TriangleSoup b;
  b.positions = {{0, 0, 0}, {1, 0, 1}, {1, 1, 1}, {0, 1, 0}};
  b.indices = {0, 1, 2, 0, 2, 3};
  DistanceResult ab = measure_ok(square(0), b), ba = measure_ok(b, square(0));
  EXPECT_NEAR(ab.distance.a_to_b.hausdorff, ba.distance.b_to_a.hausdorff, kHausdorffTolerance);
  EXPECT_DOUBLE_EQ(ab.distance.a_to_b.mean, ba.distance.b_to_a.mean);
  EXPECT_DOUBLE_EQ(ab.distance.b_to_a.rms, ba.distance.a_to_b.rms);
  // The diagonal is always A's: sqrt(2) for the flat square, sqrt(3) for
  // the tilted one (its box is the unit cube).
  EXPECT_NEAR(ab.distance.diagonal, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(ba.distance.diagonal, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(ba.distance.fraction(ba.distance.symmetric).hausdorff, 1 / std::sqrt(3.0), kHausdorffTolerance);
}

TEST(SurfaceDistance, HalfASquareIsOnTheSquareButNotTheOtherWayRound) {
  // A: the unit square. B: its triangle below the diagonal, (0,0) (1,0) (1,1).
  // B -> A: B lies in A, all 0.
  // A -> B: the lower half is in B (0); a point (x, y) of the upper half
  // (y >= x) is nearest to its projection on the diagonal, inside B, at
  // (y - x) / sqrt(2). Max at (0, 1): 1 / sqrt(2). Over A (area 1):
  // integral of (y - x) over the upper half = int_0^1 int_0^y (y - x) dx dy
  // = 1/6, so the mean is 1 / (6 sqrt(2)); integral of (y - x)^2 / 2 =
  // (1/2) int_0^1 y^3 / 3 dy = 1/24, so the RMS is sqrt(1/24).
  TriangleSoup b = soup({{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}}});
  DistanceResult r = measure_ok(square(0), b);
  const auto& d = r.distance;
  EXPECT_NEAR(d.a_to_b.hausdorff, 1 / std::sqrt(2.0), kHausdorffTolerance);
  EXPECT_NEAR(d.a_to_b.mean, 1 / (6 * std::sqrt(2.0)), kRounding);
  EXPECT_NEAR(d.a_to_b.rms, std::sqrt(1.0 / 24), d.a_to_b.rms_error_bound);
  EXPECT_NEAR(d.b_to_a.hausdorff, 0, kHausdorffTolerance);
  EXPECT_NEAR(d.b_to_a.mean, 0, kRounding);
  EXPECT_NEAR(d.b_to_a.rms, 0, kRounding);
  EXPECT_NEAR(d.symmetric.hausdorff, 1 / std::sqrt(2.0), kHausdorffTolerance);
}

TEST(SurfaceDistance, IdenticalSurfacesAreAtZero) {
  // The same triangles, and the same square cut along the other diagonal
  // (the same point set, no face in common).
  TriangleSoup other;
  other.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  other.indices = {0, 1, 3, 1, 2, 3};
  DistanceResult same = measure_ok(square(0), square(0));
  DistanceResult recut = measure_ok(square(0), other);
  for (const DistanceResult* r : {&same, &recut}) {
    const auto& d = r->distance;
    EXPECT_NEAR(d.symmetric.hausdorff, 0, kHausdorffTolerance);
    EXPECT_NEAR(d.symmetric.mean, 0, kRounding);
    EXPECT_NEAR(d.symmetric.rms, 0, kRounding);
  }
  // Equal faces are matched exactly and skipped: exactly 0.
  EXPECT_EQ(same.distance.symmetric.hausdorff, 0.0);
  EXPECT_EQ(same.distance.symmetric.mean, 0.0);
}

TEST(SurfaceDistance, NonManifoldSoupsWithDegenerateTrianglesWork) {
  // A: the unit square, two fins on its edge y = 0 (three triangles on one
  // edge: not a manifold), fin corners (0,0,0) (1,0,0) (0.5,0,+-1), and a
  // triangle with a repeated corner (no area: left out). B: the square.
  //
  // A -> B: a fin point (x, 0, z) is nearest to (x, 0, 0) on the square's
  // edge, at |z|. Max 1 (the apexes). Each fin has area 1/2; the integral of
  // |z| over one is area * centroid height = 1/6 and of z^2 is
  // int_0^1 z^2 (1 - z) dz = 1/12 (width 1 - z at height z). Total area 2:
  // mean (2/6) / 2 = 1/6, RMS sqrt((2/12) / 2) = sqrt(1/12).
  // B -> A: the square is in A: 0.
  TriangleSoup a = square(0);
  a.positions.push_back({0.5f, 0, 1});
  a.positions.push_back({0.5f, 0, -1});
  a.indices.insert(a.indices.end(), {0, 1, 4, 1, 0, 5, 2, 2, 3});
  DistanceResult r = measure_ok(a, square(0));
  const auto& d = r.distance;
  EXPECT_EQ(d.a.triangle_count, 5u);
  EXPECT_EQ(d.a.degenerate_count, 1u);
  EXPECT_NEAR(d.a.area, 2.0, 1e-12);
  EXPECT_NEAR(d.a_to_b.hausdorff, 1.0, kHausdorffTolerance);
  EXPECT_NEAR(d.a_to_b.mean, 1.0 / 6, kRounding);
  EXPECT_NEAR(d.a_to_b.rms, std::sqrt(1.0 / 12), d.a_to_b.rms_error_bound);
  EXPECT_NEAR(d.b_to_a.hausdorff, 0, kHausdorffTolerance);
  EXPECT_NEAR(d.b_to_a.mean, 0, kRounding);
  // A's box now spans z in -1..1: diagonal sqrt(1 + 1 + 4).
  EXPECT_NEAR(d.diagonal, std::sqrt(6.0), 1e-12);
}

TEST(SurfaceDistance, SamplingFollowsTheDocumentedRule) {
  // The unit square: two triangles of area 1/2; with `samples` N each gets
  // m = round(sqrt(N / 2)) per side, m^2 points. The circumradius of the
  // triangle (0,0) (1,0) (1,1) about its centroid (2/3, 1/3) is the
  // distance to (0,0) or (1,1), sqrt(5) / 3 (the other triangle is
  // congruent), so both bounds are sqrt(5) / (3 m).
  for (size_t n : {size_t(1), size_t(2), size_t(50), size_t(1000), measure::kDefaultSamples}) {
    DistanceOptions o;
    o.samples = n;
    DistanceResult r = measure_ok(square(0), square(0.25f), o);
    const long m = std::max(1L, std::lround(std::sqrt(n / 2.0)));
    EXPECT_EQ(r.distance.a_to_b.sample_count, size_t(2 * m * m)) << n;
    EXPECT_NEAR(r.distance.a_to_b.mean_error_bound, std::sqrt(5.0) / (3 * m), 1e-12) << n;
    EXPECT_NEAR(r.distance.a_to_b.rms_error_bound, std::sqrt(5.0) / (3 * m), 1e-12) << n;
    // A constant distance is integrated exactly at any density.
    EXPECT_NEAR(r.distance.a_to_b.mean, 0.25, kRounding) << n;
  }
}

/// An n x n grid over [0,1]^2 (two triangles per cell, cut along the
/// cell's diagonal) of the height field z = 0.05 sin(3x + 1) cos(2y) + tilt x.
TriangleSoup smooth_grid(int n, double tilt) {
  TriangleSoup s;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      s.positions.push_back(
          {float(x), float(y), float(0.05 * std::sin(3 * x + 1) * std::cos(2 * y) + tilt * x)});
    }
  auto v = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      s.indices.insert(s.indices.end(),
                       {v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j), v(i + 1, j + 1), v(i, j + 1)});
  return s;
}

TEST(SurfaceDistance, HausdorffAgreesWithTheSampledMaximum) {
  // Two different triangulations of nearby height fields. The quadrature
  // points give an independent check of CGAL's bounded-error Hausdorff
  // distance H from both sides: the distance at any point is at most H, so
  // sampled_max <= H + bound; and the distance is 1-Lipschitz, so H is at
  // most the sampled maximum plus the largest sub-triangle circumradius,
  // here at most the grid triangles' own: sqrt(5)/3 times the cell size for
  // the flat right triangles, a few percent more for the slopes (below 0.2).
  TriangleSoup a = smooth_grid(17, 0), b = smooth_grid(30, 0.01);
  DistanceOptions o;
  o.samples = 1; // one point per triangle: the weakest check, the largest radii
  DistanceResult r = measure_ok(a, b, o);
  const auto& d = r.distance;
  const double radius[2] = {1.1 * std::sqrt(5.0) / 3 / 17, 1.1 * std::sqrt(5.0) / 3 / 30};
  int k = 0;
  for (const auto* dir : {&d.a_to_b, &d.b_to_a}) {
    EXPECT_GT(dir->hausdorff, 0);
    EXPECT_LE(dir->sampled_max, dir->hausdorff + d.hausdorff_error_bound);
    EXPECT_LE(dir->hausdorff, dir->sampled_max + radius[k++] + d.hausdorff_error_bound);
    EXPECT_LE(dir->mean, dir->rms);
    EXPECT_LE(dir->rms, dir->hausdorff + d.hausdorff_error_bound);
  }
  // The vertical gap between the two height fields is at most 0.01 (the
  // tilt) plus both grids' interpolation errors (below h^2/8 * |f''| * 2,
  // |f''| <= 0.05 * 13): the distance, never more than the vertical gap,
  // stays below 0.011 either way.
  EXPECT_LT(d.symmetric.hausdorff, 0.011);
  EXPECT_GT(d.symmetric.hausdorff, 0.005);
}

TEST(SurfaceDistance, IsDeterministic) {
  TriangleSoup a = smooth_grid(40, 0), b = smooth_grid(23, 0.02);
  DistanceResult first = measure_ok(a, b), second = measure_ok(a, b);
  DistanceOptions sequential;
  sequential.parallel = false;
  DistanceResult third = measure_ok(a, b, sequential);
  // Bit for bit, and whether or not the directions ran in parallel.
  for (const DistanceResult* r : {&second, &third}) {
    EXPECT_EQ(std::memcmp(&first.distance.a_to_b, &r->distance.a_to_b, sizeof first.distance.a_to_b), 0);
    EXPECT_EQ(std::memcmp(&first.distance.b_to_a, &r->distance.b_to_a, sizeof first.distance.b_to_a), 0);
    EXPECT_EQ(first.distance.symmetric.hausdorff, r->distance.symmetric.hausdorff);
  }
}

TEST(SurfaceDistance, BadInputsAreErrorsNotCrashes) {
  TriangleSoup bad = square(0);
  bad.indices[4] = 9;
  EXPECT_EQ(surface_distance(bad, square(0)).status.code, Status::Code::InvalidInput);
  EXPECT_EQ(surface_distance(square(0), bad).status.code, Status::Code::InvalidInput);
  TriangleSoup nan = square(0);
  nan.positions[1].x = NAN;
  EXPECT_FALSE(surface_distance(nan, square(0)).status.ok());
  TriangleSoup ragged = square(0);
  ragged.indices.pop_back();
  EXPECT_FALSE(surface_distance(ragged, square(0)).status.ok());

  // Nothing against something has no finite distance; nothing against
  // nothing is 0 (a triangle without area counts as nothing).
  TriangleSoup empty, flat = soup({{{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}}});
  EXPECT_FALSE(surface_distance(empty, square(0)).status.ok());
  EXPECT_FALSE(surface_distance(square(0), flat).status.ok());
  DistanceResult none = measure_ok(empty, flat);
  EXPECT_EQ(none.distance.symmetric.hausdorff, 0.0);
  EXPECT_EQ(none.distance.b.degenerate_count, 1u);

  DistanceOptions o;
  o.samples = 0;
  EXPECT_FALSE(surface_distance(square(0), square(1), o).status.ok());
  o.samples = 10;
  o.hausdorff_error = 0;
  EXPECT_FALSE(surface_distance(square(0), square(1), o).status.ok());
}

TEST(SurfaceDistance, SoupFromDocumentConcatenatesObjects) {
  Document doc;
  for (int k = 0; k < 2; ++k) {
    Object o;
    o.id = k;
    o.positions = {{0, 0, float(k)}, {1, 0, float(k)}, {0, 1, float(k)}};
    Group g;
    g.triangles.push_back(Triangle{{0, 1, 2}, 1});
    o.groups.push_back(g);
    doc.objects.push_back(o);
  }
  TriangleSoup s = measure::soup_from_document(doc);
  ASSERT_EQ(s.positions.size(), 6u);
  EXPECT_EQ(s.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(s.positions[3].z, 1.0f);
}

// ---- UV stretch -----------------------------------------------------------------

/// One object: the square with corners `q`, one group of two triangles
/// (0 1 2, 0 2 3) and one TI: stream per entry of `layers` (UVs per corner).
Document uv_document(const std::array<Vec3, 4>& q, const std::vector<std::array<Vec2, 4>>& layers) {
  Document doc;
  Object o;
  o.positions.assign(q.begin(), q.end());
  Group g;
  g.triangles = {Triangle{{0, 1, 2}, 1}, Triangle{{0, 2, 3}, 1}};
  for (size_t l = 0; l < layers.size(); ++l) {
    const uint32_t base = static_cast<uint32_t>(o.tex_coords.size());
    o.tex_coords.insert(o.tex_coords.end(), layers[l].begin(), layers[l].end());
    g.tex[l] = {{base, base + 1, base + 2}, {base, base + 2, base + 3}};
  }
  o.groups.push_back(g);
  doc.objects.push_back(o);
  EXPECT_EQ(check_document(doc), "");
  return doc;
}

const std::array<Vec3, 4> kFlat = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}};

TEST(UvStretch, AnIsometryHasStretchOne) {
  std::array<UvStretch, 2> s = uv_stretch(uv_document(kFlat, {{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}}));
  ASSERT_TRUE(s[0].present());
  EXPECT_FALSE(s[1].present());
  EXPECT_EQ(s[0].triangle_count, 2u);
  EXPECT_NEAR(s[0].l2, 1.0, 1e-12);
  EXPECT_NEAR(s[0].l2_normalized, 1.0, 1e-12);
  EXPECT_NEAR(s[0].l2_group_normalized, 1.0, 1e-12);
  EXPECT_NEAR(s[0].linf, 1.0, 1e-12);
  EXPECT_NEAR(s[0].surface_area, 1.0, 1e-12);
  EXPECT_NEAR(s[0].uv_area, 1.0, 1e-12);
}

TEST(UvStretch, UniformScaleDividesTheStretchButNotTheNormalizedOne) {
  // UV = 2 (x, y): a unit step in UV is half a unit on the surface, so both
  // singular values are 1/2: L2 = Linf = 1/2. UV area 4, surface area 1:
  // normalized 1/2 * sqrt(4 / 1) = 1.
  std::array<UvStretch, 2> s = uv_stretch(uv_document(kFlat, {{{{0, 0}, {2, 0}, {2, 2}, {0, 2}}}}));
  EXPECT_NEAR(s[0].l2, 0.5, 1e-12);
  EXPECT_NEAR(s[0].linf, 0.5, 1e-12);
  EXPECT_NEAR(s[0].uv_area, 4.0, 1e-12);
  EXPECT_NEAR(s[0].l2_normalized, 1.0, 1e-12);
}

TEST(UvStretch, AnisotropicAndTiltedMaps) {
  // UV = (2x, y): Ss = (1/2, 0, 0), St = (0, 1, 0): L2 = sqrt((1/4 + 1) / 2)
  // = sqrt(5/8), Linf = 1; UV area 2: normalized sqrt(5/8) * sqrt(2) = sqrt(5)/2.
  std::array<UvStretch, 2> an = uv_stretch(uv_document(kFlat, {{{{0, 0}, {2, 0}, {2, 1}, {0, 1}}}}));
  EXPECT_NEAR(an[0].l2, std::sqrt(5.0 / 8), 1e-12);
  EXPECT_NEAR(an[0].linf, 1.0, 1e-12);
  EXPECT_NEAR(an[0].l2_normalized, std::sqrt(5.0) / 2, 1e-12);
  EXPECT_NEAR(an[0].l2_group_normalized, std::sqrt(5.0) / 2, 1e-12); // one group: the same
  EXPECT_GT(an[0].l2_normalized, 1.0);

  // The tilted plane z = x with UV = (x, y) (a projection): Ss = (1, 0, 1),
  // St = (0, 1, 0): L2 = sqrt((2 + 1) / 2), Linf = sqrt(2); surface area
  // sqrt(2), UV area 1: normalized sqrt(3/2) * sqrt(1 / sqrt(2)).
  const std::array<Vec3, 4> tilted = {{{0, 0, 0}, {1, 0, 1}, {1, 1, 1}, {0, 1, 0}}};
  std::array<UvStretch, 2> ti = uv_stretch(uv_document(tilted, {{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}}));
  EXPECT_NEAR(ti[0].l2, std::sqrt(1.5), 1e-12);
  EXPECT_NEAR(ti[0].linf, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(ti[0].surface_area, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(ti[0].l2_normalized, std::sqrt(1.5) * std::sqrt(1 / std::sqrt(2.0)), 1e-12);
}

TEST(UvStretch, LayersMirroringAndDegenerateUvs) {
  // Layer 0: a mirrored isometry (u = -x): stretch 1, its area counted
  // positive. Layer 1: corners 0 1 2 3 at UV (0,0) (1,0) (2,0) (0,1). The
  // first triangle (0 1 2) has collinear UVs: no UV area, left out and
  // counted. The second (0 2 3): surface edges e1 = (1,1,0), e2 = (0,1,0)
  // at UV steps (2,0), (0,1), so Ss = e1 / 2 = (1/2,1/2,0), St = e2 =
  // (0,1,0): a = 1/2, b = 1/2, c = 1. L2 = sqrt((a + c) / 2) = sqrt(3/4);
  // Gamma^2, the larger eigenvalue of [[1/2,1/2],[1/2,1]], is (3 + sqrt(5)) / 4,
  // so Linf = (1 + sqrt(5)) / (2 sqrt(2)). Surface area 1/2, UV area 1:
  // normalized sqrt(3/4) * sqrt(2) = sqrt(3/2).
  std::array<UvStretch, 2> s = uv_stretch(
      uv_document(kFlat, {{{{0, 0}, {-1, 0}, {-1, 1}, {0, 1}}}, {{{0, 0}, {1, 0}, {2, 0}, {0, 1}}}}));
  ASSERT_TRUE(s[0].present());
  ASSERT_TRUE(s[1].present());
  EXPECT_NEAR(s[0].l2_normalized, 1.0, 1e-12);
  EXPECT_NEAR(s[0].uv_area, 1.0, 1e-12);
  EXPECT_EQ(s[0].degenerate_uv_count, 0u);
  EXPECT_EQ(s[1].triangle_count, 2u);
  EXPECT_EQ(s[1].degenerate_uv_count, 1u);
  EXPECT_NEAR(s[1].surface_area, 0.5, 1e-12);
  EXPECT_NEAR(s[1].uv_area, 1.0, 1e-12);
  EXPECT_NEAR(s[1].l2, std::sqrt(0.75), 1e-12);
  EXPECT_NEAR(s[1].linf, (1 + std::sqrt(5.0)) / (2 * std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(s[1].l2_normalized, std::sqrt(1.5), 1e-12);
}

TEST(UvStretch, UvsWithinFloatRoundingOfALineAreDegenerate) {
  // Corners one float step apart (floats near 0.5 are 2^-24 = 5.96e-8
  // apart): twice the UV area is e^2 = 3.6e-15, below the rule's 4 d
  // (|e1| + |e2|) = 4 * 2.98e-8 * 1.19e-7 = 1.4e-14 (d = 2^-24 * 0.5), so
  // the triangle counts as degenerate. The second triangle (0 2 3) gets
  // isometric UVs of its own and is measured as usual.
  const float e = 5.96e-8f;
  Document doc = uv_document(kFlat, {{{{0.5f, 0.5f}, {0.5f + e, 0.5f}, {0.5f, 0.5f + e}, {0, 1}}}});
  // Triangle 0 2 3 gets its own isometric UVs: (0,0) (1,1) (0,1).
  Object& o = doc.objects[0];
  const uint32_t base = static_cast<uint32_t>(o.tex_coords.size());
  o.tex_coords.insert(o.tex_coords.end(), {{0, 0}, {1, 1}, {0, 1}});
  o.groups[0].tex[0][1] = {base, base + 1, base + 2};
  ASSERT_EQ(check_document(doc), "");
  std::array<UvStretch, 2> s = uv_stretch(doc);
  EXPECT_EQ(s[0].triangle_count, 2u);
  EXPECT_EQ(s[0].degenerate_uv_count, 1u);
  EXPECT_NEAR(s[0].surface_area, 0.5, 1e-12);
  EXPECT_NEAR(s[0].l2, 1.0, 1e-12);
}

TEST(UvStretch, GroupNormalizationForgivesDensityDifferencesBetweenGroups) {
  // Two unit squares in two groups, one mapped at scale 1 (UV = (x, y)),
  // the other at scale 2 (UV = 2 (x, y)); each an isometry up to its scale.
  // Layer-wide: A = 2, sum A L2^2 = 1 * 1 + 1 * 1/4, so L2 = sqrt(5/8); UV
  // area 1 + 4 = 5: normalized sqrt(5/8) * sqrt(5/2) = 5/4. Per group both
  // are 1, so the group-normalized value is 1.
  Document doc = uv_document(kFlat, {{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}});
  Object& o = doc.objects[0];
  o.positions.insert(o.positions.end(), {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}});
  o.tex_coords.insert(o.tex_coords.end(), {{0, 0}, {2, 0}, {2, 2}, {0, 2}});
  Group g;
  g.id = 1;
  g.triangles = {Triangle{{4, 5, 6}, 1}, Triangle{{4, 6, 7}, 1}};
  g.tex[0] = {{4, 5, 6}, {4, 6, 7}};
  o.groups.push_back(g);
  ASSERT_EQ(check_document(doc), "");
  std::array<UvStretch, 2> s = uv_stretch(doc);
  EXPECT_NEAR(s[0].l2, std::sqrt(5.0 / 8), 1e-12);
  EXPECT_NEAR(s[0].l2_normalized, 1.25, 1e-12);
  EXPECT_NEAR(s[0].l2_group_normalized, 1.0, 1e-12);
  EXPECT_NEAR(s[0].linf, 1.0, 1e-12);
}

TEST(UvStretch, ASecondaryOnlyMaterialPutsItsStreamOnLayerOne) {
  // Tx: N, TS: Y: the only TI: line addresses the lighting map (layer 1).
  Document doc = uv_document(kFlat, {{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}});
  Material m;
  m.id = 0;
  m.primary.flag = Flag::No;
  m.secondary.flag = Flag::Yes;
  doc.materials.push_back(m);
  doc.objects[0].material_id = 0;
  std::array<UvStretch, 2> s = uv_stretch(doc);
  EXPECT_FALSE(s[0].present());
  ASSERT_TRUE(s[1].present());
  EXPECT_NEAR(s[1].l2, 1.0, 1e-12);
}

} // namespace
} // namespace aam
