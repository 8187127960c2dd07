// bake: the lighting map. Every expected value is computed here from the
// scene (irradiance formulas, view factors, the geometry of a shadow), and
// every measurement goes through what a user gets: the PNG page the filter
// returns, decoded, looked up bilinearly at the layer-1 UVs written into the
// document (v up: row 0 of the image is v = 1).
#include "bake.h"
#include "bake/lights.h"

#include <aam/aamio.h>
#include <aam/image/image.h>
#include <aam/queries.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>

namespace aam {
namespace {

using filters::bake;
using filters::BakeOptions;
using filters::BakeReport;
using filters::BakeUv;

constexpr double kPi = 3.14159265358979323846;

// ---- scenes ---------------------------------------------------------------------------------------

struct Mesh {
  std::vector<Vec3> p;
  std::vector<Triangle> t;
  uint32_t vertex(double x, double y, double z) {
    p.push_back({float(x), float(y), float(z)});
    return uint32_t(p.size() - 1);
  }
  void quad(uint32_t a, uint32_t b, uint32_t c, uint32_t d, uint32_t mask) {
    t.push_back({{a, b, c}, mask});
    t.push_back({{a, c, d}, mask});
  }
};

/// A plane z = `z` over [x0, x1] x [y0, y1], n x n quads, facing +z.
Mesh plane(double x0, double y0, double x1, double y1, double z, int n) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertex(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * j / n, z);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i;
      m.quad(a, a + 1, a + n + 2, a + n + 1, 1);
    }
  return m;
}

/// A box, each face flat (mask 0) and facing out (or in, `inward`).
Mesh box(Vec3 lo, Vec3 hi, bool inward) {
  Mesh m;
  for (int k = 0; k < 8; ++k)
    m.vertex(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
  // Faces counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    if (inward)
      m.quad(f[3], f[2], f[1], f[0], 0);
    else
      m.quad(f[0], f[1], f[2], f[3], 0);
  return m;
}

/// An open cylinder around the z axis, smooth (one smoothing group), facing out.
Mesh cylinder(double radius, double height, int segments, int rings) {
  Mesh m;
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * kPi * i / segments;
      m.vertex(radius * std::cos(a), radius * std::sin(a), height * j / rings);
    }
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const uint32_t a = j * segments + i, b = j * segments + (i + 1) % segments;
      m.quad(a, b, b + segments, a + segments, 1);
    }
  return m;
}

Mesh moved(Mesh m, double dx, double dy, double dz) {
  for (Vec3& p : m.p)
    p = {float(p.x + dx), float(p.y + dy), float(p.z + dz)};
  return m;
}

Object object_of(const Mesh& m, const std::string& name, int id) {
  Object o;
  o.id = id;
  o.name = name;
  o.positions = m.p;
  Group g;
  g.id = -1;
  g.triangles = m.t;
  o.groups.push_back(g);
  return o;
}

Document scene(const std::vector<Mesh>& meshes) {
  Document d;
  d.header = Header::Mesh;
  for (size_t i = 0; i < meshes.size(); ++i)
    d.objects.push_back(object_of(meshes[i], "object" + std::to_string(i), int(i)));
  return d;
}

// ---- reading what the bake made -----------------------------------------------------------------

struct Baked {
  Document doc;
  BakeReport report;
  std::map<std::string, image::Image> pages; ///< decoded PNGs, linear
};

Baked run(Document doc, const BakeOptions& options) {
  Baked b;
  Status s = bake(doc, options, &b.report);
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(check_document(doc), "");
  b.doc = std::move(doc);
  for (const FilterFile& f : b.report.files)
    if (f.name.size() > 4 && f.name.substr(f.name.size() - 4) == ".png") {
      image::Image img;
      Status d = image::decode(f.bytes, f.name, &img);
      EXPECT_TRUE(d.ok()) << d.message;
      b.pages[f.name] = img;
    }
  return b;
}

