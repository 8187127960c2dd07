// Broken UV seams (see uv_seams.h for the definitions).

#include "uv_seams.h"

#include "common/union_find.h"

#include <aam/aamio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace aam::bench {
namespace {

struct D2 {
  double x = 0, y = 0;
};
struct D3 {
  double x = 0, y = 0, z = 0;
};

D2 operator-(D2 a, D2 b) {
  return {a.x - b.x, a.y - b.y};
}
double dot(D2 a, D2 b) {
  return a.x * b.x + a.y * b.y;
}
double dist(D3 a, D3 b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}
D3 to_d3(const Vec3& v) {
  return {v.x, v.y, v.z};
}

uint32_t bits(float f) {
  f += 0.0f; // -0 as 0
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
uint64_t uv_key(const Vec2& uv) {
  return uint64_t(bits(uv.x)) << 32 | bits(uv.y);
}

struct PosKey {
  uint32_t a, b, c;
  bool operator==(const PosKey& o) const { return a == o.a && b == o.b && c == o.c; }
};
struct PosKeyHash {
  size_t operator()(const PosKey& k) const {
    uint64_t h = (uint64_t(k.a) << 32 | k.b) * 0x9E3779B97F4A7C15ull ^ k.c * 0xC2B2AE3D27D4EB4Full;
    return static_cast<size_t>(h ^ (h >> 31));
  }
};

/// Ids for positions by value.
class PositionIds {
public:
  uint32_t id(const Vec3& p) {
    auto [it, added] = ids_.try_emplace(PosKey{bits(p.x), bits(p.y), bits(p.z)}, uint32_t(ids_.size()));
    (void)added;
    return it->second;
  }
  size_t size() const { return ids_.size(); }

private:
  std::unordered_map<PosKey, uint32_t, PosKeyHash> ids_;
};

/// A triangle of one layer: positions (and their ids by value) and UVs.
struct LayerTriangle {
  std::array<uint32_t, 3> pid{};
  std::array<D3, 3> pos{};
  std::array<Vec2, 3> uv{};
};

/// Every triangle of `o` in `doc` with a UV in `layer`.
std::vector<LayerTriangle> layer_triangles(const Document& doc, const Object& o, int layer,
                                           PositionIds& ids) {
  std::vector<LayerTriangle> out;
  for (const Group& g : o.groups) {
    const int streams = g.tex_stream_count();
    const Material* m = group_material(doc, o, g);
    int stream = -1;
    for (int s = 0; s < streams; ++s)
      if (texture_layer_of_stream(m, streams, s) == layer) stream = s;
    if (stream < 0) continue;
    const auto& tex = g.tex[static_cast<size_t>(stream)];
    for (size_t t = 0; t < g.triangles.size(); ++t) {
      LayerTriangle lt;
      for (size_t c = 0; c < 3; ++c) {
        const Vec3& p = o.positions[g.triangles[t].v[c]];
        lt.pid[c] = ids.id(p);
        lt.pos[c] = to_d3(p);
        lt.uv[c] = o.tex_coords[tex[t][c]];
      }
      out.push_back(lt);
    }
  }
  return out;
}

/// Closest point of triangle (a, b, c) to p, as barycentric weights
/// (Ericson, Real-Time Collision Detection, 5.1.5), and its squared distance.
std::array<double, 3> closest_barycentric(D2 p, D2 a, D2 b, D2 c, double* d2) {
  const D2 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), e1 = dot(ac, ap);
  std::array<double, 3> w;
  auto done = [&](std::array<double, 3> r) {
    const double x = r[0] * a.x + r[1] * b.x + r[2] * c.x - p.x;
    const double y = r[0] * a.y + r[1] * b.y + r[2] * c.y - p.y;
    *d2 = x * x + y * y;
    return r;
  };
  if (d1 <= 0 && e1 <= 0) return done({1, 0, 0});
  const D2 bp = p - b;
  const double d3 = dot(ab, bp), e3 = dot(ac, bp);
  if (d3 >= 0 && e3 <= d3) return done({0, 1, 0});
  const double vc = d1 * e3 - d3 * e1;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return done({1 - v, v, 0});
  }
  const D2 cp = p - c;
  const double d5 = dot(ab, cp), e5 = dot(ac, cp);
  if (e5 >= 0 && d5 <= e5) return done({0, 0, 1});
  const double vb = d5 * e1 - d1 * e5;
  if (vb <= 0 && e1 >= 0 && e5 <= 0) {
    const double v = e1 / (e1 - e5);
    return done({1 - v, 0, v});
  }
  const double va = d3 * e5 - d5 * e3;
  if (va <= 0 && (e3 - d3) >= 0 && (d5 - e5) >= 0) {
    const double v = (e3 - d3) / ((e3 - d3) + (d5 - e5));
    return done({0, 1 - v, v});
  }
  const double denom = va + vb + vc;
  if (!(std::fabs(denom) > 0)) return done({1, 0, 0}); // degenerate UV triangle: its first corner
  w = {va / denom, vb / denom, vc / denom};
  return done(w);
}

