// The lightmap UV layer: charts, parameterization, packing (contract in
// atlas.h), and the check of existing layer-1 UVs.
//
// Why the algorithm is what it is:
// - Charts start as the pieces the issue names (smoothing, material and
//   angle borders) and are split only when their parameterization is bad,
//   never merged: a lightmap must not interpolate across a hard edge, and
//   inside one smooth piece the cheapest seam is no seam. Splitting grows two
//   regions from the two most different normals (a 2-means on normals, kept
//   connected), so a tube splits into two half-tubes and a sphere into caps:
//   the cuts follow curvature, where a conformal map needs them.
// - LSCM (free border) is conformal, so its distortion is mostly area, which
//   the normalized L2 stretch measures (weakly: see max_stretch). Closed
//   pieces, higher genus, pieces whose normals leave a hemisphere and very
//   large pieces are split before any solve: they could not be flattened
//   well, and a large solve wasted is the expensive case.
// - A chart is accepted only when no part of it comes close to another part
//   it is not connected to: T-junctions in exporters' meshes put a vertex
//   exactly on another triangle's edge, and the rotation, scaling and
//   rounding after the check would turn that contact into an overlap.
// - Packing is of bounding rectangles (stb_rect_pack); what lifts the fill
//   is in the rectangles: charts rotated to their minimal box and standing,
//   a few packing orders tried, the scale bisected to the largest that fits,
//   and long charts (which alone set the scale) cut.
// - Output UVs are snapped to multiples of 2^-24 (exact in float): the
//   final overlap count is then exact in 64-bit integers, and what the
//   snapping breaks (a sliver flipping) is found and repaired.
// - Determinism: every order is an index order (sorts tie-break on indices,
//   priority queues on (cost, index)); no hash container is iterated.
#include "bake/atlas.h"

#include "bake/chart_param.h"
#include "common/union_find.h"

#include <aam/queries.h>

#include <stb_rect_pack.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <tuple>
#include <utility>

namespace aam::filters::baker {

namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
constexpr double kPi = 3.14159265358979323846;
/// Flat (mask 0) faces join only coplanar neighbours: normals within this.
constexpr double kFlatAngleDeg = 1.0;
/// A piece whose normals leave this cone around their mean is split before
/// parameterizing (beyond a hemisphere nothing flattens well).
constexpr double kMaxConeDeg = 90.0;
/// Larger pieces are split before parameterizing: LSCM's sparse solve grows
/// faster than linearly (about 0.3 s for 20k triangles, 8 s and 350 MB for
/// 200k on the project's machine), and a lightmap chart that large gains
/// nothing from being one.
constexpr size_t kMaxChartTriangles = 16384;
/// Below this normal spread a split is by distance, not by normals.
constexpr double kSpatialSplitDeg = 10.0;
/// The output grid: UVs are multiples of 1 / kGrid.
constexpr double kGrid = 16777216.0; // 2^24
/// More pages than this are refused (an explicit texel size far too small).
constexpr size_t kMaxPages = 4096;
/// Footprint margin in texels: a chart's box is kept this far inside its
/// footprint, far more than the snapping moves a corner (res * 2^-25 texels).
constexpr double kMargin = 0.01;

struct D2 {
  double x = 0, y = 0;
};
struct D3 {
  double x = 0, y = 0, z = 0;
};
D3 operator-(const D3& a, const D3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
D3 operator+(const D3& a, const D3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
D3 operator*(double s, const D3& a) {
  return {s * a.x, s * a.y, s * a.z};
}
double dot(const D3& a, const D3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
D3 cross(const D3& a, const D3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double norm(const D3& a) {
  return std::sqrt(dot(a, a));
}

// ---- faces ---------------------------------------------------------------------------------------

/// One triangle of the document with what charting needs.
struct Face {
  uint32_t object = 0;
  uint32_t group = 0;
  uint32_t w[3] = {0, 0, 0}; ///< welded vertex of each corner (object-local)
  D3 p[3];                   ///< corner positions (world units)
  D3 n;                      ///< unit normal (zero when degenerate)
  double area = 0;
  uint32_t mask = 0;
  bool degenerate = false;
};

/// Per vertex the lowest index with equal coordinates (0.0 equals -0.0);
/// non-finite positions stay alone.
std::vector<uint32_t> weld_positions(const std::vector<Vec3>& positions) {
  const size_t n = positions.size();
  std::vector<uint32_t> order(n), canonical(n);
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](uint32_t i) {
    const Vec3& p = positions[i];
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    // note: + 0.0f turns -0.0 into +0.0; non-finite keys sort last by index.
    return std::make_tuple(!finite, finite ? p.x + 0.0f : 0.0f, finite ? p.y + 0.0f : 0.0f,
                           finite ? p.z + 0.0f : 0.0f, finite ? 0u : i);
  };
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const auto ka = key(a), kb = key(b);
    return ka != kb ? ka < kb : a < b;
  });
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && key(order[j]) == key(order[i]))
      ++j;
    for (size_t k = i; k < j; ++k)
      canonical[order[k]] = order[i]; // order[i] is the lowest index of the run
    i = j;
  }
  return canonical;
}

/// The world position of a vertex: as stored, times the TM's scale when the
/// object has one.
D3 world_position(const Object& object, uint32_t v) {
  const Vec3& p = object.positions[v];
  D3 q{p.x, p.y, p.z};
  if (object.transform) {
    const auto& tm = *object.transform;
    q = {q.x * tm[12], q.y * tm[13], q.z * tm[14]};
  }
  return q;
}

// ---- exact-enough 2D helpers ---------------------------------------------------------------------

/// The positive-area overlap of two triangles whose vertices have exact
/// orientation signs `orient(a, b, c)` and own signs sa, sb (non-zero): the
/// interiors intersect iff no edge line of either separates them (for
/// convex polygons a separating line, if any, can be taken through an edge).
template <class P, class Orient>
bool triangles_overlap(const std::array<P, 3>& a, int sa, const std::array<P, 3>& b, int sb,
                       const Orient& orient) {
  for (int k = 0; k < 3; ++k) {
    bool inside = false;
    for (int q = 0; q < 3 && !inside; ++q)
      inside = sa * orient(a[k], a[(k + 1) % 3], b[q]) > 0;
    if (!inside) return false;
  }
  for (int k = 0; k < 3; ++k) {
    bool inside = false;
    for (int q = 0; q < 3 && !inside; ++q)
      inside = sb * orient(b[k], b[(k + 1) % 3], a[q]) > 0;
    if (!inside) return false;
  }
  return true;
}

/// Calls visit(j, i) for every pair j < i of the boxes (min x, min y, max
/// x, max y) that overlap or touch, skipping boxes with active[k] == 0; i
/// ascending and j ascending per i; visit returns false to stop. A uniform
/// grid over the boxes limits the pairs looked at.
template <class Visit>
void box_pairs(const std::vector<std::array<double, 4>>& box, const std::vector<char>& active,
               const Visit& visit) {
  const size_t n = box.size();
  if (n < 2) return;
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (size_t i = 0; i < n; ++i) {
    if (!active[i]) continue;
    lo_x = std::min(lo_x, box[i][0]);
    lo_y = std::min(lo_y, box[i][1]);
    hi_x = std::max(hi_x, box[i][2]);
    hi_y = std::max(hi_y, box[i][3]);
  }
  if (!(lo_x <= hi_x)) return;
  // Grid: about one box per cell, fewer cells when big boxes would register
  // in too many of them.
  size_t cells = std::max<size_t>(1, std::min<size_t>(2048, size_t(std::ceil(std::sqrt(double(n))))));
  const double span_x = std::max(hi_x - lo_x, 1e-300), span_y = std::max(hi_y - lo_y, 1e-300);
  auto range = [&](size_t g, const std::array<double, 4>& b) {
    auto cell = [&](double v, double lo, double span) {
      const double c = std::floor((v - lo) / span * double(g));
      return size_t(std::clamp(c, 0.0, double(g - 1)));
    };
    return std::array<size_t, 4>{cell(b[0], lo_x, span_x), cell(b[1], lo_y, span_y), cell(b[2], lo_x, span_x),
                                 cell(b[3], lo_y, span_y)};
  };
  for (;;) {
    size_t entries = 0;
    for (size_t i = 0; i < n; ++i)
      if (active[i]) {
        const auto r = range(cells, box[i]);
        entries += (r[2] - r[0] + 1) * (r[3] - r[1] + 1);
      }
    if (cells == 1 || entries <= 16 * n) break;
    cells = (cells + 1) / 2;
  }
  std::vector<size_t> start(cells * cells + 1, 0);
  for (size_t i = 0; i < n; ++i)
    if (active[i]) {
      const auto r = range(cells, box[i]);
      for (size_t y = r[1]; y <= r[3]; ++y)
        for (size_t x = r[0]; x <= r[2]; ++x)
          ++start[y * cells + x + 1];
    }
  for (size_t c = 0; c < cells * cells; ++c)
    start[c + 1] += start[c];
  std::vector<uint32_t> items(start.back());
  std::vector<size_t> fill(start.begin(), start.end() - 1);
  for (size_t i = 0; i < n; ++i)
    if (active[i]) {
      const auto r = range(cells, box[i]);
      for (size_t y = r[1]; y <= r[3]; ++y)
        for (size_t x = r[0]; x <= r[2]; ++x)
          items[fill[y * cells + x]++] = uint32_t(i);
    }
  std::vector<uint32_t> stamp(n, kNone), hits;
  for (size_t i = 0; i < n; ++i) {
    if (!active[i]) continue;
    const auto r = range(cells, box[i]);
    hits.clear();
    for (size_t y = r[1]; y <= r[3]; ++y)
      for (size_t x = r[0]; x <= r[2]; ++x) {
        const size_t c = y * cells + x;
        for (size_t e = start[c]; e < start[c + 1]; ++e) {
          const uint32_t j = items[e];
          if (j >= i) break; // items of a cell are in index order
          if (stamp[j] == i) continue;
          stamp[j] = uint32_t(i);
          const auto &a = box[i], &b = box[j];
          if (a[2] < b[0] || b[2] < a[0] || a[3] < b[1] || b[3] < a[1]) continue;
          hits.push_back(j);
        }
      }
    std::sort(hits.begin(), hits.end());
    for (uint32_t j : hits)
      if (!visit(j, uint32_t(i))) return;
  }
}