/// Bilinear lookup of channel 0 at (u, v), v up, texel centres at halves.
double lookup(const image::Image& img, double u, double v, int channel = 0) {
  const double x = u * img.width - 0.5, y = (1 - v) * img.height - 0.5;
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int xi, int yi) {
    xi = std::clamp(xi, 0, img.width - 1);
    yi = std::clamp(yi, 0, img.height - 1);
    return double(img.at(xi, yi)[std::min(channel, img.channels - 1)]);
  };
  return (1 - fx) * (1 - fy) * at(x0, y0) + fx * (1 - fy) * at(x0 + 1, y0) + (1 - fx) * fy * at(x0, y0 + 1) +
         fx * fy * at(x0 + 1, y0 + 1);
}

/// Where a surface point is in the lightmap: its page and layer-1 UV.
struct MapPoint {
  const image::Image* page = nullptr;
  double u = 0, v = 0;
};

/// The map point of world point `p` on object `object` (the first triangle
/// containing it, within `tolerance` of its plane).
std::optional<MapPoint> map_point(const Baked& b, size_t object, Vec3 p, double tolerance = 1e-4) {
  const Object& o = b.doc.objects[object];
  for (const Group& g : o.groups) {
    const int stream = layer_stream(b.doc, o, g, 1);
    if (stream < 0) continue;
    const Material* m = group_material(b.doc, o, g);
    if (!m || m->secondary.flag != Flag::Yes || !m->secondary.texture.file) continue;
    const auto page = b.pages.find(*m->secondary.texture.file);
    if (page == b.pages.end()) continue;
    for (size_t i = 0; i < g.triangles.size(); ++i) {
      const auto& v = g.triangles[i].v;
      const Vec3 a = o.positions[v[0]], c1 = o.positions[v[1]], c2 = o.positions[v[2]];
      const double e1[3] = {c1.x - a.x, c1.y - a.y, c1.z - a.z}, e2[3] = {c2.x - a.x, c2.y - a.y, c2.z - a.z};
      const double q[3] = {p.x - a.x, p.y - a.y, p.z - a.z};
      const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                           e1[0] * e2[1] - e1[1] * e2[0]};
      const double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
      if (nn <= 0) continue;
      if (std::fabs(q[0] * n[0] + q[1] * n[1] + q[2] * n[2]) / std::sqrt(nn) > tolerance) continue;
      // Barycentrics by the areas of the sub-triangles.
      auto cross_dot = [&](const double* x, const double* y) {
        return (x[1] * y[2] - x[2] * y[1]) * n[0] + (x[2] * y[0] - x[0] * y[2]) * n[1] +
               (x[0] * y[1] - x[1] * y[0]) * n[2];
      };
      const double b1 = cross_dot(q, e2) / nn, b2 = cross_dot(e1, q) / nn;
      if (b1 < -1e-6 || b2 < -1e-6 || b1 + b2 > 1 + 1e-6) continue;
      const TexTriangle& ti = g.tex[size_t(stream)][i];
      const Vec2 t0 = o.tex_coords[ti[0]], t1 = o.tex_coords[ti[1]], t2 = o.tex_coords[ti[2]];
      const double b0 = 1 - b1 - b2;
      return MapPoint{&page->second, b0 * t0.x + b1 * t1.x + b2 * t2.x, b0 * t0.y + b1 * t1.y + b2 * t2.y};
    }
  }
  return std::nullopt;
}

double value_at(const Baked& b, size_t object, Vec3 p) {
  const std::optional<MapPoint> m = map_point(b, object, p);
  EXPECT_TRUE(m.has_value()) << "no triangle of object " << object << " holds (" << p.x << ", " << p.y << ", "
                             << p.z << ")";
  return m ? lookup(*m->page, m->u, m->v) : -1;
}

BakeOptions options_with(double texel_size, int resolution = 512) {
  BakeOptions o;
  o.uv = BakeUv::Generate;
  o.resolution = resolution;
  o.texel_size = texel_size;
  o.output_name = "t";
  return o;
}

// ---- what a texel holds ---------------------------------------------------------------------------