/// A uniform grid over the input's UV triangles of one layer.
class UvGrid {
public:
  UvGrid(const std::vector<LayerTriangle>& tris) : tris_(tris) {
    lo_ = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    D2 hi{-lo_.x, -lo_.y};
    for (const LayerTriangle& t : tris)
      for (const Vec2& uv : t.uv) {
        lo_ = {std::min(lo_.x, double(uv.x)), std::min(lo_.y, double(uv.y))};
        hi = {std::max(hi.x, double(uv.x)), std::max(hi.y, double(uv.y))};
      }
    if (tris.empty()) lo_ = hi = {0, 0};
    extent_ = std::max({hi.x - lo_.x, hi.y - lo_.y, 1e-30});
    n_ = static_cast<int>(std::clamp(std::ceil(std::sqrt(double(tris.size()))), 1.0, 4096.0));
    cell_ = extent_ / n_;
    std::vector<uint32_t> count(size_t(n_) * n_ + 1, 0);
    auto for_cells = [&](const LayerTriangle& t, auto&& f) {
      double x0 = t.uv[0].x, x1 = x0, y0 = t.uv[0].y, y1 = y0;
      for (const Vec2& uv : t.uv)
        x0 = std::min(x0, double(uv.x)), x1 = std::max(x1, double(uv.x)), y0 = std::min(y0, double(uv.y)),
        y1 = std::max(y1, double(uv.y));
      for (int j = cell_of(y0 - lo_.y); j <= cell_of(y1 - lo_.y); ++j)
        for (int i = cell_of(x0 - lo_.x); i <= cell_of(x1 - lo_.x); ++i)
          f(size_t(j) * n_ + i);
    };
    for (const LayerTriangle& t : tris)
      for_cells(t, [&](size_t c) { ++count[c + 1]; });
    std::partial_sum(count.begin(), count.end(), count.begin());
    start_ = count;
    items_.resize(count.back());
    for (uint32_t k = 0; k < tris.size(); ++k)
      for_cells(tris[k], [&](size_t c) { items_[count[c]++] = k; });
  }

  double extent() const { return extent_; }

  /// Calls f(triangle, squared distance, barycentrics) for every triangle
  /// whose cell is within `radius` of `p`.
  template <class F> void near(D2 p, double radius, F&& f) const {
    const int i0 = cell_of(p.x - radius - lo_.x), i1 = cell_of(p.x + radius - lo_.x);
    const int j0 = cell_of(p.y - radius - lo_.y), j1 = cell_of(p.y + radius - lo_.y);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const size_t c = size_t(j) * n_ + i;
        for (uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
          const LayerTriangle& t = tris_[items_[k]];
          double d2 = 0;
          const auto w = closest_barycentric(p, {t.uv[0].x, t.uv[0].y}, {t.uv[1].x, t.uv[1].y},
                                             {t.uv[2].x, t.uv[2].y}, &d2);
          f(items_[k], d2, w);
        }
      }
  }

private:
  int cell_of(double x) const { return std::clamp(static_cast<int>(std::floor(x / cell_)), 0, n_ - 1); }

  const std::vector<LayerTriangle>& tris_;
  D2 lo_;
  double extent_ = 0, cell_ = 0;
  int n_ = 1;
  std::vector<uint32_t> start_, items_;
};

double mean_edge_length(const std::vector<LayerTriangle>& tris, bool uv) {
  double sum = 0;
  size_t n = 0;
  for (const LayerTriangle& t : tris)
    for (int k = 0; k < 3; ++k) {
      const int l = (k + 1) % 3;
      if (uv)
        sum += std::hypot(double(t.uv[k].x) - t.uv[l].x, double(t.uv[k].y) - t.uv[l].y);
      else
        sum += dist(t.pos[k], t.pos[l]);
      ++n;
    }
  return n ? sum / double(n) : 0.0;
}