/// Finds the pairs (j, i), j < i, of triangles of `tris` overlapping with
/// positive area. `found(j, i)` is called per pair, i ascending and j
/// ascending per i; it returns false to stop. P has members x, y
/// convertible to double.
template <class P, class Orient, class Found>
void find_overlaps(const std::vector<std::array<P, 3>>& tris, const Orient& orient, const Found& found) {
  const size_t n = tris.size();
  std::vector<int> sign(n);
  std::vector<char> active(n);
  std::vector<std::array<double, 4>> box(n);
  for (size_t i = 0; i < n; ++i) {
    sign[i] = orient(tris[i][0], tris[i][1], tris[i][2]);
    active[i] = sign[i] != 0;
    auto& b = box[i];
    b = {double(tris[i][0].x), double(tris[i][0].y), double(tris[i][0].x), double(tris[i][0].y)};
    for (int k = 1; k < 3; ++k) {
      b[0] = std::min(b[0], double(tris[i][k].x));
      b[1] = std::min(b[1], double(tris[i][k].y));
      b[2] = std::max(b[2], double(tris[i][k].x));
      b[3] = std::max(b[3], double(tris[i][k].y));
    }
  }
  box_pairs(box, active, [&](uint32_t j, uint32_t i) {
    const auto &a = box[i], &b = box[j];
    if (a[2] <= b[0] || b[2] <= a[0] || a[3] <= b[1] || b[3] <= a[1]) return true; // only touching
    if (!triangles_overlap(tris[j], sign[j], tris[i], sign[i], orient)) return true;
    return found(j, i);
  });
}

/// The distance from p to the closed triangle t (0 inside), in double.
double point_triangle_distance(const D2& p, const std::array<D2, 3>& t) {
  auto side = [](const D2& a, const D2& b, const D2& q) {
    return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
  };
  const double s0 = side(t[0], t[1], p), s1 = side(t[1], t[2], p), s2 = side(t[2], t[0], p);
  if ((s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0)) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const D2 &a = t[k], &b = t[(k + 1) % 3];
    const double dx = b.x - a.x, dy = b.y - a.y, l = dx * dx + dy * dy;
    const double u = l > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(p.x - (a.x + u * dx), p.y - (a.y + u * dy)));
  }
  return best;
}

struct I2 {
  int64_t x = 0, y = 0;
};
int orient_int(const I2& a, const I2& b, const I2& c) {
  // note: coordinates are at most 2^24, so every product fits in 64 bits.
  const int64_t d = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  return d > 0 ? 1 : d < 0 ? -1 : 0;
}
int orient_exact(const D2& a, const D2& b, const D2& c) {
  return detail::orientation(a.x, a.y, b.x, b.y, c.x, c.y);
}

/// The normalized Sander stretch sums of one triangle: adds surface area,
/// UV area and area * L2^2; returns Gamma (0 when the UV triangle is flat).
struct StretchSums {
  double area = 0, uv_area = 0, weighted = 0, gamma_max = 0;
  size_t flat = 0;
  void add(const D3 q[3], const D2 uv[3]) {
    const D3 e1 = q[1] - q[0], e2 = q[2] - q[0];
    const double a3 = 0.5 * norm(cross(e1, e2));
    if (!(a3 > 0)) return;
    const double s1 = uv[1].x - uv[0].x, t1 = uv[1].y - uv[0].y;
    const double s2 = uv[2].x - uv[0].x, t2 = uv[2].y - uv[0].y;
    const double det = s1 * t2 - s2 * t1;
    if (det == 0) {
      ++flat;
      return;
    }
    const D3 ss = (1 / det) * D3{e1.x * t2 - e2.x * t1, e1.y * t2 - e2.y * t1, e1.z * t2 - e2.z * t1};
    const D3 st = (1 / det) * D3{e2.x * s1 - e1.x * s2, e2.y * s1 - e1.y * s2, e2.z * s1 - e1.z * s2};
    const double a = dot(ss, ss), b = dot(ss, st), c = dot(st, st);
    const double gamma = std::sqrt(0.5 * ((a + c) + std::sqrt((a - c) * (a - c) + 4 * b * b)));
    area += a3;
    uv_area += 0.5 * std::abs(det);
    weighted += a3 * 0.5 * (a + c);
    gamma_max = std::max(gamma_max, gamma);
  }
  double l2() const { return area > 0 ? std::sqrt(weighted / area) * std::sqrt(uv_area / area) : 0; }
  double linf() const { return area > 0 ? gamma_max * std::sqrt(uv_area / area) : 0; }
};

// ---- charting ------------------------------------------------------------------------------------

/// A finished chart before packing: its faces and each corner's UV in world
/// units (area-preserving on average), rotated and moved to [0, w] x [0, h].
struct Chart {
  uint32_t object = 0;
  std::vector<uint32_t> faces;
  std::vector<std::array<D2, 3>> uv;
  double w = 0, h = 0;
  double area = 0;
};

struct Counters {
  size_t failed = 0, post_processed = 0, stretch_splits = 0, topology_splits = 0;
};

class Charter {
public:
  /// eps: the world distance below which two parts of a chart count as
  /// touching (see make_atlas).
  Charter(const std::vector<Face>& faces, const std::vector<std::array<uint32_t, 3>>& link,
          const AtlasOptions& options, double eps)
      : faces_(faces), link_(link), options_(options), eps_(eps), stamp_(faces.size(), kNone),
        local_(faces.size(), 0) {}

  /// Cuts the connected piece `piece` (face indices, ascending) into charts
  /// appended to `out`. `charted(n)` is told of every n faces that end in
  /// a chart; when it returns false the run stops (false).
  template <class Charted>
  bool run(std::vector<uint32_t> piece, std::vector<Chart>* out, Counters* counters, const Charted& charted) {
    std::vector<std::vector<uint32_t>> stack;
    stack.push_back(std::move(piece));
    while (!stack.empty()) {
      std::vector<uint32_t> work = std::move(stack.back());
      stack.pop_back();
      // Every work item is made connected first (a split's halves are,
      // but this keeps the rest simple whatever happens).
      std::vector<std::vector<uint32_t>> parts = components(work);
      if (parts.size() > 1) {
        for (size_t k = parts.size(); k-- > 0;)
          stack.push_back(std::move(parts[k]));
        continue;
      }
      Chart chart;
      std::vector<uint32_t> a, b;
      switch (flatten(work, &chart, counters)) {
      case Result::Done:
        if (!charted(chart.faces.size())) return false;
        out->push_back(std::move(chart));
        break;
      case Result::Split:
        split(work, &a, &b);
        stack.push_back(std::move(b));
        stack.push_back(std::move(a));
        break;
      }
    }
    return true;
  }

private:
  enum class Result { Done, Split };

  void mark(const std::vector<uint32_t>& work) {
    ++current_;
    for (size_t i = 0; i < work.size(); ++i) {
      stamp_[work[i]] = current_;
      local_[work[i]] = uint32_t(i);
    }
  }
  bool member(uint32_t f) const { return f != kNone && stamp_[f] == current_; }

  std::vector<std::vector<uint32_t>> components(const std::vector<uint32_t>& work) {
    mark(work);
    UnionFind uf(work.size());
    for (size_t i = 0; i < work.size(); ++i)
      for (uint32_t g : link_[work[i]])
        if (member(g)) uf.unite(uint32_t(i), local_[g]);
    std::vector<std::vector<uint32_t>> parts;
    std::vector<uint32_t> part_of(work.size(), kNone);
    for (size_t i = 0; i < work.size(); ++i) {
      const uint32_t r = uf.find(uint32_t(i));
      if (part_of[r] == kNone) {
        part_of[r] = uint32_t(parts.size());
        parts.emplace_back();
      }
      parts[part_of[r]].push_back(work[i]);
    }
    return parts;
  }

