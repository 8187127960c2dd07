// bake/atlas: the lightmap UV layer. Every expectation is computed here,
// independently of the atlas: overlaps with an exhaustive exact test on the
// integer grid the UVs are promised on, padding on a texel grid rasterized
// here, texel density and stretch from the triangles' own areas; and
// check_layer1 on hand-made overlapping, out-of-range and missing layers.
#include "bake/atlas.h"

#include "generators.h"
#include "test_paths.h"

#include <aam/aamio.h>
#include <aam/queries.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <numeric>
#include <set>

namespace aam {
namespace {

using filters::baker::Atlas;
using filters::baker::AtlasOptions;
using filters::baker::check_layer1;
using filters::baker::LayerCheck;
using filters::baker::make_atlas;

constexpr double kPi = 3.14159265358979323846;

// ---- documents ------------------------------------------------------------------------------------

/// An object in a document of its own: positions and triangles (one group,
/// id 0), masks per triangle (default: all 1).
struct MeshBuilder {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  uint32_t vertex(float x, float y, float z) {
    positions.push_back({x, y, z});
    return uint32_t(positions.size() - 1);
  }
  void triangle(uint32_t a, uint32_t b, uint32_t c, uint32_t mask = 1) {
    triangles.push_back({{a, b, c}, mask});
  }
  Object object(const std::string& name = "mesh") const {
    Object o;
    o.name = name;
    o.positions = positions;
    Group g;
    g.triangles = triangles;
    o.groups.push_back(g);
    return o;
  }
};

Document document_of(std::vector<Object> objects) {
  Document doc;
  doc.objects = std::move(objects);
  for (size_t i = 0; i < doc.objects.size(); ++i)
    doc.objects[i].id = int32_t(i);
  return doc;
}

/// A unit cube, 24 vertices (split per face, as exporters write), face k
/// with smoothing mask 1 << k (or `mask` for all when given).
Document unit_cube(int mask = -1) {
  MeshBuilder m;
  // Each face: origin corner and two edge directions (outward normal = u x v).
  const float faces[6][9] = {
      {0, 0, 0, 0, 1, 0, 1, 0, 0}, // z = 0, normal -z
      {0, 0, 1, 1, 0, 0, 0, 1, 0}, // z = 1, +z
      {0, 0, 0, 1, 0, 0, 0, 0, 1}, // y = 0, -y
      {0, 1, 0, 0, 0, 1, 1, 0, 0}, // y = 1, +y
      {0, 0, 0, 0, 0, 1, 0, 1, 0}, // x = 0, -x
      {1, 0, 0, 0, 1, 0, 0, 0, 1}, // x = 1, +x
  };
  for (int f = 0; f < 6; ++f) {
    const float* o = faces[f];
    const float* u = o + 3;
    const float* v = o + 6;
    uint32_t c[4];
    for (int k = 0; k < 4; ++k) {
      const float a = (k == 1 || k == 2) ? 1.f : 0.f, b = (k >= 2) ? 1.f : 0.f;
      c[k] = m.vertex(o[0] + a * u[0] + b * v[0], o[1] + a * u[1] + b * v[1], o[2] + a * u[2] + b * v[2]);
    }
    const uint32_t s = mask < 0 ? (1u << f) : uint32_t(mask);
    m.triangle(c[0], c[1], c[2], s);
    m.triangle(c[0], c[2], c[3], s);
  }
  return document_of({m.object("cube")});
}

/// An n x n grid of quads over [0, size]^2 at z = 0, one smoothing group;
/// with `seam`, the vertices of column n/2 are duplicated for the right half
/// (as an exporter splits vertices along a UV seam).
Document plane_grid(int n, float size, bool seam = false) {
  MeshBuilder m;
  std::vector<uint32_t> left((n + 1) * (n + 1)), right((n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float x = size * float(i) / float(n), y = size * float(j) / float(n);
      left[j * (n + 1) + i] = m.vertex(x, y, 0);
      right[j * (n + 1) + i] = seam && i == n / 2 ? m.vertex(x, y, 0) : left[j * (n + 1) + i];
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto& idx = i >= n / 2 ? right : left;
      const uint32_t a = idx[j * (n + 1) + i], b = idx[j * (n + 1) + i + 1],
                     c = idx[(j + 1) * (n + 1) + i + 1], d = idx[(j + 1) * (n + 1) + i];
      m.triangle(a, b, c);
      m.triangle(a, c, d);
    }
  return document_of({m.object("plane")});
}

/// An open tube of radius r, height h, `segments` around (shared vertices all
/// around: the tube has no seam), `rings` quads high, one smoothing group.
Document cylinder(int segments, int rings, float r, float h) {
  MeshBuilder m;
  auto index = [&](int s, int k) { return uint32_t((k * segments) + (s % segments)); };
  for (int k = 0; k <= rings; ++k)
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * kPi * s / segments;
      m.vertex(float(r * std::cos(a)), float(r * std::sin(a)), h * float(k) / float(rings));
    }
  for (int k = 0; k < rings; ++k)
    for (int s = 0; s < segments; ++s) {
      m.triangle(index(s, k), index(s + 1, k), index(s + 1, k + 1));
      m.triangle(index(s, k), index(s + 1, k + 1), index(s, k + 1));
    }
  return document_of({m.object("tube")});
}

/// A UV sphere (`rings` x `segments`), one smoothing group, closed.
Document sphere(int segments, int rings, float r) {
  MeshBuilder m;
  const uint32_t south = m.vertex(0, 0, -r);
  std::vector<uint32_t> ring_start;
  for (int k = 1; k < rings; ++k) {
    ring_start.push_back(uint32_t(m.positions.size()));
    const double t = kPi * k / rings - kPi / 2;
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * kPi * s / segments;
      m.vertex(float(r * std::cos(t) * std::cos(a)), float(r * std::cos(t) * std::sin(a)),
               float(r * std::sin(t)));
    }
  }
  const uint32_t north = m.vertex(0, 0, r);
  auto at = [&](int k, int s) { return ring_start[size_t(k)] + uint32_t(s % segments); };
  for (int s = 0; s < segments; ++s)
    m.triangle(south, at(0, s + 1), at(0, s));
  for (int k = 0; k + 1 < rings - 1; ++k)
    for (int s = 0; s < segments; ++s) {
      m.triangle(at(k, s), at(k, s + 1), at(k + 1, s + 1));
      m.triangle(at(k, s), at(k + 1, s + 1), at(k + 1, s));
    }
  for (int s = 0; s < segments; ++s)
    m.triangle(at(rings - 2, s), at(rings - 2, s + 1), north);
  return document_of({m.object("sphere")});
}

// ---- independent checks ---------------------------------------------------------------------------

constexpr double kGrid = 16777216.0; // the atlas promises UVs on multiples of 2^-24

struct P {
  int64_t x, y;
};
int64_t orient(const P& a, const P& b, const P& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}
int sign(int64_t v) {
  return v > 0 ? 1 : v < 0 ? -1 : 0;
}

/// Positive-area intersection of two triangles (exact): for each triangle
/// and each of its edges, some vertex of the other lies strictly inside.
bool overlap(const std::array<P, 3>& a, const std::array<P, 3>& b) {
  const int sa = sign(orient(a[0], a[1], a[2])), sb = sign(orient(b[0], b[1], b[2]));
  if (sa == 0 || sb == 0) return false;
  for (int k = 0; k < 3; ++k) {
    bool in = false;
    for (int q = 0; q < 3; ++q)
      in = in || sa * sign(orient(a[k], a[(k + 1) % 3], b[q])) > 0;
    if (!in) return false;
    in = false;
    for (int q = 0; q < 3; ++q)
      in = in || sb * sign(orient(b[k], b[(k + 1) % 3], a[q])) > 0;
    if (!in) return false;
  }
  return true;
}

std::array<P, 3> grid_corners(const Atlas& atlas, size_t t) {
  std::array<P, 3> p;
  for (int k = 0; k < 3; ++k) {
    const double x = double(atlas.triangle_uv[t][k].x) * kGrid, y = double(atlas.triangle_uv[t][k].y) * kGrid;
    p[k] = {int64_t(x), int64_t(y)};
  }
  return p;
}

/// Every UV in [0, 1] and on the 2^-24 grid; no two triangles of one page
/// overlapping (all pairs, with a box pre-test only).
void expect_valid_layout(const Atlas& atlas, const Document& doc) {
  ASSERT_EQ(atlas.triangles.size(), doc.triangle_count());
  ASSERT_EQ(atlas.triangle_uv.size(), doc.triangle_count());
  ASSERT_EQ(atlas.triangle_page.size(), doc.triangle_count());
  size_t t = 0;
  for (uint32_t o = 0; o < doc.objects.size(); ++o)
    for (uint32_t g = 0; g < doc.objects[o].groups.size(); ++g)
      for (uint32_t i = 0; i < doc.objects[o].groups[g].triangles.size(); ++i, ++t) {
        ASSERT_EQ(atlas.triangles[t].object, o);
        ASSERT_EQ(atlas.triangles[t].group, g);
        ASSERT_EQ(atlas.triangles[t].triangle, i);
      }
  for (size_t i = 0; i < atlas.triangle_uv.size(); ++i) {
    ASSERT_LT(atlas.triangle_page[i], atlas.pages);
    for (const Vec2& uv : atlas.triangle_uv[i]) {
      ASSERT_TRUE(uv.x >= 0 && uv.x <= 1 && uv.y >= 0 && uv.y <= 1)
          << "triangle " << i << ": " << uv.x << ", " << uv.y;
      ASSERT_EQ(std::floor(double(uv.x) * kGrid), double(uv.x) * kGrid) << "not on the 2^-24 grid";
      ASSERT_EQ(std::floor(double(uv.y) * kGrid), double(uv.y) * kGrid) << "not on the 2^-24 grid";
    }
  }
  struct Item {
    std::array<P, 3> p;
    int64_t box[4];
    size_t index;
  };
  std::vector<std::vector<Item>> pages(atlas.pages);
  for (size_t i = 0; i < atlas.triangle_uv.size(); ++i) {
    Item it{grid_corners(atlas, i), {}, i};
    it.box[0] = std::min({it.p[0].x, it.p[1].x, it.p[2].x});
    it.box[1] = std::min({it.p[0].y, it.p[1].y, it.p[2].y});
    it.box[2] = std::max({it.p[0].x, it.p[1].x, it.p[2].x});
    it.box[3] = std::max({it.p[0].y, it.p[1].y, it.p[2].y});
    pages[atlas.triangle_page[i]].push_back(it);
  }
  size_t overlaps = 0;
  for (auto& items : pages) {
    std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.box[0] < b.box[0]; });
    for (size_t i = 0; i < items.size(); ++i)
      for (size_t j = i + 1; j < items.size() && items[j].box[0] < items[i].box[2]; ++j) {
        if (items[j].box[1] >= items[i].box[3] || items[i].box[1] >= items[j].box[3]) continue;
        if (overlap(items[i].p, items[j].p)) {
          if (overlaps++ < 5)
            ADD_FAILURE() << "triangles " << items[i].index << " and " << items[j].index
                          << " overlap on page " << atlas.triangle_page[items[i].index];
        }
      }
  }
  EXPECT_EQ(overlaps, 0u);
  EXPECT_EQ(atlas.stats.overlaps, 0u);
}