/// Positions (ids) with two or more distinct UVs.
size_t seam_vertex_count(const std::vector<LayerTriangle>& tris, size_t position_count) {
  std::vector<std::pair<uint32_t, uint64_t>> corners;
  corners.reserve(tris.size() * 3);
  for (const LayerTriangle& t : tris)
    for (int c = 0; c < 3; ++c)
      corners.emplace_back(t.pid[c], uv_key(t.uv[c]));
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  std::vector<uint8_t> uvs(position_count, 0);
  size_t n = 0;
  for (const auto& [p, uv] : corners) {
    (void)uv;
    if (++uvs[p] == 2) ++n;
    uvs[p] = std::min<uint8_t>(uvs[p], 2);
  }
  return n;
}

/// Chart of every input triangle (union of triangles across edges with the
/// same UVs at both ends); returns the number of charts.
size_t charts_of(const std::vector<LayerTriangle>& tris, std::vector<uint32_t>& chart) {
  struct EdgeSide {
    uint64_t edge;
    uint64_t uv_lo, uv_hi; ///< UV at the smaller / larger position id
    uint32_t tri;
  };
  std::vector<EdgeSide> sides;
  sides.reserve(tris.size() * 3);
  for (uint32_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int l = (k + 1) % 3;
      uint32_t a = tris[t].pid[k], b = tris[t].pid[l];
      uint64_t ua = uv_key(tris[t].uv[k]), ub = uv_key(tris[t].uv[l]);
      if (a == b) continue;
      if (a > b) std::swap(a, b), std::swap(ua, ub);
      sides.push_back({uint64_t(a) << 32 | b, ua, ub, t});
    }
  std::sort(sides.begin(), sides.end(), [](const EdgeSide& x, const EdgeSide& y) { return x.edge < y.edge; });
  aam::filters::UnionFind uf(tris.size());
  for (size_t i = 0; i < sides.size();) {
    size_t j = i;
    while (j < sides.size() && sides[j].edge == sides[i].edge)
      ++j;
    for (size_t a = i; a < j; ++a)
      for (size_t b = a + 1; b < j; ++b)
        if (sides[a].uv_lo == sides[b].uv_lo && sides[a].uv_hi == sides[b].uv_hi)
          uf.unite(sides[a].tri, sides[b].tri);
    i = j;
  }
  chart.resize(tris.size());
  std::unordered_map<uint32_t, uint32_t> ids;
  for (uint32_t t = 0; t < tris.size(); ++t)
    chart[t] = ids.try_emplace(uf.find(t), uint32_t(ids.size())).first->second;
  return ids.size();
}