  /// Lays `work` (connected) out as one chart, or says it must be split.
  Result flatten(const std::vector<uint32_t>& work, Chart* chart, Counters* counters) {
    chart->object = faces_[work[0]].object;
    chart->faces = work;
    if (work.size() == 1) {
      const Face& f = faces_[work[0]];
      const D3 e1 = f.p[1] - f.p[0], e2 = f.p[2] - f.p[0];
      const double l1 = norm(e1);
      const double x2 = dot(e2, e1) / l1, y2 = norm(cross(e1, e2)) / l1;
      chart->uv = {{D2{0, 0}, D2{l1, 0}, D2{x2, y2}}};
      chart->area = f.area;
      return Result::Done;
    }
    mark(work);
    const size_t n = work.size();
    // Points: corners joined across the chart's inner edges, so that a
    // vertex where the chart touches itself becomes one point per fan.
    UnionFind uf(3 * n);
    for (size_t i = 0; i < n; ++i) {
      const Face& f = faces_[work[i]];
      for (int k = 0; k < 3; ++k) {
        const uint32_t g = link_[work[i]][k];
        if (!member(g)) continue;
        const size_t j = local_[g];
        const Face& h = faces_[g];
        for (int kk = 0; kk < 3; ++kk) {
          if (h.w[kk] == f.w[k]) uf.unite(uint32_t(3 * i + k), uint32_t(3 * j + kk));
          if (h.w[kk] == f.w[(k + 1) % 3]) uf.unite(uint32_t(3 * i + (k + 1) % 3), uint32_t(3 * j + kk));
        }
      }
    }
    std::vector<uint32_t> point(3 * n, kNone), root_point(3 * n, kNone);
    detail::ChartMesh mesh;
    for (size_t c = 0; c < 3 * n; ++c) {
      const uint32_t r = uf.find(uint32_t(c));
      if (root_point[r] == kNone) {
        root_point[r] = uint32_t(mesh.points.size());
        const D3& p = faces_[work[c / 3]].p[c % 3];
        mesh.points.push_back({p.x, p.y, p.z});
      }
      point[c] = root_point[r];
    }
    mesh.triangles.resize(n);
    for (size_t i = 0; i < n; ++i)
      mesh.triangles[i] = {point[3 * i], point[3 * i + 1], point[3 * i + 2]};

    // Topology: a disk with holes (genus 0, a border) or split.
    std::vector<std::tuple<uint32_t, uint32_t, uint32_t>> edges; // (min, max, forward)
    edges.reserve(3 * n);
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = t[k], b = t[(k + 1) % 3];
        edges.emplace_back(std::min(a, b), std::max(a, b), a < b ? 1u : 0u);
      }
    std::sort(edges.begin(), edges.end());
    size_t edge_count = 0;
    bool manifold = true;
    UnionFind border(mesh.points.size());
    std::vector<char> on_border(mesh.points.size(), 0);
    for (size_t i = 0; i < edges.size();) {
      size_t j = i + 1;
      while (j < edges.size() && std::get<0>(edges[j]) == std::get<0>(edges[i]) &&
             std::get<1>(edges[j]) == std::get<1>(edges[i]))
        ++j;
      ++edge_count;
      if (j - i > 2 || (j - i == 2 && std::get<2>(edges[i]) == std::get<2>(edges[i + 1]))) manifold = false;
      if (j - i == 1) {
        border.unite(std::get<0>(edges[i]), std::get<1>(edges[i]));
        on_border[std::get<0>(edges[i])] = on_border[std::get<1>(edges[i])] = 1;
      }
      i = j;
    }
    size_t loops = 0;
    for (uint32_t v = 0; v < mesh.points.size(); ++v)
      if (on_border[v] && border.find(v) == v) ++loops;
    const long euler = long(mesh.points.size()) - long(edge_count) + long(n);
    // Normals: the cone around the area-weighted mean.
    double area = 0;
    const D3 mean = area_weighted_normal(work, &area);
    const double mean_length = norm(mean);
    double cone_cos = 1;
    if (mean_length > 0)
      for (uint32_t f : work)
        cone_cos = std::min(cone_cos, dot(faces_[f].n, mean) / mean_length);
    else
      cone_cos = -1;
    if (!manifold || loops == 0 || euler != 2 - long(loops) || n > kMaxChartTriangles ||
        cone_cos < std::cos(kMaxConeDeg * kPi / 180) - 1e-12) {
      ++counters->topology_splits;
      return Result::Split;
    }

    const detail::ParamResult param = detail::parameterize_chart(
        mesh, options_.method == ChartMethod::Arap ? detail::ParamMethod::Arap : detail::ParamMethod::Lscm);
    if (param.outcome == detail::ParamOutcome::NotBuilt || param.outcome == detail::ParamOutcome::Failed) {
      ++counters->failed;
      return Result::Split;
    }
    // Quality: stretch, then overlaps of the chart with itself.
    StretchSums sums;
    std::vector<std::array<D2, 3>> uv(n);
    for (size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k)
        uv[i][k] = D2{param.uv[mesh.triangles[i][k]][0], param.uv[mesh.triangles[i][k]][1]};
      sums.add(faces_[work[i]].p, uv[i].data());
    }
    if (sums.flat > 0 || !(sums.uv_area > 0) || sums.l2() > options_.max_stretch) {
      ++counters->stretch_splits;
      return Result::Split;
    }
    bool overlapping = false;
    find_overlaps(uv, orient_exact, [&](uint32_t, uint32_t) {
      overlapping = true;
      return false;
    });
    if (overlapping) {
      ++counters->stretch_splits;
      return Result::Split;
    }
    // Near contacts: a corner within eps of a triangle it is not a corner of
    // (a T-junction of the mesh lies exactly on an edge). Exact here, the
    // rotation, scaling and rounding that follow could make it overlap.
    const double scale = std::sqrt(sums.area / sums.uv_area);
    const double eps = eps_ / scale;
    {
      std::vector<std::array<double, 4>> box(n);
      std::vector<char> active(n, 1);
      for (size_t i = 0; i < n; ++i) {
        box[i] = {std::min({uv[i][0].x, uv[i][1].x, uv[i][2].x}) - eps,
                  std::min({uv[i][0].y, uv[i][1].y, uv[i][2].y}) - eps,
                  std::max({uv[i][0].x, uv[i][1].x, uv[i][2].x}) + eps,
                  std::max({uv[i][0].y, uv[i][1].y, uv[i][2].y}) + eps};
      }
      bool fragile = false;
      box_pairs(box, active, [&](uint32_t j, uint32_t i) {
        const auto &ti = mesh.triangles[i], &tj = mesh.triangles[j];
        auto has = [](const std::array<uint32_t, 3>& t, uint32_t v) {
          return t[0] == v || t[1] == v || t[2] == v;
        };
        int shared = 0;
        for (uint32_t v : tj)
          shared += has(ti, v);
        if (shared >= 2) return true;
        for (int k = 0; k < 3 && !fragile; ++k) {
          if (!has(ti, tj[k]) && point_triangle_distance(uv[j][k], uv[i]) <= eps) fragile = true;
          if (!has(tj, ti[k]) && point_triangle_distance(uv[i][k], uv[j]) <= eps) fragile = true;
        }
        return !fragile;
      });
      if (fragile) {
        ++counters->stretch_splits;
        return Result::Split;
      }
    }
    if (param.outcome == detail::ParamOutcome::PostProcessed) ++counters->post_processed;
    for (auto& t : uv)
      for (D2& p : t)
        p = {p.x * scale, p.y * scale};
    chart->uv = std::move(uv);
    chart->area = area;
    return Result::Done;
  }

  /// Splits connected `work` into two connected, non-empty halves: regions
  /// grown from the two most different normals (refined twice, 2-means
  /// style), or from the two farthest centroids when the normals are alike.
  /// The sum of the faces' area-weighted normals; their total area in `area`.
  D3 area_weighted_normal(const std::vector<uint32_t>& work, double* area) const {
    D3 sum;
    *area = 0;
    for (uint32_t f : work) {
      sum = sum + faces_[f].area * faces_[f].n;
      *area += faces_[f].area;
    }
    return sum;
  }

  void split(const std::vector<uint32_t>& work, std::vector<uint32_t>* a, std::vector<uint32_t>* b) {
    mark(work);
    const size_t n = work.size();
    double area = 0;
    const D3 mean = area_weighted_normal(work, &area);
    const double mean_length = norm(mean);
    // Seeds by normal: the face farthest from the mean (or the first face
    // when the normals cancel out), then the face farthest from that.
    size_t sa = 0;
    if (mean_length > 0.2 * area) {
      double worst = 2;
      for (size_t i = 0; i < n; ++i) {
        const double c = dot(faces_[work[i]].n, mean) / mean_length;
        if (c < worst) {
          worst = c;
          sa = i;
        }
      }
    }
    size_t sb = sa;
    double far = 2;
    for (size_t i = 0; i < n; ++i) {
      const double c = dot(faces_[work[i]].n, faces_[work[sa]].n);
      if (c < far) {
        far = c;
        sb = i;
      }
    }
    std::vector<int> region;
    if (sb != sa && far < std::cos(kSpatialSplitDeg * kPi / 180)) {
      D3 normal[2] = {faces_[work[sa]].n, faces_[work[sb]].n};
      size_t seed[2] = {sa, sb};
      for (int round = 0; round < 3; ++round) {
        region =
            grow(work, seed, [&](size_t i, int r, double) { return 1 - dot(faces_[work[i]].n, normal[r]); });
        if (round == 2) break;
        // Refine: each region's mean normal, and its face closest to it.
        for (int r = 0; r < 2; ++r) {
          D3 m;
          for (size_t i = 0; i < n; ++i)
            if (region[i] == r) m = m + faces_[work[i]].area * faces_[work[i]].n;
          const double l = norm(m);
          if (!(l > 0)) continue;
          normal[r] = (1 / l) * m;
          double best = -2;
          for (size_t i = 0; i < n; ++i)
            if (region[i] == r && dot(faces_[work[i]].n, normal[r]) > best) {
              best = dot(faces_[work[i]].n, normal[r]);
              seed[r] = i;
            }
        }
        if (seed[0] == seed[1]) break;
      }
    } else {
      std::vector<D3> centroid(n);
      D3 middle;
      for (size_t i = 0; i < n; ++i) {
        const Face& f = faces_[work[i]];
        centroid[i] = (1.0 / 3) * (f.p[0] + f.p[1] + f.p[2]);
        middle = middle + (1.0 / double(n)) * centroid[i];
      }
      auto farthest = [&](const D3& from) {
        size_t best = 0;
        double d = -1;
        for (size_t i = 0; i < n; ++i)
          if (dot(centroid[i] - from, centroid[i] - from) > d) {
            d = dot(centroid[i] - from, centroid[i] - from);
            best = i;
          }
        return best;
      };
      size_t seed[2];
      seed[0] = farthest(middle);
      seed[1] = farthest(centroid[seed[0]]);
      if (seed[1] == seed[0]) seed[1] = seed[0] == 0 ? 1 : 0;
      region = grow(
          work, seed, [&](size_t, int, double from_cost) { return from_cost; }, &centroid);
    }
    a->clear();
    b->clear();
    for (size_t i = 0; i < n; ++i)
      (region[i] == 1 ? b : a)->push_back(work[i]);
    if (a->empty() || b->empty()) { // cannot happen with two distinct seeds; stay safe
      a->assign(work.begin(), work.begin() + long(n / 2));
      b->assign(work.begin() + long(n / 2), work.end());
    }
  }

  /// Grows two regions from `seed` over the inner edges; a face goes to the
  /// region that reaches it with the lowest cost: cost(i, r, c) for face i
  /// reached from a face of cost c; with `centroids`, c plus the centroid
  /// distance (Dijkstra). Ties: lower face index, then region 0.
  template <class Cost>
  std::vector<int> grow(const std::vector<uint32_t>& work, const size_t seed[2], const Cost& cost,
                        const std::vector<D3>* centroids = nullptr) {
    const size_t n = work.size();
    std::vector<int> region(n, -1);
    using Item = std::tuple<double, uint32_t, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    queue.emplace(0.0, uint32_t(seed[0]), 0);
    queue.emplace(0.0, uint32_t(seed[1]), 1);
    while (!queue.empty()) {
      const auto [c, i, r] = queue.top();
      queue.pop();
      if (region[i] >= 0) continue;
      region[i] = r;
      for (uint32_t g : link_[work[i]]) {
        if (!member(g) || region[local_[g]] >= 0) continue;
        const size_t j = local_[g];
        double next = cost(j, r, c);
        if (centroids) {
          const D3 d = (*centroids)[j] - (*centroids)[i];
          next = c + norm(d);
        }
        queue.emplace(next, uint32_t(j), r);
      }
    }
    for (size_t i = 0; i < n; ++i)
      if (region[i] < 0) region[i] = 0; // unreachable for a connected piece
    return region;
  }

  const std::vector<Face>& faces_;
  const std::vector<std::array<uint32_t, 3>>& link_;
  const AtlasOptions& options_;
  const double eps_;
  std::vector<uint32_t> stamp_, local_;
  uint32_t current_ = 0;
};

