// Triangulating one polygon of a mesh file (OBJ faces): the fan from the
// first corner when the polygon is convex, which is what OpenMesh's TriMesh
// and the PLY/OFF readers do, so ordinary files keep the triangles they had;
// ear clipping in the polygon's own plane otherwise.
#pragma once

#include <aam/document.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace aam::interop::detail {

/// One triangle of a polygon, as three of its corner numbers (0..n-1).
using CornerTriangle = std::array<uint32_t, 3>;

/// Splits polygons into triangles, reusing its scratch memory from one
/// polygon to the next (a reader keeps one).
class PolygonTriangulator {
public:
  /// Appends to `out` the n - 2 triangles of the polygon whose corners are
  /// at `points[0..n-1]` (n >= 3), as corner numbers, each wound like the
  /// polygon:
  /// - a triangle as it is; a convex polygon (every corner turns the same
  ///   way about its Newell normal, within 1e-7 of a straight angle, and
  ///   the outline winds once) as the fan (0,1,2), (0,2,3), ...;
  /// - any other polygon is projected onto the plane of its Newell normal
  ///   and ear-clipped: an ear is a corner turning the polygon's way whose
  ///   triangle holds no other corner (a corner at the same point as one
  ///   of the triangle's does not count), taken in corner order from the
  ///   last ear, so the result depends on the input only;
  /// - where no ear is left (a degenerate or self-intersecting outline, a
  ///   polygon of zero area) or the search exceeds a work bound linear in
  ///   n (only huge concave polygons), what is left becomes the fan from
  ///   its first remaining corner.
  /// Returns true when the polygon was not convex (ear clipping ran).
  /// Cost: O(n) for a convex polygon; ear clipping O(n * r) for r reflex
  /// corners, bounded by the work bound.
  bool triangulate(const Vec3* points, size_t n, std::vector<CornerTriangle>& out);

private:
  struct Point2 {
    double x, y;
  };
  void fan(size_t n, std::vector<CornerTriangle>& out);
  void ear_clip(const Vec3* points, size_t n, const std::array<double, 3>& normal,
                std::vector<CornerTriangle>& out);

  std::vector<Point2> plane_;
  std::vector<uint32_t> prev_, next_;
  std::vector<uint8_t> reflex_;
};

} // namespace aam::interop::detail