TEST(Bake, PlaneUnderASun60DegreesFromItsNormalHoldsHalfItsIrradiance) {
  // n = +z, l at 60 degrees from it: n.l = cos 60 = 1/2.
  const double e = 1.2;
  BakeOptions o = options_with(0.1);
  o.sun = "0," + std::to_string(std::sin(kPi / 3)) + "," + std::to_string(std::cos(kPi / 3)) + ":" +
          std::to_string(e);
  o.ao = 0;
  const Baked b = run(scene({plane(-2, -2, 2, 2, 0, 4)}), o);
  for (double x = -1.8; x <= 1.8; x += 0.3)
    for (double y = -1.8; y <= 1.8; y += 0.3)
      EXPECT_NEAR(value_at(b, 0, {float(x), float(y), 0}), 0.5 * e, 0.02 * 0.5 * e) << x << ", " << y;
}

TEST(Bake, PointLightFallsOffAsTheInverseSquareTimesTheCosine) {
  // At height h over the plane: E(r) = I cos(theta) / d^2 = I h / (h^2 + r^2)^(3/2).
  const double intensity = 2.0, h = 1.0;
  BakeOptions o = options_with(0.02, 1024);
  o.point = "0,0," + std::to_string(h) + ":" + std::to_string(intensity);
  o.ao = 0;
  o.exposure = 0.5; // keeps I / h^2 = 2 below 1 in the 8-bit page
  const Baked b = run(scene({plane(-3, -3, 3, 3, 0, 12)}), o);
  for (double r : {0.0, 0.5, 1.0, 1.5, 2.0, 2.5}) {
    const double expected = intensity * h / std::pow(h * h + r * r, 1.5);
    EXPECT_NEAR(value_at(b, 0, {float(r), 0.0f, 0}) / o.exposure, expected, 0.03 * expected) << "r = " << r;
  }
}

TEST(Bake, TheSkyOverAnOpenPlaneIsUnoccluded) {
  BakeOptions o = options_with(0.1);
  o.sky = "0.8,0.8,0.8";
  const Baked b = run(scene({plane(-2, -2, 2, 2, 0, 4)}), o);
  const image::Image& page = b.pages.begin()->second;
  // Every texel, the padding too (dilation), holds sky x 1.
  for (int y = 0; y < page.height; ++y)
    for (int x = 0; x < page.width; ++x) {
      ASSERT_NEAR(page.at(x, y)[0], 0.8, 0.004) << x << ", " << y;
    }
  EXPECT_NEAR(value_at(b, 0, {0, 0, 0}), 0.8, 0.004);
}

/// The cosine-weighted fraction of the hemisphere over floor point (x, 0, 0)
/// that a wall x' = 0 (y in [-l, l], z in [0, height]) leaves open,
/// integrated here over the unit disk (Malley: a direction is a point of the
/// disk lifted to the hemisphere).
double open_fraction_beside_wall(double x, double height, double l) {
  const int n = 1000;
  double open = 0, all = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = -1 + (i + 0.5) * 2 / n, c = -1 + (j + 0.5) * 2 / n;
      const double r2 = a * a + c * c;
      if (r2 >= 1) continue;
      all += 1;
      const double dz = std::sqrt(1 - r2);
      // Direction (a, c, dz) from (x, 0, 0): reaches x' = 0 when a < 0 at t = x / -a.
      bool blocked = false;
      if (a < 0) {
        const double t = x / -a;
        blocked = t * dz <= height && std::fabs(t * c) <= l;
      }
      open += blocked ? 0 : 1;
    }
  return open / all;
}