/// Rotates a chart to the minimal-area bounding box of its convex hull,
/// wider than high, with its box at [0, w] x [0, h].
void orient_chart(Chart* chart) {
  std::vector<D2> pts;
  for (const auto& t : chart->uv)
    for (const D2& p : t)
      pts.push_back(p);
  std::sort(pts.begin(), pts.end(),
            [](const D2& a, const D2& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  pts.erase(
      std::unique(pts.begin(), pts.end(), [](const D2& a, const D2& b) { return a.x == b.x && a.y == b.y; }),
      pts.end());
  // Andrew's monotone chain.
  std::vector<D2> hull;
  if (pts.size() >= 3) {
    auto turn = [](const D2& o, const D2& a, const D2& b) {
      return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    hull.resize(2 * pts.size());
    size_t k = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      while (k >= 2 && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0)
        --k;
      hull[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
      while (k >= t && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0)
        --k;
      hull[k++] = pts[i];
    }
    hull.resize(k - 1);
  }
  double ux = 1, uy = 0;
  if (hull.size() >= 3) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < hull.size(); ++i) {
      const D2 &p = hull[i], &q = hull[(i + 1) % hull.size()];
      const double l = std::hypot(q.x - p.x, q.y - p.y);
      if (!(l > 0)) continue;
      const double ex = (q.x - p.x) / l, ey = (q.y - p.y) / l;
      double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
      for (const D2& h : hull) {
        const double x = h.x * ex + h.y * ey, y = -h.x * ey + h.y * ex;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
      const double a = (x1 - x0) * (y1 - y0);
      if (a < best * (1 - 1e-9)) {
        best = a;
        ux = ex;
        uy = ey;
      }
    }
  }
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (auto& t : chart->uv)
    for (D2& p : t) {
      p = {p.x * ux + p.y * uy, -p.x * uy + p.y * ux};
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
  const bool turn = (y1 - y0) > (x1 - x0);
  for (auto& t : chart->uv)
    for (D2& p : t)
      p = turn ? D2{y1 - p.y, p.x - x0} : D2{p.x - x0, p.y - y0}; // a quarter turn keeps the orientation
  chart->w = turn ? y1 - y0 : x1 - x0;
  chart->h = turn ? x1 - x0 : y1 - y0;
  if (!(chart->w >= 0)) chart->w = 0; // a point chart
  if (!(chart->h >= 0)) chart->h = 0;
}

// ---- packing -------------------------------------------------------------------------------------

struct Placement {
  size_t pages = 0;
  std::vector<uint32_t> page;
  std::vector<int> x, y, fw, fh; ///< footprint origin and size in texels (after the turn)
  std::vector<double> scale;     ///< texels per world unit
  std::vector<char> scaled_down;
  std::vector<char> turned; ///< placed a quarter turn from the chart's own (wider than high) layout, standing
};

/// How the rectangles go in: the order they are offered to the skyline
/// and its heuristic; rectangles stand (higher than wide: a quarter turn of
/// the chart's own layout). Measured on the real files (fill at the
/// default texel size): standing beat lying on every file (up to +6 points
/// of fill, never less), height order equals longest-side order once they
/// stand, area order was never best; bottom-left and best-fit each win on
/// some files, height and perimeter order too. So four variants, tried in
/// this order, the first that fits one page taken.
struct PackVariant {
  enum Order : uint8_t { Height, Perimeter } order = Height;
  bool best_fit = true;
};

/// Above this many charts only the first variant is tried, and the scale is
/// bisected to 2 % instead of 0.5 %: a pack costs about the charts times the
/// page width (stb's skyline: 4 s for 400k charts at 4096 texels), for a
/// few points of fill.
constexpr size_t kManyCharts = 20000;

const std::vector<PackVariant>& pack_variants(size_t charts) {
  static const std::vector<PackVariant> all = {{PackVariant::Height, true},
                                               {PackVariant::Height, false},
                                               {PackVariant::Perimeter, true},
                                               {PackVariant::Perimeter, false}};
  static const std::vector<PackVariant> first = {all[0]};
  return charts > kManyCharts ? first : all;
}

/// A chart's footprint at `scale` texels per unit, standing: the texels
/// its box can touch when centred in it (at least kMargin / 2 from its
/// border), and the scale it gets (less when it would not fit a page).
struct Footprint {
  int w = 1, h = 1;
  double scale = 0;
  bool scaled_down = false, turned = false;
};
Footprint footprint(const Chart& chart, double scale, int res, int pad) {
  Footprint f;
  f.scale = scale;
  // The largest box that fits: floor(w + margin) + 1 <= res - 2 pad.
  const double limit = double(res - 2 * pad) - 1 - 2 * kMargin;
  const double extent = std::max(chart.w, chart.h);
  if (extent * scale > limit) {
    f.scale = limit / extent;
    f.scaled_down = true;
  }
  f.w = int(std::floor(chart.w * f.scale + kMargin)) + 1;
  f.h = int(std::floor(chart.h * f.scale + kMargin)) + 1;
  if (f.w > f.h) {
    std::swap(f.w, f.h);
    f.turned = true;
  }
  return f;
}

/// Packs the charts at `scale` texels per unit. With `one_page`, stops as
/// soon as a chart does not fit the first page (pages = 2 then).
Placement pack(const std::vector<Chart>& charts, double scale, int res, int pad, bool one_page,
               const PackVariant& variant) {
  const size_t n = charts.size();
  Placement out;
  out.page.assign(n, 0);
  out.x.assign(n, 0);
  out.y.assign(n, 0);
  out.fw.assign(n, 1);
  out.fh.assign(n, 1);
  out.scale.assign(n, scale);
  out.scaled_down.assign(n, 0);
  out.turned.assign(n, 0);
  for (size_t c = 0; c < n; ++c) {
    const Footprint f = footprint(charts[c], scale, res, pad);
    out.scale[c] = f.scale;
    out.scaled_down[c] = f.scaled_down;
    out.fw[c] = f.w;
    out.fh[c] = f.h;
    out.turned[c] = f.turned;
  }
  // The order rectangles are offered in (ties by chart index).
  auto key = [&](uint32_t c) -> std::pair<long, long> {
    const long w = out.fw[c], h = out.fh[c];
    return variant.order == PackVariant::Height ? std::make_pair(h, w) : std::make_pair(w + h, h);
  };
  const int area = res - pad;
  if (one_page) {
    // Cheap refusal: more rectangle area than the page has.
    double total = 0;
    for (size_t c = 0; c < n; ++c)
      total += double(out.fw[c] + pad) * double(out.fh[c] + pad);
    if (total > double(area) * double(area)) {
      out.pages = 2;
      return out;
    }
  }
  std::vector<uint32_t> remaining(n);
  std::iota(remaining.begin(), remaining.end(), 0u);
  std::stable_sort(remaining.begin(), remaining.end(),
                   [&](uint32_t a, uint32_t b) { return key(a) > key(b); });
  std::vector<stbrp_node> nodes(static_cast<size_t>(area));
  while (!remaining.empty()) {
    stbrp_context context;
    stbrp_init_target(&context, area, area, nodes.data(), int(nodes.size()));
    stbrp_setup_heuristic(&context, variant.best_fit ? STBRP_HEURISTIC_Skyline_BF_sortHeight
                                                     : STBRP_HEURISTIC_Skyline_BL_sortHeight);
    std::vector<uint32_t> next;
    for (uint32_t c : remaining) {
      // note: one rectangle per call, so that the order above is the order
      // of placement (stb sorts what one call gets by height).
      stbrp_rect r{int(c), out.fw[c] + pad, out.fh[c] + pad, 0, 0, 0};
      stbrp_pack_rects(&context, &r, 1);
      if (r.was_packed) {
        out.page[c] = uint32_t(out.pages);
        out.x[c] = pad + r.x;
        out.y[c] = pad + r.y;
      } else {
        if (one_page) {
          out.pages = 2;
          return out;
        }
        next.push_back(c);
      }
    }
    ++out.pages;
    if (next.size() == remaining.size()) break; // cannot happen: every rectangle fits an empty page
    remaining = std::move(next);
  }
  return out;
}

/// Whether a variant packs every chart into one page at `scale`; the
/// placement of the first that does into *out.
bool pack_one_page(const std::vector<Chart>& charts, double scale, int res, int pad, Placement* out) {
  for (const PackVariant& variant : pack_variants(charts.size())) {
    Placement p = pack(charts, scale, res, pad, true, variant);
    if (p.pages == 1) {
      *out = std::move(p);
      return true;
    }
  }
  return false;
}

/// The placement at `scale`: the first variant that fits one page, else
/// the one needing the fewest pages.
Placement pack_best(const std::vector<Chart>& charts, double scale, int res, int pad) {
  Placement place;
  if (pack_one_page(charts, scale, res, pad, &place)) return place;
  const auto& variants = pack_variants(charts.size());
  for (size_t k = 0; k < variants.size(); ++k) {
    Placement p = pack(charts, scale, res, pad, false, variants[k]);
    if (k == 0 || p.pages < place.pages) place = std::move(p);
  }
  return place;
}

/// A scale and, when it fits one page, its placement.
struct Scaled {
  double scale = 1;
  bool one_page = false;
  Placement place;
};

/// Texels per unit for the default texel size (see AtlasOptions::texel_size).
/// `stop()` is asked before each packing; when it says true the search
/// ends (with some scale: the caller then stops too).
Scaled default_scale(const std::vector<Chart>& charts, int res, int pad, const std::function<bool()>& stop) {
  Scaled out;
  double area = 0, extent = 0;
  for (const Chart& c : charts) {
    area += c.area;
    extent = std::max({extent, c.w, c.h});
  }
  if (!(area > 0) || !(extent > 0)) return out;
  const double s70 = std::sqrt(0.7 * double(res) * double(res) / area);
  // Beyond s_max the largest chart would be scaled down: no point.
  const double s_max = (double(res - 2 * pad) - 1 - 2 * kMargin) / extent;
  // An upper bound first, without packing: the largest scale at which the
  // rectangles' area is at most the page's (packing gets 90 % or more of
  // it on the real files, so the search below starts close).
  const double page = double(res - pad) * double(res - pad);
  auto rect_area = [&](double scale) {
    double total = 0;
    for (const Chart& c : charts) {
      const Footprint f = footprint(c, scale, res, pad);
      total += double(f.w + pad) * double(f.h + pad);
    }
    return total;
  };
  double bound = s_max;
  if (rect_area(bound) > page) {
    double lo = s_max * std::ldexp(1.0, -40);
    if (rect_area(lo) > page) { // never one page: the padding alone fills it
      out.scale = s70;
      return out;
    }
    double hi = s_max;
    while (hi > 1.001 * lo) {
      const double mid = std::sqrt(lo * hi);
      (rect_area(mid) <= page ? lo : hi) = mid;
    }
    bound = lo;
  }
  // Then packing: down from the bound by 8 % steps until it fits, and
  // bisection to 0.5 % in scale (1 % in texels; 2 % for many charts).
  Placement place;
  if (stop() || pack_one_page(charts, bound, res, pad, &place)) return {bound, true, std::move(place)};
  double hi = bound, lo = bound * 0.92;
  while (!stop() && !pack_one_page(charts, lo, res, pad, &place)) {
    hi = lo;
    lo *= 0.92;
    if (lo < bound / 4096) { // cannot happen: the area bound held at this scale
      out.scale = s70;
      return out;
    }
  }
  out = {lo, true, std::move(place)};
  const double precision = charts.size() > kManyCharts ? 1.02 : 1.005;
  while (hi > precision * lo && !stop()) {
    const double mid = std::sqrt(lo * hi);
    if (pack_one_page(charts, mid, res, pad, &place)) {
      lo = mid;
      out = {mid, true, std::move(place)};
    } else {
      hi = mid;
    }
  }
  return out;
}

/// Charts in the documented order: by object, then by first face.
void sort_charts(std::vector<Chart>* charts) {
  std::stable_sort(charts->begin(), charts->end(), [](const Chart& a, const Chart& b) {
    return std::make_pair(a.object, a.faces.front()) < std::make_pair(b.object, b.faces.front());
  });
}

/// Cuts `chart` across its long side (x: charts are wider than high) at the
/// median of its triangles' centroids; each half in its connected parts
/// (over `link`), their parameterization kept, each oriented again. `local`
/// is scratch of one entry per face, all kNone (left so).
std::vector<Chart> cut_chart(const Chart& chart, const std::vector<Face>& faces,
                             const std::vector<std::array<uint32_t, 3>>& link, std::vector<uint32_t>* local) {
  const size_t n = chart.faces.size();
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  auto cx = [&](uint32_t i) { return chart.uv[i][0].x + chart.uv[i][1].x + chart.uv[i][2].x; };
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return cx(a) < cx(b); });
  std::vector<int> side(n, 1);
  for (size_t k = 0; k < n / 2; ++k)
    side[order[k]] = 0;
  for (size_t i = 0; i < n; ++i)
    (*local)[chart.faces[i]] = uint32_t(i);
  UnionFind uf(n);
  for (size_t i = 0; i < n; ++i)
    for (uint32_t g : link[chart.faces[i]])
      if (g != kNone && (*local)[g] != kNone && side[(*local)[g]] == side[i])
        uf.unite(uint32_t(i), (*local)[g]);
  for (uint32_t f : chart.faces)
    (*local)[f] = kNone;
  std::vector<Chart> parts;
  std::vector<uint32_t> part_of(n, kNone);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t r = uf.find(uint32_t(i));
    if (part_of[r] == kNone) {
      part_of[r] = uint32_t(parts.size());
      parts.emplace_back();
      parts.back().object = chart.object;
    }
    Chart& part = parts[part_of[r]];
    part.faces.push_back(chart.faces[i]);
    part.uv.push_back(chart.uv[i]);
    part.area += faces[chart.faces[i]].area;
  }
  for (Chart& part : parts)
    orient_chart(&part);
  return parts;
}

