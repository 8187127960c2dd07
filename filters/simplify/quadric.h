// Quadric error metrics for the simplify core (see simplify_core.cpp for the
// reasons): plane quadrics (Garland & Heckbert 1997), edge constraint planes,
// and Hoppe's attribute quadrics (1999), in double precision.
#pragma once

#include <cmath>
#include <cstddef>

namespace aam::filters::simplify_core {

/// E(p) = p^T A p + 2 b.p + c, with A symmetric; w is the sum of the weights
/// (areas) that went into it.
struct Quadric {
  double a00 = 0, a11 = 0, a22 = 0, a01 = 0, a02 = 0, a12 = 0;
  double b0 = 0, b1 = 0, b2 = 0;
  double c = 0;
  double w = 0;
};

inline void quadric_add(Quadric& q, const Quadric& r) {
  q.a00 += r.a00;
  q.a11 += r.a11;
  q.a22 += r.a22;
  q.a01 += r.a01;
  q.a02 += r.a02;
  q.a12 += r.a12;
  q.b0 += r.b0;
  q.b1 += r.b1;
  q.b2 += r.b2;
  q.c += r.c;
  q.w += r.w;
}

inline Quadric quadric_sum(const Quadric& q, const Quadric& r) {
  Quadric s = q;
  quadric_add(s, r);
  return s;
}

/// The squared distance to the plane n.p + d = 0 (n unit), times `weight`.
inline Quadric quadric_plane(double nx, double ny, double nz, double d, double weight) {
  Quadric q;
  q.a00 = weight * nx * nx;
  q.a11 = weight * ny * ny;
  q.a22 = weight * nz * nz;
  q.a01 = weight * nx * ny;
  q.a02 = weight * nx * nz;
  q.a12 = weight * ny * nz;
  q.b0 = weight * nx * d;
  q.b1 = weight * ny * d;
  q.b2 = weight * nz * d;
  q.c = weight * d * d;
  q.w = weight;
  return q;
}

inline double quadric_eval(const Quadric& q, double x, double y, double z) {
  const double ax = q.a00 * x + q.a01 * y + q.a02 * z;
  const double ay = q.a01 * x + q.a11 * y + q.a12 * z;
  const double az = q.a02 * x + q.a12 * y + q.a22 * z;
  return x * ax + y * ay + z * az + 2.0 * (q.b0 * x + q.b1 * y + q.b2 * z) + q.c;
}

/// The minimiser of q + lambda * |p - m|^2 with lambda = kRegularization *
/// trace(A) (Tikhonov regularisation towards m): where A is well conditioned
/// that is q's own minimiser (moved by a relative 1e-3 at most along its
/// weakest directions), and along directions where q is flat (a plane, a
/// crease) it is the point nearest to m, so planar and cylindrical regions
/// get a stable position instead of a division by zero. Returns false when A
/// is zero (no geometry).
inline bool quadric_minimize(const Quadric& q, const double m[3], double out[3]) {
  constexpr double kRegularization = 1e-3;
  const double trace = q.a00 + q.a11 + q.a22;
  if (!(trace > 0)) return false;
  const double lambda = kRegularization * trace;
  const double a00 = q.a00 + lambda, a11 = q.a11 + lambda, a22 = q.a22 + lambda;
  const double a01 = q.a01, a02 = q.a02, a12 = q.a12;
  // A' p = -(b - lambda m)
  const double r0 = lambda * m[0] - q.b0, r1 = lambda * m[1] - q.b1, r2 = lambda * m[2] - q.b2;
  const double c00 = a11 * a22 - a12 * a12;
  const double c01 = a02 * a12 - a01 * a22;
  const double c02 = a01 * a12 - a02 * a11;
  const double det = a00 * c00 + a01 * c01 + a02 * c02;
  if (!(det > 0)) return false;
  const double c11 = a00 * a22 - a02 * a02;
  const double c12 = a01 * a02 - a00 * a12;
  const double c22 = a00 * a11 - a01 * a01;
  const double inv = 1.0 / det;
  out[0] = (c00 * r0 + c01 * r1 + c02 * r2) * inv;
  out[1] = (c01 * r0 + c11 * r1 + c12 * r2) * inv;
  out[2] = (c02 * r0 + c12 * r1 + c22 * r2) * inv;
  return true;
}

/// Per wedge attribute quadric (Hoppe 1999): for each attribute j, the sum
/// over the wedge's faces of area * (g_j . p + d_j - s_j)^2, where g_j . p +
/// d_j is the face's linear interpolation of attribute j. Stored as
///   `q`   the terms without s (weighted by the attribute weights squared),
///   `alpha` the sum of the areas (the s_j^2 coefficient before weighting),
///   `g[4j..4j+3]` = sum area * (g_j, d_j), unweighted.
/// The error of (p, s) is
///   q(p) + sum_j weight_j^2 * (alpha s_j^2 - 2 s_j (G_j . p + D_j)),
/// and for a fixed p the best s_j is (G_j . p + D_j) / alpha, whatever the
/// weight (so a weight of 0 still predicts the attribute).
constexpr size_t kMaxAttributes = 4;

struct AttributeQuadric {
  Quadric q;
  double alpha = 0;
  double g[4 * kMaxAttributes] = {};
};

inline void attribute_add(AttributeQuadric& a, const AttributeQuadric& b, size_t k) {
  quadric_add(a.q, b.q);
  a.alpha += b.alpha;
  for (size_t i = 0; i < 4 * k; ++i)
    a.g[i] += b.g[i];
}

} // namespace aam::filters::simplify_core