TEST(Bake, SkyOcclusionInTheCornerOfTwoPlanesMatchesTheViewFactor) {
  // A floor x in [0, 4] and a wall x = 0 of height 1, both 20 long: at x
  // from the corner, in the middle of its length, the wall hides the part
  // of the cosine-weighted hemisphere computed above (about (1 - x /
  // sqrt(x^2 + 1)) / 2 of it, as for an infinitely long wall).
  Mesh floor = plane(0, -10, 4, 10, 0, 8);
  Mesh wall;
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 1; ++i)
      wall.vertex(0, -10 + 20.0 * j / 8, i);
  for (int j = 0; j < 8; ++j) {
    const uint32_t a = 2 * j;
    wall.quad(a, a + 2, a + 3, a + 1, 1); // facing +x
  }
  BakeOptions o = options_with(0.05, 1024);
  o.sky = "1,1,1";
  o.ao = 256;
  const Baked b = run(scene({floor, wall}), o);
  for (double x : {0.25, 0.5, 1.0, 2.0}) {
    double sum = 0;
    int count = 0;
    for (double y = -1; y <= 1; y += 0.1, ++count)
      sum += value_at(b, 0, {float(x), float(y), 0});
    const double expected = open_fraction_beside_wall(x, 1.0, 10.0);
    EXPECT_NEAR(sum / count, expected, 0.03 * expected) << "x = " << x;
  }
}

// ---- shadows and leaks ----------------------------------------------------------------------------

TEST(Bake, ABoxOverAPlaneShadowsItsFootprintUnderAVerticalSun) {
  // The box floats a little (0.3) over the plane: its footprint gets no sun
  // and holds what a bake with the sky alone gives; outside, sun + sky.
  // The edge: where the sun's part crosses half of E, within 2 texels of
  // x = 1 (the box's side).
  const double texel = 0.05, e = 0.5;
  const std::vector<Mesh> meshes = {plane(-4, -4, 4, 4, 0, 8), box({-1, -1, 0.3f}, {1, 1, 1.3f}, false)};
  BakeOptions o = options_with(texel, 512);
  o.sky = "0.3,0.3,0.3";
  const Baked sky = run(scene(meshes), o);
  o.sun = "0,0,1:" + std::to_string(e);
  const Baked lit = run(scene(meshes), o);
  auto sun_part = [&](double x, double y) {
    return value_at(lit, 0, {float(x), float(y), 0}) - value_at(sky, 0, {float(x), float(y), 0});
  };
  for (double x = -0.8; x <= 0.8; x += 0.2)
    for (double y = -0.8; y <= 0.8; y += 0.2)
      EXPECT_NEAR(sun_part(x, y), 0.0, 0.01) << "footprint " << x << ", " << y;
  for (double x : {-3.5, -2.0, 1.5, 3.0})
    for (double y : {-3.0, 0.0, 2.5})
      EXPECT_NEAR(sun_part(x, y), e, 0.02 * e) << "outside " << x << ", " << y;
  // The edge along y = 0.
  double edge = -1;
  for (double x = 0.5; x <= 1.5; x += texel / 10)
    if (sun_part(x, 0) >= e / 2) {
      edge = x;
      break;
    }
  EXPECT_NEAR(edge, 1.0, 2 * texel);
}

TEST(Bake, NoSunLeaksIntoAClosedBoxEvenAtOneTexelAFace) {
  // A closed room (faces inward) with the sun and a point light outside:
  // every texel of its lighting map is 0.
  for (double texel : {0.1, 1.0}) {
    BakeOptions o = options_with(texel, texel < 0.5 ? 256 : 16);
    o.sun = "0.3,0.2,0.9:1";
    o.point = "3,2,2:5";
    o.ao = 16;
    const Baked b = run(scene({box({0, 0, 0}, {1, 1, 1}, true)}), o);
    ASSERT_EQ(b.pages.size(), 1u);
    const image::Image& page = b.pages.begin()->second;
    float max = 0;
    for (float v : page.pixels)
      max = std::max(max, v);
    EXPECT_EQ(max, 0.0f) << "texel size " << texel;
  }
}

// ---- seams, padding, determinism -------------------------------------------------------------------