/// Whether the closed texel square (i, j) touches the closed triangle, exactly
/// (resolution a power of two: texel corners are on the 2^-24 grid).
bool touches(const std::array<P, 3>& t, int64_t cell, int64_t i, int64_t j) {
  const int64_t x0 = i * cell, y0 = j * cell, x1 = x0 + cell, y1 = y0 + cell;
  const int64_t tx0 = std::min({t[0].x, t[1].x, t[2].x}), tx1 = std::max({t[0].x, t[1].x, t[2].x});
  const int64_t ty0 = std::min({t[0].y, t[1].y, t[2].y}), ty1 = std::max({t[0].y, t[1].y, t[2].y});
  if (tx1 < x0 || tx0 > x1 || ty1 < y0 || ty0 > y1) return false;
  const P corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  const int s = sign(orient(t[0], t[1], t[2]));
  for (int k = 0; k < 3; ++k) {
    const P &a = t[k], &b = t[(k + 1) % 3];
    if (a.x == b.x && a.y == b.y) continue;
    int pos = 0, neg = 0;
    for (const P& c : corners) {
      const int o = sign(orient(a, b, c));
      pos += o > 0;
      neg += o < 0;
    }
    if (s > 0 && neg == 4) return false;
    if (s < 0 && pos == 4) return false;
    if (s == 0 && (neg == 4 || pos == 4)) return false;
  }
  return true;
}

