// Sander et al.'s texture stretch per UV layer (see uv_stretch.h).
#include "uv_stretch.h"

#include <aam/aamio.h>

#include <algorithm>
#include <cmath>

namespace aam::measure {

namespace {

struct D3 {
  double x, y, z;
};

D3 sub(const Vec3& a, const Vec3& b) {
  return {double(a.x) - b.x, double(a.y) - b.y, double(a.z) - b.z};
}

double dot(const D3& a, const D3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

/// Accumulates one layer's sums, for the whole layer and per group.
struct Sums {
  UvStretch out;
  double weighted_l2_sq = 0; ///< sum of surface area * L2^2
  double group_sum = 0;      ///< sum over finished groups of area * normalized L2^2
  double group_area = 0, group_uv_area = 0, group_weighted_l2_sq = 0; ///< the current group

  /// Adds the triangle with corners q (surface) and uv (texture).
  void add(const Vec3 q[3], const Vec2 uv[3]) {
    const D3 e1 = sub(q[1], q[0]), e2 = sub(q[2], q[0]);
    const D3 n = {e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x};
    const double area = 0.5 * std::sqrt(dot(n, n));
    if (!(area > 0)) return; // no surface: weighs nothing
    ++out.triangle_count;
    const double s1 = double(uv[1].x) - uv[0].x, t1 = double(uv[1].y) - uv[0].y;
    const double s2 = double(uv[2].x) - uv[0].x, t2 = double(uv[2].y) - uv[0].y;
    const double det = s1 * t2 - s2 * t1; // twice the signed UV area
    // note: each float UV is within d / 2 of the value meant; moving the
    // corners that much changes det by at most about 2 d (|e1| + |e2|).
    // Twice that is noise, not a UV triangle.
    float largest = 0;
    for (int k = 0; k < 3; ++k)
      largest = std::max({largest, std::abs(uv[k].x), std::abs(uv[k].y)});
    const double d = std::ldexp(std::max(double(largest), 1e-30), -24);
    if (std::abs(det) <= 4 * d * (std::hypot(s1, t1) + std::hypot(s2, t2))) {
      ++out.degenerate_uv_count;
      return;
    }
    // S(uv[0] + (s, t)) = q0 + Ss s + St t with Ss s1 + St t1 = e1 and
    // Ss s2 + St t2 = e2 (Sander et al., eq. 2, in edge form).
    const D3 ss = {(e1.x * t2 - e2.x * t1) / det, (e1.y * t2 - e2.y * t1) / det,
                   (e1.z * t2 - e2.z * t1) / det};
    const D3 st = {(e2.x * s1 - e1.x * s2) / det, (e2.y * s1 - e1.y * s2) / det,
                   (e2.z * s1 - e1.z * s2) / det};
    const double a = dot(ss, ss), b = dot(ss, st), c = dot(st, st);
    const double gamma_max = std::sqrt(0.5 * ((a + c) + std::sqrt((a - c) * (a - c) + 4 * b * b)));
    out.surface_area += area;
    out.uv_area += 0.5 * std::abs(det);
    weighted_l2_sq += area * 0.5 * (a + c);
    group_area += area;
    group_uv_area += 0.5 * std::abs(det);
    group_weighted_l2_sq += area * 0.5 * (a + c);
    out.linf = std::max(out.linf, gamma_max);
  }

  /// Ends the current group: its normalized L2^2 is (W / A) * (Auv / A).
  void end_group() {
    if (group_area > 0) group_sum += group_weighted_l2_sq * group_uv_area / group_area;
    group_area = group_uv_area = group_weighted_l2_sq = 0;
  }

  UvStretch finish() const {
    UvStretch r = out;
    if (r.surface_area > 0) {
      r.l2 = std::sqrt(weighted_l2_sq / r.surface_area);
      r.l2_normalized = r.l2 * std::sqrt(r.uv_area / r.surface_area);
      r.l2_group_normalized = std::sqrt(group_sum / r.surface_area);
    }
    return r;
  }
};

} // namespace

std::array<UvStretch, 2> uv_stretch(const Document& doc) {
  Sums sums[2];
  for (const Object& o : doc.objects)
    for (const Group& g : o.groups) {
      const int streams = g.tex_stream_count();
      const Material* material = group_material(doc, o, g);
      for (int s = 0; s < streams; ++s) {
        const int layer = texture_layer_of_stream(material, streams, s);
        if (layer < 0 || layer > 1) continue;
        for (size_t t = 0; t < g.triangles.size(); ++t) {
          Vec3 q[3];
          Vec2 uv[3];
          for (int k = 0; k < 3; ++k) {
            q[k] = o.positions[g.triangles[t].v[k]];
            uv[k] = o.tex_coords[g.tex[s][t][k]];
          }
          sums[layer].add(q, uv);
        }
        sums[layer].end_group();
      }
    }
  return {sums[0].finish(), sums[1].finish()};
}

} // namespace aam::measure