/// The largest difference, in 8-bit sRGB steps, across every edge of the
/// output whose two triangles have different layer-1 UVs there, sampled at
/// 9 points along each. Found here from the document.
double largest_seam_step(const Baked& b, size_t object) {
  const Object& o = b.doc.objects[object];
  const Group& g = o.groups[0];
  const int stream = layer_stream(b.doc, o, g, 1);
  const image::Image& page = *map_point(b, object, o.positions[g.triangles[0].v[0]])->page;
  std::map<std::pair<uint32_t, uint32_t>, std::vector<std::pair<size_t, int>>> edges;
  for (size_t i = 0; i < g.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = g.triangles[i].v[k], c = g.triangles[i].v[(k + 1) % 3];
      edges[{std::min(a, c), std::max(a, c)}].push_back({i, k});
    }
  auto srgb = [](double linear) {
    linear = std::clamp(linear, 0.0, 1.0);
    return 255 * (linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055);
  };
  double worst = 0;
  size_t seams = 0;
  for (const auto& [key, sides] : edges) {
    if (sides.size() != 2) continue;
    // The UVs of the edge's lower and higher vertex on each side.
    std::array<std::array<Vec2, 2>, 2> uv;
    for (int s = 0; s < 2; ++s) {
      const auto [tri, k] = sides[s];
      const auto& v = g.triangles[tri].v;
      const auto& ti = g.tex[size_t(stream)][tri];
      const int lo = v[k] == key.first ? k : (k + 1) % 3, hi = lo == k ? (k + 1) % 3 : k;
      uv[s] = {o.tex_coords[ti[lo]], o.tex_coords[ti[hi]]};
    }
    const bool same = uv[0][0].x == uv[1][0].x && uv[0][0].y == uv[1][0].y && uv[0][1].x == uv[1][1].x &&
                      uv[0][1].y == uv[1][1].y;
    if (same) continue;
    ++seams;
    for (int s = 1; s < 10; ++s) {
      const double t = s / 10.0;
      double val[2];
      for (int side = 0; side < 2; ++side)
        val[side] = srgb(lookup(page, uv[side][0].x + t * (uv[side][1].x - uv[side][0].x),
                                uv[side][0].y + t * (uv[side][1].y - uv[side][0].y)));
      worst = std::max(worst, std::fabs(val[0] - val[1]));
    }
  }
  EXPECT_GT(seams, 0u) << "the cylinder was laid out without a seam: the test tests nothing";
  return worst;
}

TEST(Bake, BothSidesOfACylindersSeamAgree) {
  BakeOptions o = options_with(0.02, 512);
  o.sun = "1,0.3,0.4:0.6";
  o.sky = "0.3,0.3,0.35";
  const Baked b = run(scene({cylinder(1, 2, 48, 8)}), o);
  EXPECT_LE(largest_seam_step(b, 0), 2.0);
}

TEST(Bake, EveryTexelNearAChartHasAValue) {
  // The sky lights every surface here (A > 0: the box floats), so a texel
  // left at 0 is one that nothing filled. Texels within the padding (2) of any texel a
  // triangle touches (found here by sampling the UV triangles densely) must
  // have a value.
  BakeOptions o = options_with(0.05, 512);
  o.sky = "1,1,1";
  const Baked b = run(scene({plane(-3, -3, 3, 3, 0, 6), box({-1, -1, 0.2f}, {1, 1, 1}, false),
                             moved(cylinder(0.5, 1, 24, 2), 2, 2, 0)}),
                      o);
  ASSERT_EQ(b.pages.size(), 1u);
  const image::Image& page = b.pages.begin()->second;
  std::vector<uint8_t> near(size_t(page.width) * page.height, 0);
  for (const Object& obj : b.doc.objects)
    for (const Group& g : obj.groups) {
      const int stream = layer_stream(b.doc, obj, g, 1);
      for (const TexTriangle& ti : g.tex[size_t(stream)])
        for (int s = 0; s <= 40; ++s)
          for (int r = 0; r <= 40 - s; ++r) {
            const double b1 = s / 40.0, b2 = r / 40.0, b0 = 1 - b1 - b2;
            const Vec2 p0 = obj.tex_coords[ti[0]], p1 = obj.tex_coords[ti[1]], p2 = obj.tex_coords[ti[2]];
            const int x = int((b0 * p0.x + b1 * p1.x + b2 * p2.x) * page.width);
            const int y = int((1 - (b0 * p0.y + b1 * p1.y + b2 * p2.y)) * page.height);
            for (int dy = -2; dy <= 2; ++dy)
              for (int dx = -2; dx <= 2; ++dx) {
                const int nx = x + dx, ny = y + dy;
                if (nx >= 0 && ny >= 0 && nx < page.width && ny < page.height)
                  near[size_t(ny) * page.width + nx] = 1;
              }
          }
    }
  size_t empty = 0;
  for (int y = 0; y < page.height; ++y)
    for (int x = 0; x < page.width; ++x)
      if (near[size_t(y) * page.width + x] && page.at(x, y)[0] <= 0) ++empty;
  EXPECT_EQ(empty, 0u);
}