/// Rasterizes every triangle conservatively on its page and checks that
/// texels of two charts are more than `padding` apart (Chebyshev distance in
/// texels) and that nothing is within `padding` of the border. Also checks
/// that each chart is one piece in UV: its triangles linked through corners
/// that share both the UV point and the position. Returns covered texels.
size_t expect_padding(const Atlas& atlas, const Document& doc, int padding) {
  const int res = atlas.resolution;
  EXPECT_EQ(int64_t(kGrid) % res, 0) << "the padding check needs a power-of-two resolution";
  const int64_t cell = int64_t(kGrid) / res;
  std::vector<std::vector<int>> owner(atlas.pages, std::vector<int>(size_t(res) * res, -1));
  for (size_t t = 0; t < atlas.triangle_uv.size(); ++t) {
    const auto p = grid_corners(atlas, t);
    const int64_t i0 = std::max<int64_t>(0, std::min({p[0].x, p[1].x, p[2].x}) / cell - 1);
    const int64_t i1 = std::min<int64_t>(res - 1, std::max({p[0].x, p[1].x, p[2].x}) / cell);
    const int64_t j0 = std::max<int64_t>(0, std::min({p[0].y, p[1].y, p[2].y}) / cell - 1);
    const int64_t j1 = std::min<int64_t>(res - 1, std::max({p[0].y, p[1].y, p[2].y}) / cell);
    auto& own = owner[atlas.triangle_page[t]];
    for (int64_t j = j0; j <= j1; ++j)
      for (int64_t i = i0; i <= i1; ++i) {
        if (!touches(p, cell, i, j)) continue;
        int& o = own[size_t(j * res + i)];
        const int chart = int(atlas.triangle_chart[t]);
        if (o >= 0 && o != chart) {
          ADD_FAILURE() << "texel " << i << "," << j << " touched by charts " << o << " and " << chart;
          return 0;
        }
        o = chart;
      }
  }
  size_t covered = 0, failures = 0;
  for (size_t page = 0; page < owner.size(); ++page)
    for (int j = 0; j < res; ++j)
      for (int i = 0; i < res; ++i) {
        const int o = owner[page][size_t(j * res + i)];
        if (o < 0) continue;
        ++covered;
        if (i < padding || j < padding || i >= res - padding || j >= res - padding) {
          if (failures++ < 5)
            ADD_FAILURE() << "texel " << i << "," << j << " within the padding of the border";
        }
        for (int dj = -padding; dj <= padding; ++dj)
          for (int di = -padding; di <= padding; ++di) {
            const int x = i + di, y = j + dj;
            if (x < 0 || y < 0 || x >= res || y >= res) continue;
            const int q = owner[page][size_t(y * res + x)];
            if (q >= 0 && q != o && failures++ < 5)
              ADD_FAILURE() << "charts " << o << " and " << q << " only "
                            << std::max(std::abs(di), std::abs(dj)) - 1 << " texels apart at " << i << ","
                            << j << " (page " << page << ")";
          }
      }
  EXPECT_EQ(failures, 0u);
  // Each chart one piece: union-find over its triangles through shared
  // (UV point, position) corners.
  std::vector<size_t> parent(atlas.triangle_uv.size());
  std::iota(parent.begin(), parent.end(), size_t(0));
  std::function<size_t(size_t)> find = [&](size_t a) {
    return parent[a] == a ? a : parent[a] = find(parent[a]);
  };
  std::map<std::tuple<uint32_t, uint32_t, float, float, float, float, float>, size_t> seen;
  for (size_t t = 0; t < atlas.triangles.size(); ++t) {
    const auto& ref = atlas.triangles[t];
    const Object& o = doc.objects[ref.object];
    const Triangle& tri = o.groups[ref.group].triangles[ref.triangle];
    for (int k = 0; k < 3; ++k) {
      const Vec3 q = o.positions[tri.v[k]];
      const auto key = std::make_tuple(ref.object, atlas.triangle_chart[t], atlas.triangle_uv[t][k].x,
                                       atlas.triangle_uv[t][k].y, q.x + 0.f, q.y + 0.f, q.z + 0.f);
      auto it = seen.emplace(key, t).first;
      parent[find(t)] = find(it->second);
    }
  }
  std::map<uint32_t, std::set<size_t>> pieces;
  for (size_t t = 0; t < atlas.triangles.size(); ++t)
    pieces[atlas.triangle_chart[t]].insert(find(t));
  for (const auto& [chart, roots] : pieces)
    EXPECT_EQ(roots.size(), 1u) << "chart " << chart << " is " << roots.size() << " pieces in UV";
  return covered;
}

struct Measured {
  double density_spread = 0; ///< max/min over charts (of 1 texel or more) of surface area / UV area
  double l2 = 0;             ///< Sander L2 stretch, normalized
  double surface = 0, uv = 0;
};

/// Per chart surface area per texel area, and the normalized L2 stretch,
/// from the document's positions and the atlas' UVs.
Measured measure(const Atlas& atlas, const Document& doc) {
  std::map<uint32_t, std::pair<double, double>> chart_area;
  double weighted = 0;
  Measured m;
  const double res = atlas.resolution;
  for (size_t t = 0; t < atlas.triangles.size(); ++t) {
    const auto& ref = atlas.triangles[t];
    const Object& o = doc.objects[ref.object];
    const Triangle& tri = o.groups[ref.group].triangles[ref.triangle];
    double q[3][3], u[3][2];
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = o.positions[tri.v[k]];
      q[k][0] = p.x;
      q[k][1] = p.y;
      q[k][2] = p.z;
      u[k][0] = atlas.triangle_uv[t][k].x * res;
      u[k][1] = atlas.triangle_uv[t][k].y * res;
    }
    double e1[3], e2[3];
    for (int a = 0; a < 3; ++a) {
      e1[a] = q[1][a] - q[0][a];
      e2[a] = q[2][a] - q[0][a];
    }
    const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                 cz = e1[0] * e2[1] - e1[1] * e2[0];
    const double area = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
    const double s1 = u[1][0] - u[0][0], t1 = u[1][1] - u[0][1], s2 = u[2][0] - u[0][0],
                 t2 = u[2][1] - u[0][1];
    const double det = s1 * t2 - s2 * t1;
    chart_area[atlas.triangle_chart[t]].first += area;
    chart_area[atlas.triangle_chart[t]].second += std::abs(det) / 2;
    if (!(area > 0) || det == 0) continue;
    double ss[3], st[3];
    for (int a = 0; a < 3; ++a) {
      ss[a] = (e1[a] * t2 - e2[a] * t1) / det;
      st[a] = (e2[a] * s1 - e1[a] * s2) / det;
    }
    weighted +=
        area * 0.5 *
        (ss[0] * ss[0] + ss[1] * ss[1] + ss[2] * ss[2] + st[0] * st[0] + st[1] * st[1] + st[2] * st[2]);
    m.surface += area;
    m.uv += std::abs(det) / 2;
  }
  double lo = INFINITY, hi = 0;
  // note: a chart below one texel may be a sliver whose UV area is mostly
  // rounding to the 2^-24 grid; its density means nothing.
  for (const auto& [c, a] : chart_area)
    if (a.first > 0 && a.second >= 1) {
      lo = std::min(lo, a.first / a.second);
      hi = std::max(hi, a.first / a.second);
    }
  m.density_spread = hi > 0 ? hi / lo : 0;
  m.l2 = m.surface > 0 ? std::sqrt(weighted / m.surface) * std::sqrt(m.uv / m.surface) : 0;
  return m;
}