/// The default texel size (AtlasOptions::texel_size), with long charts cut:
/// while the charts would cover less than half the page, every chart longer
/// than half the page is cut in two (cut_chart), as long as that raises the
/// scale by 2 % or more (else the cuts of that round are undone); at most
/// 16 rounds. Keeps `charts` sorted (sort_charts); counts the cuts kept.
Scaled default_scale_with_cuts(std::vector<Chart>* charts, const std::vector<Face>& faces,
                               const std::vector<std::array<uint32_t, 3>>& link, int res, int pad,
                               size_t* cuts, const std::function<bool()>& stop) {
  Scaled best = default_scale(*charts, res, pad, stop);
  std::vector<uint32_t> local(faces.size(), kNone);
  for (int round = 0; round < 16; ++round) {
    double area = 0;
    for (const Chart& c : *charts)
      area += c.area;
    if (area * best.scale * best.scale >= 0.5 * double(res) * double(res)) break;
    std::vector<Chart> next;
    size_t made = 0;
    for (const Chart& c : *charts) {
      if (c.faces.size() >= 2 && std::max(c.w, c.h) * best.scale > 0.5 * double(res - 2 * pad)) {
        for (Chart& part : cut_chart(c, faces, link, &local))
          next.push_back(std::move(part));
        ++made;
      } else {
        next.push_back(c);
      }
    }
    if (made == 0 || stop()) break;
    sort_charts(&next);
    Scaled cut = default_scale(next, res, pad, stop);
    if (!(cut.scale >= 1.02 * best.scale)) break;
    *charts = std::move(next);
    best = std::move(cut);
    *cuts += made;
  }
  return best;
}