TEST(Bake, TheSameBytesWithOneAndTwoThreads) {
  const Document doc = scene({plane(-3, -3, 3, 3, 0, 6), box({-1, -1, 0}, {1, 1, 1}, false)});
  BakeOptions o = options_with(0.05, 256);
  o.sun = "0.3,-0.4,0.8:1:1,0.9,0.8:2";
  o.point = "2,2,2:3:0.2";
  o.sky = "0.3,0.35,0.4";
  o.bounces = 1;
  auto bake_with = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    Document d = doc;
    BakeReport r;
    const Status s = bake(d, o, &r);
    EXPECT_TRUE(s.ok()) << s.message;
    return std::make_pair(write_string(d), r.files);
  };
  const auto one = bake_with(1), two = bake_with(2);
  EXPECT_EQ(one.first, two.first);
  ASSERT_EQ(one.second.size(), two.second.size());
  for (size_t i = 0; i < one.second.size(); ++i) {
    EXPECT_EQ(one.second[i].name, two.second[i].name);
    EXPECT_TRUE(one.second[i].bytes == two.second[i].bytes) << one.second[i].name << " differs";
  }
}

// ---- what the document gets --------------------------------------------------------------------------

TEST(Bake, TheDocumentChangesOnlyWhereTheLightingMapGoes) {
  Document doc = scene({plane(-2, -2, 2, 2, 0, 2), box({-0.5f, -0.5f, 0.1f}, {0.5f, 0.5f, 1}, false)});
  Material used;
  used.id = 0;
  used.name = "ground";
  used.diffuse = Color{0.5f, 0.6f, 0.7f};
  used.primary.flag = Flag::No;
  used.extras.push_back({1, "Custom: kept"});
  Material unused = used;
  unused.id = 7;
  unused.name = "unused";
  doc.materials = {used, unused};
  doc.objects[0].material_id = 0;
  doc.objects[0].groups[0].id = 0;
  doc.objects[0].extras.push_back({0, "Note: an unknown line"});
  doc.extras.push_back({7, "TRAILER"});
  const Document before = doc;
  BakeOptions o = options_with(0.1, 256);
  o.sun = "0,0,1:1";
  const Baked b = run(doc, o);
  const Document& after = b.doc;

  // The unused material, the document's and objects' unknown lines, every
  // position and triangle: as they were.
  ASSERT_GE(after.materials.size(), 2u);
  auto alone = [](const Material& m) {
    Document d;
    d.materials = {m};
    return write_string(d);
  };
  EXPECT_EQ(alone(after.materials[1]), alone(before.materials[1]));
  EXPECT_EQ(after.extras.size(), before.extras.size());
  EXPECT_EQ(after.extras[0].text, "TRAILER");
  ASSERT_EQ(after.objects.size(), before.objects.size());
  for (size_t i = 0; i < before.objects.size(); ++i) {
    const Object& a = after.objects[i];
    const Object& z = before.objects[i];
    EXPECT_EQ(a.name, z.name);
    ASSERT_EQ(a.positions.size(), z.positions.size());
    for (size_t v = 0; v < a.positions.size(); ++v)
      EXPECT_TRUE(a.positions[v].x == z.positions[v].x && a.positions[v].y == z.positions[v].y &&
                  a.positions[v].z == z.positions[v].z);
    ASSERT_EQ(a.groups.size(), z.groups.size());
    for (size_t g = 0; g < a.groups.size(); ++g)
      for (size_t t = 0; t < z.groups[g].triangles.size(); ++t) {
        EXPECT_EQ(a.groups[g].triangles[t].v, z.groups[g].triangles[t].v);
        EXPECT_EQ(a.groups[g].triangles[t].smoothing, z.groups[g].triangles[t].smoothing);
      }
  }
  EXPECT_EQ(after.objects[0].extras.size(), 1u);
  // The used material: only its TS block is new, and it names the page.
  Material ground = after.materials[0];
  EXPECT_EQ(ground.secondary.flag, Flag::Yes);
  EXPECT_EQ(ground.secondary.texture.file.value_or(""), "t_lm0.png");
  EXPECT_EQ(ground.secondary.texture.channel.value_or(0), 5);
  ground.secondary = before.materials[0].secondary;
  EXPECT_EQ(alone(ground), alone(before.materials[0]));
  // The box had no material: it got a white one on the same page.
  const Material* white = find_material(after, after.objects[1].material_id);
  ASSERT_NE(white, nullptr);
  EXPECT_EQ(white->secondary.texture.file.value_or(""), "t_lm0.png");
  EXPECT_EQ(b.report.materials_added, 1u);
}

