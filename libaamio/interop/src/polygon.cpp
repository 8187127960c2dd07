// Polygon triangulation (see polygon.h).
//
// Convexity is judged in 3D against the Newell normal, which is robust for
// the slightly non-planar quads scans and modelers write; ear clipping then
// works on a 2D projection that keeps the polygon's winding (the axis the
// normal points along most is dropped, and the other two are ordered so that
// the polygon is counter-clockwise). Everything is in double from the
// floats, relative to the first corner, so large coordinates do not cancel.
#include "polygon.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace aam::interop::detail {
namespace {

using V3 = std::array<double, 3>;

V3 sub(const Vec3& a, const Vec3& b) {
  return {double(a.x) - double(b.x), double(a.y) - double(b.y), double(a.z) - double(b.z)};
}
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const V3& a, const V3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// A corner turning less than this (as the sine of the turn, against the
/// edges' lengths) the wrong way still counts as convex: rounding on a
/// straight run of corners must not send an ordinary quad to ear clipping.
constexpr double kStraight = 1e-7;

/// Ear clipping counts orientations within this many float roundings of
/// zero as zero (see ear_clip).
constexpr double kRoundingUlps = 8;

/// Ear searches stop after this many steps per corner (plus a constant for
/// small polygons), so a hostile polygon of a million concave corners costs
/// a bounded multiple of its size, not its square.
constexpr size_t kWorkPerCorner = 64;
constexpr size_t kWorkConstant = 4096;

constexpr double kPi = 3.14159265358979323846;

} // namespace

bool PolygonTriangulator::triangulate(const Vec3* points, size_t n, std::vector<CornerTriangle>& out) {
  if (n < 3) return false;
  if (n == 3) {
    out.push_back({0, 1, 2});
    return false;
  }
  // Newell's normal, relative to corner 0: twice the area vector.
  V3 normal{0, 0, 0};
  for (size_t i = 0; i < n; ++i) {
    const V3 a = sub(points[i], points[0]);
    const V3 b = sub(points[(i + 1) % n], points[0]);
    normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
    normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
    normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double length = std::sqrt(dot(normal, normal));
  if (!(length > 0) || !std::isfinite(length)) {
    fan(n, out); // no plane to judge in: zero area, or collinear corners
    return true;
  }
  const V3 unit{normal[0] / length, normal[1] / length, normal[2] / length};

  bool convex = true;
  double turning = 0;
  for (size_t i = 0; i < n && convex; ++i) {
    const V3 e1 = sub(points[i], points[(i + n - 1) % n]);
    const V3 e2 = sub(points[(i + 1) % n], points[i]);
    const double turn = dot(cross(e1, e2), unit);
    const double scale = std::sqrt(dot(e1, e1) * dot(e2, e2));
    if (turn < -kStraight * scale) convex = false;
    // Only 5 or more corners can wind twice with every turn the same way
    // (a pentagram); 4 turns below pi each cannot reach 4 pi.
    if (n >= 5 && scale > 0) turning += std::atan2(std::max(turn, 0.0), dot(e1, e2));
  }
  if (convex && n >= 5 && turning > 3 * kPi) convex = false;
  if (convex) {
    fan(n, out);
    return false;
  }
  ear_clip(points, n, normal, out);
  return true;
}

void PolygonTriangulator::fan(size_t n, std::vector<CornerTriangle>& out) {
  for (size_t k = 2; k < n; ++k)
    out.push_back({0, static_cast<uint32_t>(k - 1), static_cast<uint32_t>(k)});
}

void PolygonTriangulator::ear_clip(const Vec3* points, size_t n, const std::array<double, 3>& normal,
                                   std::vector<CornerTriangle>& out) {
  // The projection: drop the axis the normal points along most, order the
  // other two so that the polygon winds counter-clockwise.
  const double ax = std::fabs(normal[0]), ay = std::fabs(normal[1]), az = std::fabs(normal[2]);
  int u = 0, v = 1;
  if (az >= ax && az >= ay) {
    u = 0, v = 1;
    if (normal[2] < 0) std::swap(u, v);
  } else if (ax >= ay) {
    u = 1, v = 2;
    if (normal[0] < 0) std::swap(u, v);
  } else {
    u = 2, v = 0;
    if (normal[1] < 0) std::swap(u, v);
  }
  plane_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const V3 d = sub(points[i], points[0]);
    plane_[i] = {d[static_cast<size_t>(u)], d[static_cast<size_t>(v)]};
  }
  auto orient = [&](uint32_t a, uint32_t b, uint32_t c) {
    const Point2 &p = plane_[a], &q = plane_[b], &r = plane_[c];
    return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
  };
  // Orientations within the rounding of the float corners count as zero: a
  // corner on a diagonal (the inner corner of an L) is still on it after the
  // polygon was turned and stored as floats, so it still blocks that ear,
  // and a corner on a straight run is no ear. The rounding is relative to
  // the coordinates' magnitude, the orientation scales with the extent.
  double extent = 0, magnitude = 0;
  for (const Point2& p : plane_)
    extent = std::max({extent, std::fabs(p.x), std::fabs(p.y)});
  for (size_t i = 0; i < n; ++i)
    magnitude = std::max({magnitude, double(std::fabs(points[i].x)), double(std::fabs(points[i].y)),
                          double(std::fabs(points[i].z))});
  const double tolerance = kRoundingUlps * double(FLT_EPSILON) * extent * std::max(extent, magnitude);
  auto same = [&](uint32_t a, uint32_t b) {
    return plane_[a].x == plane_[b].x && plane_[a].y == plane_[b].y;
  };

  prev_.resize(n);
  next_.resize(n);
  reflex_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    prev_[i] = static_cast<uint32_t>((i + n - 1) % n);
    next_[i] = static_cast<uint32_t>((i + 1) % n);
  }
  for (uint32_t i = 0; i < n; ++i)
    reflex_[i] = orient(prev_[i], i, next_[i]) <= tolerance;

  const size_t budget = kWorkPerCorner * n + kWorkConstant;
  size_t work = 0;
  // An ear: a convex corner whose triangle holds no reflex corner (for a
  // simple polygon, a convex corner inside would imply a reflex one too).
  auto is_ear = [&](uint32_t b) {
    const uint32_t a = prev_[b], c = next_[b];
    for (uint32_t j = next_[c]; j != a; j = next_[j]) {
      ++work;
      if (!reflex_[j] || same(j, a) || same(j, b) || same(j, c)) continue;
      if (orient(a, b, j) >= -tolerance && orient(b, c, j) >= -tolerance && orient(c, a, j) >= -tolerance)
        return false;
    }
    return true;
  };

  size_t left = n;
  uint32_t i = 0;
  size_t misses = 0;
  while (left > 3 && misses <= left && work <= budget) {
    ++work;
    if (reflex_[i] || !is_ear(i)) {
      i = next_[i];
      ++misses;
      continue;
    }
    const uint32_t a = prev_[i], c = next_[i];
    out.push_back({a, i, c});
    next_[a] = c;
    prev_[c] = a;
    --left;
    reflex_[a] = orient(prev_[a], a, c) <= tolerance;
    reflex_[c] = orient(a, c, next_[c]) <= tolerance;
    i = c;
    misses = 0;
  }
  // The last triangle, or the fan of what no ear could be found in, from
  // the lowest corner number left (so that the fallback is deterministic).
  uint32_t first = i;
  for (uint32_t j = next_[i]; j != i; j = next_[j])
    first = std::min(first, j);
  for (uint32_t b = next_[first], c = next_[b]; c != first; b = c, c = next_[c])
    out.push_back({first, b, c});
}

} // namespace aam::interop::detail