// ---- rasterization (for the coverage) ------------------------------------------------------------

/// Marks in `bitmap` (res x res) every texel whose closed square touches the
/// closed triangle (texel coordinates); returns how many it newly marked.
size_t rasterize(const std::array<D2, 3>& t, int res, std::vector<uint8_t>* bitmap) {
  double x0 = std::min({t[0].x, t[1].x, t[2].x}), x1 = std::max({t[0].x, t[1].x, t[2].x});
  double y0 = std::min({t[0].y, t[1].y, t[2].y}), y1 = std::max({t[0].y, t[1].y, t[2].y});
  const int i0 = std::max(0, int(std::ceil(x0)) - 1), i1 = std::min(res - 1, int(std::floor(x1)));
  const int j0 = std::max(0, int(std::ceil(y0)) - 1), j1 = std::min(res - 1, int(std::floor(y1)));
  auto side = [](const D2& a, const D2& b, double x, double y) {
    return (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
  };
  const double det = side(t[0], t[1], t[2].x, t[2].y);
  size_t marked = 0;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const double cx[4] = {double(i), double(i + 1), double(i + 1), double(i)};
      const double cy[4] = {double(j), double(j), double(j + 1), double(j + 1)};
      bool touches = true;
      if (det != 0) {
        for (int k = 0; k < 3 && touches; ++k) {
          bool outside = true;
          for (int c = 0; c < 4 && outside; ++c)
            outside = (det > 0 ? 1 : -1) * side(t[k], t[(k + 1) % 3], cx[c], cy[c]) < 0;
          touches = !outside;
        }
      } else {
        // A segment (or a point): the box must reach its line.
        size_t a = 0, b = 1;
        double best = -1;
        for (size_t p = 0; p < 3; ++p)
          for (size_t q = p + 1; q < 3; ++q) {
            const double d = std::hypot(t[q].x - t[p].x, t[q].y - t[p].y);
            if (d > best) {
              best = d;
              a = p;
              b = q;
            }
          }
        if (best > 0) {
          int positive = 0, negative = 0;
          for (int c = 0; c < 4; ++c) {
            const double s = side(t[a], t[b], cx[c], cy[c]);
            positive += s > 0;
            negative += s < 0;
          }
          touches = !(positive == 4 || negative == 4);
        }
      }
      if (!touches) continue;
      uint8_t& cell = (*bitmap)[size_t(j) * size_t(res) + size_t(i)];
      if (!cell) {
        cell = 1;
        ++marked;
      }
    }
  return marked;
}

// ---- names in messages ---------------------------------------------------------------------------

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f || c == '"' || c == '\\') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", unsigned(c));
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

} // namespace

// ---- make_atlas ----------------------------------------------------------------------------------