Atlas run(const Document& doc, const AtlasOptions& options = {}) {
  Atlas atlas;
  const Status s = make_atlas(doc, options, &atlas);
  EXPECT_TRUE(s.ok()) << s.message;
  return atlas;
}

/// All the layout checks at once.
void expect_all(const Atlas& atlas, const Document& doc, const AtlasOptions& options) {
  expect_valid_layout(atlas, doc);
  if (::testing::Test::HasFatalFailure()) return;
  const size_t covered = expect_padding(atlas, doc, options.padding);
  EXPECT_EQ(covered, atlas.stats.covered_texels);
}

// ---- generated layers -----------------------------------------------------------------------------

TEST(Atlas, CubeSixSmoothingGroupsSixEqualCharts) {
  const Document doc = unit_cube();
  AtlasOptions options;
  options.resolution = 256;
  const Atlas atlas = run(doc, options);
  expect_all(atlas, doc, options);
  EXPECT_EQ(atlas.charts.size(), 6u);
  EXPECT_EQ(atlas.pages, 1u);
  // Each chart: the two triangles of one face, UV area 1 / texel_size^2.
  std::map<uint32_t, double> uv_area;
  for (size_t t = 0; t < atlas.triangles.size(); ++t) {
    const auto& p = atlas.triangle_uv[t];
    uv_area[atlas.triangle_chart[t]] += std::abs((double(p[1].x) - p[0].x) * (double(p[2].y) - p[0].y) -
                                                 (double(p[1].y) - p[0].y) * (double(p[2].x) - p[0].x)) /
                                        2 * 256 * 256;
    EXPECT_EQ(atlas.triangle_chart[t], atlas.triangle_chart[t - t % 2])
        << "a face's two triangles, one chart";
  }
  ASSERT_EQ(uv_area.size(), 6u);
  const double expected = 1 / (atlas.texel_size * atlas.texel_size);
  for (const auto& [c, a] : uv_area)
    EXPECT_NEAR(a, expected, expected * 1e-4) << "chart " << c;
  const Measured m = measure(atlas, doc);
  EXPECT_NEAR(m.density_spread, 1, 1e-4);
  EXPECT_NEAR(m.l2, 1, 1e-4);
  EXPECT_NEAR(atlas.stats.density_spread, 1, 1e-4);
  // The default texel size fills one page: at least a third of it here (six
  // squares with padding in a 256 page).
  EXPECT_GT(atlas.stats.fill, 0.33);
}

TEST(Atlas, CubeOneSmoothingGroupSplitsAtTheRightAngles) {
  // One mask everywhere: the 90-degree edges are more than chart_angle.
  const Document doc = unit_cube(1);
  AtlasOptions options;
  options.resolution = 256;
  const Atlas atlas = run(doc, options);
  expect_all(atlas, doc, options);
  EXPECT_EQ(atlas.charts.size(), 6u);
  // With chart_angle above 90 the cube is one closed piece: it must be cut,
  // and still give valid UVs.
  options.chart_angle = 120;
  const Atlas closed = run(doc, options);
  expect_all(closed, doc, options);
  EXPECT_GE(closed.charts.size(), 2u);
  EXPECT_GE(closed.stats.topology_splits, 1u);
}

TEST(Atlas, PlaneGridIsOneChartWithoutStretch) {
  const Document doc = plane_grid(16, 3.0f);
  AtlasOptions options;
  options.resolution = 512;
  const Atlas atlas = run(doc, options);
  expect_all(atlas, doc, options);
  EXPECT_EQ(atlas.charts.size(), 1u);
  const Measured m = measure(atlas, doc);
  EXPECT_NEAR(m.l2, 1, 1e-3);
  EXPECT_NEAR(atlas.stats.stretch_l2, m.l2, 1e-6);
  // One square chart as large as a page allows: the page minus padding.
  EXPECT_GT(atlas.stats.fill, 0.95);
}

TEST(Atlas, SeamDuplicatesAreWelded) {
  // Vertices split along a column (an exporter's UV seam): still one chart.
  const Document doc = plane_grid(8, 1.0f, true);
  const Atlas atlas = run(doc);
  EXPECT_EQ(atlas.charts.size(), 1u);
}

TEST(Atlas, CylinderIsCutAndStretchIsBounded) {
  const Document doc = cylinder(24, 6, 1.0f, 3.0f);
  AtlasOptions options;
  options.resolution = 512;
  const Atlas atlas = run(doc, options);
  expect_all(atlas, doc, options);
  // A tube has no seam: it must be cut (a closed loop cannot lie flat).
  EXPECT_GE(atlas.charts.size(), 2u);
  EXPECT_LE(atlas.charts.size(), 4u) << "a developable tube needs few charts";
  const Measured m = measure(atlas, doc);
  EXPECT_LT(m.l2, 1.02) << "half tubes are developable";
  EXPECT_NEAR(m.density_spread, 1, 1e-3);
}