// ---- lights -------------------------------------------------------------------------------------

TEST(BakeLights, SunsAndPointsParseAsTheFlagsDescribe) {
  std::vector<filters::baker::Sun> suns;
  EXPECT_EQ(filters::baker::parse_suns("0,0,2:3;1,0,0:1:0.5,0.5,1:10", &suns), "");
  ASSERT_EQ(suns.size(), 2u);
  EXPECT_DOUBLE_EQ(suns[0].dir[2], 1.0); // normalized
  EXPECT_DOUBLE_EQ(suns[0].irradiance.g, 3.0);
  EXPECT_DOUBLE_EQ(suns[1].irradiance.b, 1.0);
  EXPECT_NEAR(suns[1].angle_radians, 10 * kPi / 180, 1e-12);
  EXPECT_NE(filters::baker::parse_suns("0,0,0:1", &suns), "");
  EXPECT_NE(filters::baker::parse_suns("0,0,1:-1", &suns), "");
  EXPECT_NE(filters::baker::parse_suns("0,0,1", &suns), "");
  std::vector<filters::baker::PointLight> points;
  EXPECT_EQ(filters::baker::parse_points("1,2,3:4:0.1", &points), "");
  ASSERT_EQ(points.size(), 1u);
  EXPECT_DOUBLE_EQ(points[0].radius, 0.1);
  EXPECT_DOUBLE_EQ(points[0].intensity.r, 4.0);
}

TEST(BakeLights, ALightsFileAddsItsLightsAndNamesABadKey) {
  const std::string path = ::testing::TempDir() + "/lights.json";
  std::ofstream(path) << R"({"schema": "aamopt-lights/1", "suns": [{"direction": [0, 0, 1], "irradiance": 2}],
                            "points": [{"position": [1, 1, 1], "intensity": 3, "color": [1, 0, 0]}],
                            "sky": [0.1, 0.2, 0.3]})";
  filters::baker::Lights lights;
  ASSERT_TRUE(filters::baker::read_lights_file(path, &lights).ok());
  EXPECT_EQ(lights.suns.size(), 1u);
  EXPECT_EQ(lights.points.size(), 1u);
  EXPECT_DOUBLE_EQ(lights.points[0].intensity.g, 0.0);
  EXPECT_DOUBLE_EQ(lights.sky.b, 0.3);
  std::ofstream(path)
      << R"({"schema": "aamopt-lights/1", "suns": [{"direction": [0, 0, 1], "irradianse": 2}]})";
  const Status bad = filters::baker::read_lights_file(path, &lights);
  EXPECT_EQ(bad.code, Status::Code::InvalidInput);
  EXPECT_NE(bad.message.find("irradianse"), std::string::npos) << bad.message;
}

} // namespace
} // namespace aam