Status make_atlas(const Document& doc, const AtlasOptions& options, Atlas* out, Progress* progress) {
  if (!out) return Status::invalid("make_atlas: no output");
  if (options.resolution < 16 || options.resolution > 16384)
    return Status::invalid("atlas resolution must be in 16..16384, got " +
                           std::to_string(options.resolution));
  if (options.padding < 2 || options.padding > options.resolution / 8)
    return Status::invalid("atlas padding must be in 2.." + std::to_string(options.resolution / 8) +
                           ", got " + std::to_string(options.padding));
  if (!(options.texel_size >= 0) || !std::isfinite(options.texel_size))
    return Status::invalid("atlas texel size must be >= 0, got " + number(options.texel_size));
  if (!(options.chart_angle > 0 && options.chart_angle < 180))
    return Status::invalid("atlas chart angle must be in (0, 180) degrees, got " +
                           number(options.chart_angle));
  if (!(options.max_stretch > 1) || !std::isfinite(options.max_stretch))
    return Status::invalid("atlas max stretch must be > 1, got " + number(options.max_stretch));
  auto cancelled = [&](double fraction) { return progress && !progress->update(fraction); };

  const int res = options.resolution, pad = options.padding;
  Atlas atlas;
  atlas.resolution = res;

  // Faces in document order, welded per object.
  std::vector<Face> faces;
  for (uint32_t o = 0; o < doc.objects.size(); ++o) {
    const Object& object = doc.objects[o];
    const std::vector<uint32_t> canonical = weld_positions(object.positions);
    for (uint32_t g = 0; g < object.groups.size(); ++g) {
      const Group& group = object.groups[g];
      for (uint32_t t = 0; t < group.triangles.size(); ++t) {
        const Triangle& tri = group.triangles[t];
        Face f;
        f.object = o;
        f.group = g;
        f.mask = tri.smoothing;
        for (int k = 0; k < 3; ++k) {
          if (tri.v[k] >= object.positions.size())
            return Status::invalid("object " + quoted(object.name) + ": triangle " + std::to_string(t) +
                                   " of group " + std::to_string(g) + " has a vertex index out of range");
          f.w[k] = canonical[tri.v[k]];
          f.p[k] = world_position(object, tri.v[k]);
        }
        const D3 e1 = f.p[1] - f.p[0], e2 = f.p[2] - f.p[0], e3 = f.p[2] - f.p[1];
        const D3 c = cross(e1, e2);
        const double l = norm(c);
        const double longest = std::max({dot(e1, e1), dot(e2, e2), dot(e3, e3)});
        f.degenerate = f.w[0] == f.w[1] || f.w[1] == f.w[2] || f.w[0] == f.w[2] || !std::isfinite(l) ||
                       !(l > 1e-10 * longest);
        if (!f.degenerate) {
          f.area = 0.5 * l;
          f.n = (1 / l) * c;
        }
        faces.push_back(f);
        atlas.triangles.push_back(TriangleRef{o, g, t});
      }
    }
  }
  const size_t nf = faces.size();

  // Inner edges: shared by exactly two non-degenerate faces, in opposite
  // directions, and joinable (same group, smoothing, angle).
  std::vector<std::array<uint32_t, 3>> link(nf, {kNone, kNone, kNone});
  {
    const double cos_chart = std::cos(options.chart_angle * kPi / 180);
    const double cos_flat = std::cos(kFlatAngleDeg * kPi / 180);
    struct EdgeEntry {
      uint32_t object, a, b, face, corner;
      bool forward;
    };
    std::vector<EdgeEntry> entries;
    entries.reserve(3 * nf);
    for (uint32_t f = 0; f < nf; ++f) {
      if (faces[f].degenerate) continue;
      for (uint32_t k = 0; k < 3; ++k) {
        const uint32_t a = faces[f].w[k], b = faces[f].w[(k + 1) % 3];
        entries.push_back({faces[f].object, std::min(a, b), std::max(a, b), f, k, a < b});
      }
    }
    std::sort(entries.begin(), entries.end(), [](const EdgeEntry& x, const EdgeEntry& y) {
      return std::tie(x.object, x.a, x.b, x.face, x.corner) < std::tie(y.object, y.a, y.b, y.face, y.corner);
    });
    for (size_t i = 0; i < entries.size();) {
      size_t j = i + 1;
      while (j < entries.size() && entries[j].object == entries[i].object && entries[j].a == entries[i].a &&
             entries[j].b == entries[i].b)
        ++j;
      if (j - i == 2 && entries[i].forward != entries[i + 1].forward) {
        const Face &f = faces[entries[i].face], &g = faces[entries[i + 1].face];
        const double c = dot(f.n, g.n);
        bool join = f.group == g.group && c >= cos_chart;
        if (join && doc.smoothing_groups_enabled)
          join = (f.mask & g.mask) != 0 || (f.mask == 0 && g.mask == 0 && c >= cos_flat);
        if (join) {
          link[entries[i].face][entries[i].corner] = entries[i + 1].face;
          link[entries[i + 1].face][entries[i + 1].corner] = entries[i].face;
        }
      }
      i = j;
    }
  }

  // Pieces: connected components over the inner edges, by first face.
  std::vector<std::vector<uint32_t>> pieces;
  {
    UnionFind uf(nf);
    for (uint32_t f = 0; f < nf; ++f)
      for (uint32_t g : link[f])
        if (g != kNone) uf.unite(f, g);
    std::vector<uint32_t> piece_of(nf, kNone);
    for (uint32_t f = 0; f < nf; ++f) {
      if (faces[f].degenerate) continue;
      const uint32_t r = uf.find(f);
      if (piece_of[r] == kNone) {
        piece_of[r] = uint32_t(pieces.size());
        pieces.emplace_back();
      }
      pieces[piece_of[r]].push_back(f);
    }
  }

  // Charts.
  std::vector<Chart> charts;
  Counters counters;
  {
    // Near-contact distance: 2^-18 of the extent a page spans in the world
    // (the scene's diagonal, or resolution * texel_size when larger), 128
    // times what the rounding to 2^-24 of a page can move a corner.
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const Face& f : faces)
      if (!f.degenerate)
        for (const D3& p : f.p) {
          lo[0] = std::min(lo[0], p.x), hi[0] = std::max(hi[0], p.x);
          lo[1] = std::min(lo[1], p.y), hi[1] = std::max(hi[1], p.y);
          lo[2] = std::min(lo[2], p.z), hi[2] = std::max(hi[2], p.z);
        }
    const double diagonal = lo[0] <= hi[0] ? std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) : 0;
    const double eps = std::ldexp(std::max(diagonal, double(res) * options.texel_size), -18);
    Charter charter(faces, link, options, eps);
    // Progress: 0..0.8 by faces charted, told about every 4096 faces.
    size_t done = 0, told = 0;
    auto charted = [&](size_t faces_done) {
      done += faces_done;
      if (done - told < 4096) return true;
      told = done;
      return !cancelled(0.8 * double(done) / double(std::max<size_t>(nf, 1)));
    };
    for (auto& piece : pieces)
      if (!charter.run(std::move(piece), &charts, &counters, charted)) return Status::cancelled("cancelled");
    if (cancelled(0.8)) return Status::cancelled("cancelled");
  }
  // An object with only zero-area triangles gets a point chart holding the
  // first of them (its others join it below).
  {
    std::vector<char> charted(doc.objects.size(), 0);
    for (const Chart& c : charts)
      charted[c.object] = 1;
    for (uint32_t f = 0; f < nf; ++f)
      if (faces[f].degenerate && !charted[faces[f].object]) {
        charted[faces[f].object] = 1;
        Chart point;
        point.object = faces[f].object;
        point.faces.push_back(f);
        point.uv.push_back({D2{}, D2{}, D2{}});
        charts.push_back(std::move(point));
      }
  }
  // Each chart to its minimal box, in the documented order; the scale
  // (cutting long charts with the default texel size) and the packing.
  for (Chart& chart : charts)
    orient_chart(&chart);
  sort_charts(&charts);
  size_t cuts = 0;
  double scale = 1;
  Placement place;
  if (options.texel_size > 0) {
    scale = 1 / options.texel_size;
    // A texel size far too small for the scene would ask for more pages
    // than anyone bakes (and packing them would take hours): refuse.
    double rects = 0;
    for (const Chart& c : charts) {
      const Footprint f = footprint(c, scale, res, pad);
      rects += double(f.w + pad) * double(f.h + pad);
    }
    const double pages_needed = rects / (double(res - pad) * double(res - pad));
    if (pages_needed > double(kMaxPages))
      return Status::invalid("atlas: texel size " + number(options.texel_size) + " needs at least " +
                             number(std::ceil(pages_needed)) + " pages of " + std::to_string(res) + "x" +
                             std::to_string(res) + " texels (at most " + std::to_string(kMaxPages) +
                             "); use a larger texel size or resolution");
    if (cancelled(0.82)) return Status::cancelled("cancelled");
    place = pack_best(charts, scale, res, pad);
  } else {
    bool stopped = false;
    auto stop = [&] { return stopped || (stopped = cancelled(0.85)); };
    Scaled scaled = default_scale_with_cuts(&charts, faces, link, res, pad, &cuts, stop);
    scale = scaled.scale;
    if (stopped || cancelled(0.88)) return Status::cancelled("cancelled");
    place = scaled.one_page ? std::move(scaled.place) : pack_best(charts, scale, res, pad);
  }
  if (cancelled(0.9)) return Status::cancelled("cancelled");

  // Degenerate faces: to the point of one of their vertices in a chart
  // (the first chart holding it, preferring the face's own group), else to
  // the first chart of their object (which exists, see above).
  std::vector<uint32_t> face_chart(nf, kNone);
  std::vector<std::array<D2, 3>> face_uv(nf);
  for (uint32_t c = 0; c < charts.size(); ++c)
    for (size_t i = 0; i < charts[c].faces.size(); ++i) {
      face_chart[charts[c].faces[i]] = c;
      face_uv[charts[c].faces[i]] = charts[c].uv[i];
    }
  size_t degenerate = 0;
  {
    // (object, welded vertex, group) -> (chart, point); first in face order.
    std::map<std::tuple<uint32_t, uint32_t, uint32_t>, std::pair<uint32_t, D2>> at;
    std::map<std::pair<uint32_t, uint32_t>, std::pair<uint32_t, D2>> at_any;
    std::map<uint32_t, uint32_t> first_chart;
    for (uint32_t c = 0; c < charts.size(); ++c)
      first_chart.emplace(charts[c].object, c); // charts are sorted by object
    for (uint32_t f = 0; f < nf; ++f) {
      if (faces[f].degenerate) continue;
      const uint32_t c = face_chart[f];
      for (int k = 0; k < 3; ++k) {
        at.emplace(std::make_tuple(faces[f].object, faces[f].w[k], faces[f].group),
                   std::make_pair(c, face_uv[f][k]));
        at_any.emplace(std::make_pair(faces[f].object, faces[f].w[k]), std::make_pair(c, face_uv[f][k]));
      }
    }
    for (uint32_t f = 0; f < nf; ++f) {
      if (!faces[f].degenerate) continue;
      ++degenerate;
      if (face_chart[f] != kNone) continue; // the face of a point chart
      const Face& face = faces[f];
      std::pair<uint32_t, D2> where{kNone, D2{}};
      for (int k = 0; k < 3 && where.first == kNone; ++k) {
        auto it = at.find(std::make_tuple(face.object, face.w[k], face.group));
        if (it != at.end()) where = it->second;
      }
      for (int k = 0; k < 3 && where.first == kNone; ++k) {
        auto it = at_any.find(std::make_pair(face.object, face.w[k]));
        if (it != at_any.end()) where = it->second;
      }
      if (where.first == kNone) {
        const uint32_t c = first_chart.at(face.object);
        where = {c, charts[c].uv[0][0]};
      }
      face_chart[f] = where.first;
      face_uv[f] = {where.second, where.second, where.second};
    }
  }
  atlas.pages = charts.empty() ? 0 : place.pages;
  atlas.texel_size = 1 / scale;

  // Final UVs on the 2^-24 grid.
  atlas.triangle_page.assign(nf, 0);
  atlas.triangle_chart = face_chart;
  atlas.triangle_uv.assign(nf, {});
  std::vector<std::array<I2, 3>> grid(nf);
  for (uint32_t f = 0; f < nf; ++f) {
    const uint32_t c = face_chart[f];
    const double s = place.scale[c];
    atlas.triangle_page[f] = place.page[c];
    // A turned chart: (x, y) -> (h - y, x), a quarter turn (orientation kept).
    const bool turned = place.turned[c] != 0;
    const double w = turned ? charts[c].h : charts[c].w, h = turned ? charts[c].w : charts[c].h;
    const double ox = place.x[c] + (place.fw[c] - w * s) / 2;
    const double oy = place.y[c] + (place.fh[c] - h * s) / 2;
    for (int k = 0; k < 3; ++k) {
      const D2 p = face_uv[f][k];
      const D2 q = turned ? D2{charts[c].h - p.y, p.x} : p;
      const double u = (ox + q.x * s) / res, v = (oy + q.y * s) / res;
      grid[f][k] = I2{int64_t(std::nearbyint(std::clamp(u, 0.0, 1.0) * kGrid)),
                      int64_t(std::nearbyint(std::clamp(v, 0.0, 1.0) * kGrid))};
    }
  }
  // Exact overlaps per page; a sliver that rounding flipped is collapsed to
  // its first corner (the smaller of the two triangles of a pair).
  std::vector<std::vector<uint32_t>> on_page(atlas.pages);
  for (uint32_t f = 0; f < nf; ++f)
    on_page[atlas.triangle_page[f]].push_back(f);
  size_t collapsed = 0, overlaps = 0;
  std::vector<size_t> object_overlaps(doc.objects.size(), 0);
  for (auto& list : on_page) {
    for (int round = 0; round < 8; ++round) {
      std::vector<std::array<I2, 3>> tris(list.size());
      for (size_t i = 0; i < list.size(); ++i)
        tris[i] = grid[list[i]];
      std::vector<std::pair<uint32_t, uint32_t>> pairs;
      find_overlaps(tris, orient_int, [&](uint32_t j, uint32_t i) {
        pairs.emplace_back(j, i);
        return true;
      });
      if (pairs.empty()) break;
      if (round == 7) {
        overlaps += pairs.size();
        for (auto [j, i] : pairs) {
          const uint32_t oj = faces[list[j]].object, oi = faces[list[i]].object;
          ++object_overlaps[oj];
          if (oi != oj) ++object_overlaps[oi];
        }
        break;
      }
      auto size = [&](uint32_t i) {
        const auto& t = tris[i];
        return std::abs((t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[1].y - t[0].y) * (t[2].x - t[0].x));
      };
      for (auto [j, i] : pairs) {
        const uint32_t victim = size(j) < size(i) ? j : i;
        auto& t = grid[list[victim]];
        if (t[1].x == t[0].x && t[1].y == t[0].y && t[2].x == t[0].x && t[2].y == t[0].y) continue;
        t[1] = t[2] = t[0];
        ++collapsed;
      }
    }
  }
  for (uint32_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      atlas.triangle_uv[f][k] =
          Vec2{float(double(grid[f][k].x) / kGrid), float(double(grid[f][k].y) / kGrid)};
  if (cancelled(0.95)) return Status::cancelled("cancelled");

  // Charts out.
  atlas.charts.resize(charts.size());
  for (uint32_t c = 0; c < charts.size(); ++c) {
    AtlasChart& a = atlas.charts[c];
    a.object = charts[c].object;
    a.page = place.page[c];
    a.x = place.x[c];
    a.y = place.y[c];
    a.width = place.fw[c];
    a.height = place.fh[c];
    a.texels_per_unit = place.scale[c];
    a.scaled_down = place.scaled_down[c] != 0;
  }
  for (uint32_t f = 0; f < nf; ++f)
    atlas.charts[face_chart[f]].triangles.push_back(f);

  // Stats: coverage, density, stretch, per object and in total.
  const size_t objects = doc.objects.size();
  std::vector<size_t> covered(objects, 0);
  {
    std::vector<uint8_t> bitmap;
    for (uint32_t p = 0; p < atlas.pages; ++p) {
      bitmap.assign(size_t(res) * size_t(res), 0);
      for (uint32_t f : on_page[p]) {
        std::array<D2, 3> t;
        for (int k = 0; k < 3; ++k)
          t[k] = D2{double(grid[f][k].x) * res / kGrid, double(grid[f][k].y) * res / kGrid};
        covered[faces[f].object] += rasterize(t, res, &bitmap);
      }
    }
  }
  std::vector<StretchSums> object_sums(objects);
  StretchSums total_sums;
  // Rounding to the grid moves a corner by up to half a step: a triangle's
  // UV area by up to about a step times its perimeter. A chart whose area
  // that could change by more than 0.1 % (slivers thinner than a texel's
  // thousandth) says nothing about the density.
  std::vector<double> perimeter(atlas.charts.size(), 0);
  const double step = double(res) / kGrid;
  for (uint32_t f = 0; f < nf; ++f) {
    D2 uv[3];
    for (int k = 0; k < 3; ++k)
      uv[k] = D2{double(grid[f][k].x) * res / kGrid, double(grid[f][k].y) * res / kGrid};
    AtlasChart& chart = atlas.charts[face_chart[f]];
    for (int k = 0; k < 3; ++k)
      perimeter[face_chart[f]] += std::hypot(uv[(k + 1) % 3].x - uv[k].x, uv[(k + 1) % 3].y - uv[k].y);
    chart.surface_area += faces[f].area;
    chart.uv_area +=
        0.5 * std::abs((uv[1].x - uv[0].x) * (uv[2].y - uv[0].y) - (uv[1].y - uv[0].y) * (uv[2].x - uv[0].x));
    if (faces[f].degenerate) continue;
    object_sums[faces[f].object].add(faces[f].p, uv);
    total_sums.add(faces[f].p, uv);
  }
  auto finish = [&](AtlasStats* s, const StretchSums& sums, const std::vector<uint32_t>& chart_ids) {
    std::vector<char> pages(atlas.pages, 0);
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (uint32_t c : chart_ids) {
      const AtlasChart& chart = atlas.charts[c];
      pages[chart.page] = 1;
      if (chart.uv_area > 0 && chart.surface_area > 0 && chart.uv_area >= 1000 * step * perimeter[c]) {
        const double density = chart.surface_area / chart.uv_area;
        lo = std::min(lo, density);
        hi = std::max(hi, density);
      }
    }
    s->charts = chart_ids.size();
    s->pages = size_t(std::count(pages.begin(), pages.end(), 1));
    s->fill = s->pages ? double(s->covered_texels) / (double(s->pages) * double(res) * double(res)) : 0;
    s->density_spread = hi > 0 ? hi / lo : 0;
    s->stretch_l2 = sums.l2();
    s->stretch_linf = sums.linf();
  };
  atlas.object_stats.resize(objects);
  std::vector<std::vector<uint32_t>> object_charts(objects);
  std::vector<uint32_t> all_charts(atlas.charts.size());
  std::iota(all_charts.begin(), all_charts.end(), 0u);
  for (uint32_t c = 0; c < atlas.charts.size(); ++c)
    object_charts[atlas.charts[c].object].push_back(c);
  for (uint32_t f = 0; f < nf; ++f) {
    ++atlas.object_stats[faces[f].object].triangles;
    if (faces[f].degenerate) ++atlas.object_stats[faces[f].object].degenerate_triangles;
  }
  for (size_t o = 0; o < objects; ++o) {
    AtlasStats& s = atlas.object_stats[o];
    s.covered_texels = covered[o];
    s.overlaps = object_overlaps[o];
    for (uint32_t c : object_charts[o])
      s.scaled_down_charts += atlas.charts[c].scaled_down;
    finish(&s, object_sums[o], object_charts[o]);
    atlas.stats.covered_texels += covered[o];
  }
  AtlasStats& s = atlas.stats;
  s.triangles = nf;
  s.overlaps = overlaps;
  s.failed_parameterizations = counters.failed;
  s.post_processed = counters.post_processed;
  s.stretch_splits = counters.stretch_splits;
  s.topology_splits = counters.topology_splits;
  s.degenerate_triangles = degenerate;
  s.slivers_collapsed = collapsed;
  s.long_chart_cuts = cuts;
  for (const AtlasChart& c : atlas.charts)
    s.scaled_down_charts += c.scaled_down;
  finish(&s, total_sums, all_charts);
  s.pages = atlas.pages;
  s.fill = atlas.pages ? double(s.covered_texels) / (double(atlas.pages) * double(res) * double(res)) : 0;

  if (cancelled(1.0)) return Status::cancelled("cancelled");
  *out = std::move(atlas);
  return Status::success();
}