TEST(Atlas, SphereChartsStayUnderMaxStretch) {
  const Document doc = sphere(32, 16, 1.0f);
  AtlasOptions options;
  options.resolution = 512;
  const Atlas atlas = run(doc, options);
  expect_all(atlas, doc, options);
  const Measured m = measure(atlas, doc);
  EXPECT_LT(m.l2, options.max_stretch);
  EXPECT_GE(atlas.charts.size(), 2u);
  EXPECT_LT(atlas.charts.size(), 40u);
  EXPECT_GE(atlas.stats.topology_splits, 1u) << "a closed sphere is split before parameterizing";
}

TEST(Atlas, TwoPagesAtASmallResolution) {
  // Nine separate unit quads at 20 texels each: at most four fit a 64 page.
  std::vector<Object> objects;
  for (int q = 0; q < 9; ++q) {
    MeshBuilder m;
    const float x = float(q) * 2;
    const uint32_t a = m.vertex(x, 0, 0), b = m.vertex(x + 1, 0, 0), c = m.vertex(x + 1, 1, 0),
                   d = m.vertex(x, 1, 0);
    m.triangle(a, b, c);
    m.triangle(a, c, d);
    objects.push_back(m.object("quad" + std::to_string(q)));
  }
  const Document doc = document_of(objects);
  AtlasOptions options;
  options.resolution = 64;
  options.texel_size = 1.0 / 20;
  const Atlas atlas = run(doc, options);
  expect_all(atlas, doc, options);
  EXPECT_GE(atlas.pages, 2u);
  EXPECT_EQ(atlas.stats.pages, atlas.pages);
  EXPECT_EQ(atlas.charts.size(), 9u);
  EXPECT_EQ(atlas.stats.scaled_down_charts, 0u);
  const Measured m = measure(atlas, doc);
  EXPECT_NEAR(m.density_spread, 1, 1e-3);
  for (const auto& chart : atlas.charts) {
    EXPECT_NEAR(chart.uv_area, 400, 1e-3);
    EXPECT_NEAR(chart.texels_per_unit, 20, 1e-9);
  }
  // The default texel size puts everything on one page.
  AtlasOptions fit = options;
  fit.texel_size = 0;
  const Atlas one = run(doc, fit);
  expect_all(one, doc, fit);
  EXPECT_EQ(one.pages, 1u);
}

TEST(Atlas, ChartLargerThanAPageIsScaledDown) {
  const Document doc = plane_grid(4, 10.0f);
  AtlasOptions options;
  options.resolution = 64;
  options.texel_size = 0.01; // 1000 texels wide
  const Atlas atlas = run(doc, options);
  expect_all(atlas, doc, options);
  EXPECT_EQ(atlas.pages, 1u);
  EXPECT_EQ(atlas.stats.scaled_down_charts, 1u);
  EXPECT_TRUE(atlas.charts[0].scaled_down);
  EXPECT_LT(atlas.charts[0].texels_per_unit, 100);
}

TEST(Atlas, LongChartIsCutWithTheDefaultTexelSize) {
  // A 64 x 1 strip of quads beside four unit squares: kept whole, the strip
  // would set the scale of everything (it alone spans the page).
  std::vector<Object> objects;
  {
    Document strip = plane_grid(1, 1.0f);
    MeshBuilder m;
    for (int i = 0; i <= 64; ++i) {
      m.vertex(float(i), 0, 0);
      m.vertex(float(i), 1, 0);
    }
    for (uint32_t i = 0; i < 64; ++i) {
      m.triangle(2 * i, 2 * i + 2, 2 * i + 3);
      m.triangle(2 * i, 2 * i + 3, 2 * i + 1);
    }
    objects.push_back(m.object("strip"));
    for (int q = 0; q < 4; ++q) {
      Object square = strip.objects[0];
      square.name = "square" + std::to_string(q);
      for (Vec3& p : square.positions)
        p.z = float(q + 1);
      objects.push_back(square);
    }
  }
  const Document doc = document_of(objects);
  AtlasOptions options;
  options.resolution = 256;
  const Atlas atlas = run(doc, options);
  expect_all(atlas, doc, options);
  EXPECT_GE(atlas.stats.long_chart_cuts, 1u);
  EXPECT_GT(atlas.charts.size(), 5u);
  EXPECT_EQ(atlas.pages, 1u);
  EXPECT_NEAR(measure(atlas, doc).density_spread, 1, 1e-3);
  // Uncut, the strip's 64 units would span the page: at most about 4 texels
  // per unit. Cut, more.
  EXPECT_GT(1 / atlas.texel_size, 4.5);
  // An explicit texel size never cuts.
  AtlasOptions fixed = options;
  fixed.texel_size = atlas.texel_size;
  EXPECT_EQ(run(doc, fixed).stats.long_chart_cuts, 0u);
}

TEST(Atlas, TransformScaleCountsInTheDensity) {
  // Two unit squares, one with a TM scaling it by 2: four times the texels.
  Document doc = plane_grid(1, 1.0f);
  doc.objects.push_back(doc.objects[0]);
  doc.objects[1].id = 1;
  doc.objects[1].transform = std::array<float, 15>{1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2, 2, 2};
  AtlasOptions options;
  options.resolution = 256;
  options.texel_size = 1.0 / 32;
  const Atlas atlas = run(doc, options);
  expect_valid_layout(atlas, doc);
  ASSERT_EQ(atlas.charts.size(), 2u);
  EXPECT_NEAR(atlas.charts[0].uv_area, 32 * 32, 1e-3);
  EXPECT_NEAR(atlas.charts[1].uv_area, 4 * 32 * 32, 1e-3);
}

TEST(Atlas, Deterministic) {
  Document doc = sphere(24, 12, 1.0f);
  Document more = cylinder(16, 4, 0.5f, 2.0f);
  doc.objects.push_back(more.objects[0]);
  Document cube = unit_cube();
  doc.objects.push_back(cube.objects[0]);
  AtlasOptions options;
  options.resolution = 256;
  const Atlas a = run(doc, options), b = run(doc, options);
  ASSERT_EQ(a.triangle_uv.size(), b.triangle_uv.size());
  EXPECT_EQ(0, std::memcmp(a.triangle_uv.data(), b.triangle_uv.data(),
                           a.triangle_uv.size() * sizeof(a.triangle_uv[0])));
  EXPECT_EQ(a.triangle_page, b.triangle_page);
  EXPECT_EQ(a.triangle_chart, b.triangle_chart);
  EXPECT_EQ(a.texel_size, b.texel_size);
  expect_all(a, doc, options);
}