/// One layer of one object pair, added into `r`.
void compare_layer(const Document& in_doc, const Object& in, const Document& out_doc, const Object& out,
                   int layer, double tolerance, double diagonal, SeamLayerReport& r, double& deviation_sum,
                   size_t& deviation_count) {
  PositionIds in_ids, out_ids;
  const std::vector<LayerTriangle> src = layer_triangles(in_doc, in, layer, in_ids);
  const std::vector<LayerTriangle> dst = layer_triangles(out_doc, out, layer, out_ids);
  if (src.empty()) return;
  std::vector<uint32_t> chart;
  r.input_charts += charts_of(src, chart);
  r.input_seam_vertices += seam_vertex_count(src, in_ids.size());
  r.output_seam_vertices += seam_vertex_count(dst, out_ids.size());

  const UvGrid grid(src);
  const double tol_uv = 1e-5 * grid.extent() * std::sqrt(2.0);
  const double snap = 0.25 * mean_edge_length(src, true);
  const double gap_limit = tolerance * mean_edge_length(src, false);
  const double gap_unit = mean_edge_length(src, false);

  // The charts a UV lies in (see uv_seams.h), sorted.
  auto charts_at = [&](const Vec2& uv, std::vector<uint32_t>& out_charts) {
    out_charts.clear();
    double best = std::numeric_limits<double>::max();
    uint32_t best_chart = 0;
    grid.near({uv.x, uv.y}, snap, [&](uint32_t t, double d2, const std::array<double, 3>&) {
      if (d2 <= tol_uv * tol_uv) out_charts.push_back(chart[t]);
      if (d2 < best) best = d2, best_chart = chart[t];
    });
    if (out_charts.empty() && best <= snap * snap) out_charts.push_back(best_chart);
    std::sort(out_charts.begin(), out_charts.end());
    out_charts.erase(std::unique(out_charts.begin(), out_charts.end()), out_charts.end());
  };
  // The preimage of `uv` through chart `c`: its nearest point among c's UV triangles.
  auto preimage = [&](const Vec2& uv, uint32_t c) {
    double best = std::numeric_limits<double>::max();
    D3 q;
    grid.near({uv.x, uv.y}, snap, [&](uint32_t t, double d2, const std::array<double, 3>& w) {
      if (chart[t] != c || d2 >= best) return;
      best = d2;
      const LayerTriangle& s = src[t];
      q = {w[0] * s.pos[0].x + w[1] * s.pos[1].x + w[2] * s.pos[2].x,
           w[0] * s.pos[0].y + w[1] * s.pos[1].y + w[2] * s.pos[2].y,
           w[0] * s.pos[0].z + w[1] * s.pos[1].z + w[2] * s.pos[2].z};
    });
    return q;
  };

  // Every corner's preimage, by output position, for the gaps.
  std::vector<std::pair<uint32_t, D3>> preimages;
  preimages.reserve(dst.size() * 3);
  std::array<std::vector<uint32_t>, 3> sets;
  std::vector<uint32_t> common, tmp;
  for (const LayerTriangle& t : dst) {
    r.output_corners += 3;
    for (int c = 0; c < 3; ++c)
      charts_at(t.uv[c], sets[c]);
    std::set_intersection(sets[0].begin(), sets[0].end(), sets[1].begin(), sets[1].end(),
                          std::back_inserter(tmp));
    std::set_intersection(tmp.begin(), tmp.end(), sets[2].begin(), sets[2].end(), std::back_inserter(common));
    tmp.clear();
    if (common.empty()) {
      ++r.straddling_triangles;
      continue;
    }
    const uint32_t c0 = common.front();
    common.clear();
    for (int c = 0; c < 3; ++c) {
      const D3 q = preimage(t.uv[c], c0);
      const double dev = dist(q, t.pos[c]) / diagonal;
      r.max_deviation = std::max(r.max_deviation, dev);
      deviation_sum += dev;
      ++deviation_count;
      preimages.emplace_back(t.pid[c], q);
    }
  }
  std::sort(preimages.begin(), preimages.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < preimages.size();) {
    size_t j = i;
    double g = 0;
    while (j < preimages.size() && preimages[j].first == preimages[i].first)
      ++j;
    for (size_t a = i; a < j; ++a)
      for (size_t b = a + 1; b < j; ++b)
        g = std::max(g, dist(preimages[a].second, preimages[b].second));
    if (g > gap_limit) ++r.torn_vertices;
    if (gap_unit > 0) r.max_gap = std::max(r.max_gap, g / gap_unit);
    i = j;
  }
}

} // namespace

SeamReport count_broken_seams(const Document& input, const Document& output, double tolerance) {
  SeamReport report;
  report.tolerance = tolerance;
  if (input.objects.size() != output.objects.size()) {
    report.error = "the output has " + std::to_string(output.objects.size()) + " objects, the input " +
                   std::to_string(input.objects.size());
    return report;
  }
  // The input's diagonal, over every object.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const Object& o : input.objects)
    for (const Vec3& p : o.positions) {
      const double v[3] = {p.x, p.y, p.z};
      for (int k = 0; k < 3; ++k)
        lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
    }
  const double diagonal =
      std::max(1e-30, std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                (hi[2] - lo[2]) * (hi[2] - lo[2])));
  for (int layer = 0; layer < 2; ++layer) {
    SeamLayerReport r;
    r.layer = layer;
    double deviation_sum = 0;
    size_t deviation_count = 0;
    for (size_t i = 0; i < input.objects.size(); ++i)
      compare_layer(input, input.objects[i], output, output.objects[i], layer, tolerance, diagonal, r,
                    deviation_sum, deviation_count);
    if (r.input_charts == 0) continue;
    r.mean_deviation = deviation_count ? deviation_sum / double(deviation_count) : 0.0;
    report.layers.push_back(r);
  }
  return report;
}

} // namespace aam::bench