// ---- check_layer1 --------------------------------------------------------------------------------

LayerCheck check_layer1(const Document& doc, const Object& object) {
  for (uint32_t o = 0; o < doc.objects.size(); ++o)
    if (&doc.objects[o] == &object) return check_layer1(doc, std::vector<uint32_t>{o});
  return {false, "object " + quoted(object.name) + " is not an object of the document"};
}

LayerCheck check_layer1(const Document& doc, const std::vector<uint32_t>& objects) {
  struct Item {
    uint32_t object, group, triangle;
  };
  // Images: one per material (nullptr: no material), by first appearance.
  std::vector<const Material*> images;
  std::vector<std::vector<Item>> items;
  std::vector<std::vector<std::array<D2, 3>>> tris;
  auto where = [](uint32_t g, uint32_t t) {
    return "triangle " + std::to_string(t) + " of group " + std::to_string(g);
  };
  for (uint32_t o : objects) {
    if (o >= doc.objects.size()) return {false, "object index " + std::to_string(o) + " out of range"};
    const Object& object = doc.objects[o];
    const std::string name = "object " + quoted(object.name) + ": ";
    for (uint32_t g = 0; g < object.groups.size(); ++g) {
      const Group& group = object.groups[g];
      if (group.triangles.empty()) continue;
      const int stream = layer_stream(doc, object, group, 1);
      if (stream < 0)
        return {false, name + where(g, 0) + " has no layer-1 UVs (group " + std::to_string(g) + ", id " +
                           std::to_string(group.id) + ", has " + std::to_string(group.tex_stream_count()) +
                           " TI: stream(s), none addressing layer 1)"};
      const auto& tex = group.tex[size_t(stream)];
      if (tex.size() != group.triangles.size())
        return {false, name + "group " + std::to_string(g) + " has " + std::to_string(tex.size()) +
                           " TI: records for " + std::to_string(group.triangles.size()) + " triangles"};
      const Material* material = group_material(doc, object, group);
      size_t image = std::find(images.begin(), images.end(), material) - images.begin();
      if (image == images.size()) {
        images.push_back(material);
        items.emplace_back();
        tris.emplace_back();
      }
      for (uint32_t t = 0; t < group.triangles.size(); ++t) {
        std::array<D2, 3> uv;
        for (int k = 0; k < 3; ++k) {
          const uint32_t index = tex[t][k];
          if (index >= object.tex_coords.size())
            return {false, name + where(g, t) + ": layer-1 texture vertex " + std::to_string(index) +
                               " is out of range (TV_List has " + std::to_string(object.tex_coords.size()) +
                               ")"};
          const Vec2 p = object.tex_coords[index];
          if (!(p.x >= 0 && p.x <= 1 && p.y >= 0 && p.y <= 1))
            return {false, name + where(g, t) + ": layer-1 UV (" + number(p.x) + ", " + number(p.y) +
                               ") of corner " + std::to_string(k) + " is outside [0, 1]"};
          uv[k] = D2{p.x, p.y};
        }
        items[image].push_back({o, g, t});
        tris[image].push_back(uv);
      }
    }
  }
  for (size_t image = 0; image < images.size(); ++image) {
    LayerCheck result{true, {}};
    find_overlaps(tris[image], orient_exact, [&](uint32_t j, uint32_t i) {
      const Item &a = items[image][j], &b = items[image][i];
      const std::string na = quoted(doc.objects[a.object].name), nb = quoted(doc.objects[b.object].name);
      if (a.object == b.object && a.group == b.group)
        result.problem = "object " + na + ": triangles " + std::to_string(a.triangle) + " and " +
                         std::to_string(b.triangle) + " of group " + std::to_string(a.group) +
                         " overlap in UV layer 1";
      else if (a.object == b.object)
        result.problem = "object " + na + ": " + where(a.group, a.triangle) + " and " +
                         where(b.group, b.triangle) + " overlap in UV layer 1 (one material, one image)";
      else
        result.problem = "object " + na + ": " + where(a.group, a.triangle) + " and object " + nb + ": " +
                         where(b.group, b.triangle) + " overlap in UV layer 1 (one material, one image)";
      result.valid = false;
      return false;
    });
    if (!result.valid) return result;
  }
  return {true, {}};
}

} // namespace aam::filters::baker