TEST(Atlas, NastyGeometryStillGetsValidUvs) {
  MeshBuilder m;
  // A book: four pages sharing one edge (a non-manifold edge).
  const uint32_t s0 = m.vertex(0, 0, 0), s1 = m.vertex(0, 1, 0);
  for (int k = 0; k < 4; ++k) {
    const double a = kPi / 8 * k;
    const uint32_t p = m.vertex(float(std::cos(a)), 0.5f, float(std::sin(a)));
    m.triangle(s0, s1, p);
  }
  // A bowtie: two triangles touching at one vertex, one smoothing group.
  const uint32_t c = m.vertex(5, 0, 0);
  m.triangle(c, m.vertex(6, 0, 0), m.vertex(6, 1, 0));
  m.triangle(c, m.vertex(4, 0, 0), m.vertex(4, -1, 0));
  // A fan turning twice around its centre, rising like a spiral ramp: it
  // cannot be flattened without overlapping itself.
  const uint32_t centre = m.vertex(10, 0, 0);
  std::vector<uint32_t> rim;
  for (int k = 0; k <= 14; ++k) {
    const double a = 2 * kPi * k / 7;
    rim.push_back(m.vertex(float(10 + std::cos(a)), float(std::sin(a)), 0.05f * float(k)));
  }
  for (int k = 0; k < 14; ++k)
    m.triangle(centre, rim[size_t(k)], rim[size_t(k) + 1]);
  // A Moebius strip (not orientable).
  std::vector<uint32_t> band;
  const int n = 24;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPi * k / n, t = a / 2;
    for (int side = -1; side <= 1; side += 2) {
      const double r = 3 + 0.5 * side * std::cos(t);
      band.push_back(
          m.vertex(float(20 + r * std::cos(a)), float(r * std::sin(a)), float(0.5 * side * std::sin(t))));
    }
  }
  for (int k = 0; k < n; ++k) {
    const uint32_t a0 = band[size_t(2 * k)], a1 = band[size_t(2 * k + 1)];
    const bool last = k == n - 1;
    const uint32_t b0 = last ? band[1] : band[size_t(2 * k + 2)],
                   b1 = last ? band[0] : band[size_t(2 * k + 3)];
    m.triangle(a0, b0, b1);
    m.triangle(a0, b1, a1);
  }
  // Back to back faces, degenerate faces (repeated index, collinear, and a
  // lone degenerate object below).
  const uint32_t d0 = m.vertex(30, 0, 0), d1 = m.vertex(31, 0, 0), d2 = m.vertex(30, 1, 0),
                 d3 = m.vertex(32, 0, 0);
  m.triangle(d0, d1, d2);
  m.triangle(d0, d2, d1);
  m.triangle(d0, d0, d1);
  m.triangle(d0, d1, d3);
  MeshBuilder lone;
  const uint32_t l0 = lone.vertex(0, 0, 5), l1 = lone.vertex(1, 0, 5);
  lone.triangle(l0, l1, l1);
  const Document doc = document_of({m.object("nasty"), lone.object("lone")});
  AtlasOptions options;
  options.resolution = 512;
  const Atlas atlas = run(doc, options);
  expect_all(atlas, doc, options);
  EXPECT_EQ(atlas.stats.degenerate_triangles, 3u);
  EXPECT_GE(atlas.stats.stretch_splits + atlas.stats.failed_parameterizations, 1u)
      << "the double fan was split";
  EXPECT_EQ(atlas.object_stats.size(), 2u);
  EXPECT_EQ(atlas.object_stats[1].charts, 1u);
  for (const auto& s : atlas.object_stats)
    EXPECT_EQ(s.overlaps, 0u);
}

TEST(Atlas, OptionsAreChecked) {
  const Document doc = unit_cube();
  Atlas atlas;
  AtlasOptions bad;
  bad.resolution = 8;
  EXPECT_FALSE(make_atlas(doc, bad, &atlas).ok());
  bad = {};
  bad.padding = 1;
  EXPECT_FALSE(make_atlas(doc, bad, &atlas).ok());
  bad = {};
  bad.chart_angle = 0;
  EXPECT_FALSE(make_atlas(doc, bad, &atlas).ok());
  bad = {};
  bad.texel_size = -1;
  EXPECT_FALSE(make_atlas(doc, bad, &atlas).ok());
  bad = {};
  bad.max_stretch = 1;
  EXPECT_FALSE(make_atlas(doc, bad, &atlas).ok());
  // A texel size asking for more pages than anyone bakes: refused, at once.
  // (5000 separate triangles, each scaled down to a whole page.)
  MeshBuilder many;
  for (int t = 0; t < 5000; ++t) {
    const float x = float(t) * 2;
    many.triangle(many.vertex(x, 0, 0), many.vertex(x + 1, 0, 0), many.vertex(x, 1, 0));
  }
  bad = {};
  bad.resolution = 16;
  bad.texel_size = 1e-4;
  const Status s = make_atlas(document_of({many.object()}), bad, &atlas);
  EXPECT_EQ(s.code, Status::Code::InvalidInput);
  EXPECT_NE(s.message.find("pages"), std::string::npos) << s.message;
  // An empty document is fine: no pages.
  EXPECT_TRUE(make_atlas(Document{}, {}, &atlas).ok());
  EXPECT_EQ(atlas.pages, 0u);
}

TEST(Atlas, CancelledByProgress) {
  struct Stop : Progress {
    bool update(double) override { return false; }
  } stop;
  Atlas atlas;
  EXPECT_EQ(make_atlas(sphere(16, 8, 1), {}, &atlas, &stop).code, Status::Code::Cancelled);
  // Later too: during the search of the texel size, fractions only rising.
  struct Late : Progress {
    double last = 0;
    bool rising = true;
    bool update(double f) override {
      rising = rising && f >= last;
      last = f;
      return f < 0.85;
    }
  } late;
  EXPECT_EQ(make_atlas(sphere(16, 8, 1), {}, &atlas, &late).code, Status::Code::Cancelled);
  EXPECT_TRUE(late.rising);
  EXPECT_EQ(atlas.pages, 0u) << "out untouched";
  struct Watch : Progress {
    double last = 0;
    bool rising = true;
    bool update(double f) override {
      rising = rising && f >= last && f <= 1;
      last = f;
      return true;
    }
  } watch;
  EXPECT_TRUE(make_atlas(sphere(16, 8, 1), {}, &atlas, &watch).ok());
  EXPECT_TRUE(watch.rising);
  EXPECT_EQ(watch.last, 1.0);
}

TEST(Atlas, ArapGivesValidLayoutsToo) {
  const Document doc = sphere(24, 12, 1.0f);
  AtlasOptions options;
  options.resolution = 256;
  options.method = filters::baker::ChartMethod::Arap;
  const Atlas atlas = run(doc, options);
  expect_all(atlas, doc, options);
  EXPECT_LT(measure(atlas, doc).l2, options.max_stretch);
}

// ---- check_layer1 ---------------------------------------------------------------------------------

/// Material 0: Tx: N, TS: Y (one TI: stream, addressing layer 1); material
/// 1: Tx: Y, TS: N (the stream addresses layer 0).
Document layer_doc() {
  Document doc;
  Material lm;
  lm.id = 0;
  lm.name = "lit";
  lm.primary.flag = Flag::No;
  lm.secondary.flag = Flag::Yes;
  lm.secondary.texture.file = "lm.png";
  Material plain;
  plain.id = 1;
  plain.name = "plain";
  plain.primary.flag = Flag::Yes;
  plain.primary.texture.file = "wood.png";
  plain.secondary.flag = Flag::No;
  doc.materials = {lm, plain};
  return doc;
}

/// An object with MatID `material`, triangles given by their UVs (the
/// positions are a row of separate triangles), in one group with id `group`.
Object uv_object(const std::string& name, int material, const std::vector<std::array<Vec2, 3>>& uvs,
                 int group = 0) {
  Object o;
  o.name = name;
  o.material_id = material;
  Group g;
  g.id = group;
  for (size_t t = 0; t < uvs.size(); ++t) {
    const uint32_t base = uint32_t(o.positions.size());
    const float x = float(t) * 2;
    o.positions.push_back({x, 0, 0});
    o.positions.push_back({x + 1, 0, 0});
    o.positions.push_back({x, 1, 0});
    g.triangles.push_back({{base, base + 1, base + 2}, 1});
    g.tex[0].push_back({base, base + 1, base + 2});
    for (const Vec2& p : uvs[t])
      o.tex_coords.push_back(p);
  }
  o.groups.push_back(g);
  return o;
}

TEST(CheckLayer1, ValidWhenDisjointOrTouching) {
  Document doc = layer_doc();
  // Two triangles sharing an edge (a quad), one touching them at a corner.
  doc.objects.push_back(uv_object("quad", 0,
                                  {{{{0.1f, 0.1f}, {0.5f, 0.1f}, {0.5f, 0.5f}}},
                                   {{{0.1f, 0.1f}, {0.5f, 0.5f}, {0.1f, 0.5f}}},
                                   {{{0.5f, 0.5f}, {0.9f, 0.5f}, {0.9f, 0.9f}}}}));
  ASSERT_EQ(layer_stream(doc, doc.objects[0], doc.objects[0].groups[0], 1), 0);
  const LayerCheck c = check_layer1(doc, doc.objects[0]);
  EXPECT_TRUE(c.valid) << c.problem;
  EXPECT_EQ(c.problem, "");
}

TEST(CheckLayer1, OverlapIsNamed) {
  Document doc = layer_doc();
  doc.objects.push_back(uv_object("Box01", 0,
                                  {{{{0.0f, 0.0f}, {0.4f, 0.0f}, {0.0f, 0.4f}}},
                                   {{{0.6f, 0.6f}, {0.9f, 0.6f}, {0.6f, 0.9f}}},
                                   {{{0.7f, 0.1f}, {0.9f, 0.1f}, {0.7f, 0.3f}}},
                                   {{{0.1f, 0.1f}, {0.2f, 0.1f}, {0.1f, 0.2f}}}}));
  const LayerCheck c = check_layer1(doc, doc.objects[0]);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.problem.find("\"Box01\""), std::string::npos) << c.problem;
  EXPECT_NE(c.problem.find("triangles 0 and 3 of group 0 overlap"), std::string::npos) << c.problem;
}

TEST(CheckLayer1, OverlapIsExact) {
  Document doc = layer_doc();
  // The second triangle's third corner is one float step on the first's
  // side of their shared edge x + y = 1: a positive (tiny) overlap.
  const float inside = std::nextafter(0.5f, 0.0f);
  doc.objects.push_back(uv_object(
      "a", 0, {{{{0.f, 0.f}, {1.f, 0.f}, {0.f, 1.f}}}, {{{1.f, 0.f}, {0.f, 1.f}, {inside, 0.5f}}}}));
  EXPECT_FALSE(check_layer1(doc, doc.objects[0]).valid);
  // Exactly on the edge: a flat triangle, nothing overlaps.
  doc.objects[0].tex_coords[5] = {0.5f, 0.5f};
  EXPECT_TRUE(check_layer1(doc, doc.objects[0]).valid) << check_layer1(doc, doc.objects[0]).problem;
  // Beyond it: disjoint.
  doc.objects[0].tex_coords[5] = {1.f, 1.f};
  EXPECT_TRUE(check_layer1(doc, doc.objects[0]).valid);
}

TEST(CheckLayer1, OutOfRangeIsNamed) {
  Document doc = layer_doc();
  doc.objects.push_back(uv_object(
      "Tiled", 0,
      {{{{0.0f, 0.0f}, {0.4f, 0.0f}, {0.0f, 0.4f}}}, {{{0.5f, 0.5f}, {1.5f, 0.5f}, {0.5f, 0.9f}}}}));
  const LayerCheck c = check_layer1(doc, doc.objects[0]);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.problem.find("\"Tiled\""), std::string::npos) << c.problem;
  EXPECT_NE(c.problem.find("triangle 1 of group 0"), std::string::npos) << c.problem;
  EXPECT_NE(c.problem.find("outside [0, 1]"), std::string::npos) << c.problem;
  doc.objects[0].tex_coords[4] = {std::nanf(""), 0.5f};
  EXPECT_FALSE(check_layer1(doc, doc.objects[0]).valid);
}

TEST(CheckLayer1, MissingIsNamed) {
  Document doc = layer_doc();
  // Material 1: the one stream addresses layer 0.
  doc.objects.push_back(uv_object("Plain", 1, {{{{0.0f, 0.0f}, {0.4f, 0.0f}, {0.0f, 0.4f}}}}));
  LayerCheck c = check_layer1(doc, doc.objects[0]);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.problem.find("\"Plain\""), std::string::npos) << c.problem;
  EXPECT_NE(c.problem.find("no layer-1 UVs"), std::string::npos) << c.problem;
  // No TI: at all.
  doc.objects[0].material_id = 0;
  doc.objects[0].groups[0].tex[0].clear();
  c = check_layer1(doc, doc.objects[0]);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.problem.find("no layer-1 UVs"), std::string::npos) << c.problem;
}

TEST(CheckLayer1, OnlyTrianglesOfOneImageAreCompared) {
  Document doc = layer_doc();
  // Material 2: a multi-material with two lit sub-materials; groups 0 and 1
  // overlap in UV but use different images.
  Material multi;
  multi.id = 2;
  multi.class_name = "Multi";
  multi.sub_materials = std::vector<Material>{doc.materials[0], doc.materials[0]};
  (*multi.sub_materials)[1].id = 1;
  doc.materials.push_back(multi);
  Object o = uv_object("Multi", 2, {{{{0.1f, 0.1f}, {0.9f, 0.1f}, {0.1f, 0.9f}}}}, 0);
  Object other = uv_object("x", 2, {{{{0.1f, 0.1f}, {0.9f, 0.1f}, {0.1f, 0.9f}}}}, 1);
  o.groups.push_back(other.groups[0]);
  for (auto& t : o.groups[1].tex[0])
    for (auto& i : t)
      i += uint32_t(o.tex_coords.size());
  for (auto& t : o.groups[1].triangles)
    for (auto& i : t.v)
      i += uint32_t(o.positions.size());
  o.positions.insert(o.positions.end(), other.positions.begin(), other.positions.end());
  o.tex_coords.insert(o.tex_coords.end(), other.tex_coords.begin(), other.tex_coords.end());
  doc.objects.push_back(o);
  EXPECT_TRUE(check_layer1(doc, doc.objects[0]).valid) << check_layer1(doc, doc.objects[0]).problem;
  // Same sub-material (group id 2 wraps to 0): one image, an overlap.
  doc.objects[0].groups[1].id = 2;
  const LayerCheck c = check_layer1(doc, doc.objects[0]);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.problem.find("triangle 0 of group 0 and triangle 0 of group 1"), std::string::npos)
      << c.problem;
}

TEST(CheckLayer1, ObjectsSharingAMaterialShareItsImage) {
  Document doc = layer_doc();
  doc.objects.push_back(uv_object("A", 0, {{{{0.1f, 0.1f}, {0.9f, 0.1f}, {0.1f, 0.9f}}}}));
  doc.objects.push_back(uv_object("B", 0, {{{{0.2f, 0.2f}, {0.8f, 0.2f}, {0.2f, 0.8f}}}}));
  EXPECT_TRUE(check_layer1(doc, doc.objects[0]).valid);
  EXPECT_TRUE(check_layer1(doc, doc.objects[1]).valid);
  const LayerCheck both = check_layer1(doc, std::vector<uint32_t>{0, 1});
  EXPECT_FALSE(both.valid);
  EXPECT_NE(both.problem.find("\"A\""), std::string::npos) << both.problem;
  EXPECT_NE(both.problem.find("\"B\""), std::string::npos) << both.problem;
}

TEST(CheckLayer1, GeneratedLayersPassIt) {
  // What make_atlas makes, written as layer 1 of a lit material, is valid.
  Document doc = sphere(16, 8, 1.0f);
  doc.materials = layer_doc().materials;
  doc.objects[0].material_id = 0;
  const Atlas atlas = run(doc);
  ASSERT_EQ(atlas.pages, 1u);
  Object& o = doc.objects[0];
  o.tex_coords.clear();
  o.groups[0].tex[0].clear();
  for (size_t t = 0; t < atlas.triangles.size(); ++t) {
    const uint32_t base = uint32_t(o.tex_coords.size());
    for (const Vec2& p : atlas.triangle_uv[t])
      o.tex_coords.push_back(p);
    o.groups[0].tex[0].push_back({base, base + 1, base + 2});
  }
  const LayerCheck c = check_layer1(doc, o);
  EXPECT_TRUE(c.valid) << c.problem;
}

// ---- real files -----------------------------------------------------------------------------------

TEST(AtlasRealFiles, EveryFileGetsAValidLayer) {
  AAM_REQUIRE_REAL_FILES();
  for (const std::string& path : testing::real_files()) {
    SCOPED_TRACE(path);
    ReadResult r = read_file(path);
    ASSERT_TRUE(r.ok()) << path;
    const Document& doc = *r.document;
    AtlasOptions options; // 1024, default texel size
    Atlas atlas;
    ASSERT_TRUE(make_atlas(doc, options, &atlas).ok());
    expect_all(atlas, doc, options);
    const Measured m = measure(atlas, doc);
    EXPECT_LT(m.density_spread, 1.01);
    EXPECT_NEAR(atlas.stats.stretch_l2, m.l2, 1e-3 * m.l2);
    EXPECT_EQ(atlas.pages, 1u) << "the default texel size fits one page";
    const std::string name = path.substr(path.find_last_of('/') + 1);
    std::printf(
        "%-24s %6zu tris %5zu charts %zu page(s) fill %5.1f %% density spread %.4f stretch L2 %.4f "
        "Linf %.2f splits (topology/stretch) %zu/%zu failed %zu degenerate %zu cuts %zu slivers %zu\n",
        name.c_str(), doc.triangle_count(), atlas.stats.charts, atlas.pages, 100 * atlas.stats.fill,
        atlas.stats.density_spread, atlas.stats.stretch_l2, atlas.stats.stretch_linf,
        atlas.stats.topology_splits, atlas.stats.stretch_splits, atlas.stats.failed_parameterizations,
        atlas.stats.degenerate_triangles, atlas.stats.long_chart_cuts, atlas.stats.slivers_collapsed);
    // The target is 50 % on the larger files; reached on all but
    // shapes_direction (45 %: letter-shaped and round charts fill 35..48 % of
    // their bounding boxes, which is what the rectangle packer packs). This
    // floor catches regressions.
    if (doc.triangle_count() >= 700) {
      EXPECT_GE(atlas.stats.fill, 0.44) << "fill on a larger file";
    }
  }
}

} // namespace
} // namespace aam
