// Conservative rasterization and texel sub-samples (see texels.h).
//
// The overlap test is the separating-axis test of a texel square against a
// triangle (axes: x, y, and the triangle's three edge normals). A triangle
// thinner than a texel still touches every texel it passes through, so it
// gets texels: plain centre sampling would leave it black.
#include "texels.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace aam::filters::baker {

size_t PageCover::covered_count() const {
  size_t n = 0;
  for (size_t i = 0; i + 1 < first.size(); ++i)
    n += first[i + 1] > first[i];
  return n;
}

namespace {

struct P2 {
  double x, y;
};

std::array<P2, 3> pixel_corners(const Layout& layout, uint32_t triangle, const Page& page) {
  std::array<P2, 3> c;
  for (int k = 0; k < 3; ++k) {
    c[k].x = pixel_x(layout.uv[6 * triangle + 2 * k], page.width);
    c[k].y = pixel_y(layout.uv[6 * triangle + 2 * k + 1], page.height);
  }
  return c;
}

/// Whether texel square [x, x+1] x [y, y+1] and the triangle share a point
/// (a hair of slack, so rounding never loses a touching texel).
bool touches(const std::array<P2, 3>& c, double x, double y) {
  constexpr double kSlack = 1e-6;
  for (int e = 0; e < 3; ++e) {
    const P2& a = c[e];
    const P2& b = c[(e + 1) % 3];
    const double nx = -(b.y - a.y), ny = b.x - a.x;
    if (nx == 0 && ny == 0) continue;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const P2& p : c) {
      const double d = nx * p.x + ny * p.y;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double centre = nx * (x + 0.5) + ny * (y + 0.5);
    const double half = 0.5 * (std::fabs(nx) + std::fabs(ny)) + kSlack * (std::fabs(nx) + std::fabs(ny));
    if (hi < centre - half || lo > centre + half) return false;
  }
  return true;
}

template <class Visit> void for_each_touched(const std::array<P2, 3>& c, const Page& page, Visit visit) {
  double lo_x = HUGE_VAL, hi_x = -HUGE_VAL, lo_y = HUGE_VAL, hi_y = -HUGE_VAL;
  for (const P2& p : c) {
    lo_x = std::min(lo_x, p.x);
    hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_y = std::max(hi_y, p.y);
  }
  if (!(lo_x <= hi_x && lo_y <= hi_y)) return; // NaN
  const auto clamp_index = [](double v, uint32_t size) {
    return static_cast<int64_t>(std::min<double>(std::max(0.0, std::floor(v)), size - 1.0));
  };
  // A corner exactly on a texel border touches the texels on both sides.
  const int64_t x0 = clamp_index(lo_x - 1e-6, page.width), x1 = clamp_index(hi_x + 1e-6, page.width);
  const int64_t y0 = clamp_index(lo_y - 1e-6, page.height), y1 = clamp_index(hi_y + 1e-6, page.height);
  for (int64_t y = y0; y <= y1; ++y)
    for (int64_t x = x0; x <= x1; ++x)
      if (touches(c, double(x), double(y)))
        visit(static_cast<size_t>(y) * page.width + static_cast<size_t>(x));
}

/// Barycentrics (b1, b2) of p in the triangle, or false when the triangle
/// has no area.
bool barycentrics(const std::array<P2, 3>& c, double px, double py, double* b1, double* b2) {
  const double e1x = c[1].x - c[0].x, e1y = c[1].y - c[0].y;
  const double e2x = c[2].x - c[0].x, e2y = c[2].y - c[0].y;
  const double det = e1x * e2y - e2x * e1y;
  if (!(std::fabs(det) > 1e-12)) return false;
  const double dx = px - c[0].x, dy = py - c[0].y;
  *b1 = (dx * e2y - e2x * dy) / det;
  *b2 = (e1x * dy - dx * e1y) / det;
  return true;
}

/// Pulls barycentrics a hair towards the centroid.
SurfaceSample inset(uint32_t triangle, double b1, double b2) {
  constexpr double kInset = 1e-3;
  b1 = (1 - kInset) * b1 + kInset / 3;
  b2 = (1 - kInset) * b2 + kInset / 3;
  return {triangle, static_cast<float>(b1), static_cast<float>(b2)};
}

/// The point of the triangle nearest p, as barycentrics (works for
/// triangles with no area too: the nearest point of its edges).
void nearest_point(const std::array<P2, 3>& c, double px, double py, double* b1, double* b2) {
  double in1, in2;
  if (barycentrics(c, px, py, &in1, &in2) && in1 >= 0 && in2 >= 0 && in1 + in2 <= 1) {
    *b1 = in1;
    *b2 = in2;
    return;
  }
  double best = HUGE_VAL;
  *b1 = *b2 = 1.0 / 3;
  for (int e = 0; e < 3; ++e) {
    const int i = e, j = (e + 1) % 3;
    const double dx = c[j].x - c[i].x, dy = c[j].y - c[i].y;
    const double len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(((px - c[i].x) * dx + (py - c[i].y) * dy) / len2, 0.0, 1.0) : 0.0;
    const double qx = c[i].x + t * dx - px, qy = c[i].y + t * dy - py;
    const double d2 = qx * qx + qy * qy;
    if (d2 < best) {
      best = d2;
      double w[3] = {0, 0, 0};
      w[i] = 1 - t;
      w[j] += t;
      *b1 = w[1];
      *b2 = w[2];
    }
  }
}

} // namespace

PageCover rasterize_page(const Layout& layout, uint32_t page_index) {
  const Page& page = layout.pages[page_index];
  PageCover cover;
  cover.width = page.width;
  cover.height = page.height;
  const size_t texels = static_cast<size_t>(page.width) * page.height;
  cover.first.assign(texels + 1, 0);
  std::vector<uint32_t> on_page;
  for (uint32_t t = 0; t < layout.page.size(); ++t)
    if (layout.page[t] == static_cast<int32_t>(page_index) && layout.baked[t]) on_page.push_back(t);
  // Count, then fill in triangle order: each texel's list ends up ascending.
  for (uint32_t t : on_page)
    for_each_touched(pixel_corners(layout, t, page), page, [&](size_t i) { ++cover.first[i + 1]; });
  for (size_t i = 0; i < texels; ++i)
    cover.first[i + 1] += cover.first[i];
  cover.triangles.resize(cover.first[texels]);
  std::vector<uint32_t> next(cover.first.begin(), cover.first.end() - 1);
  for (uint32_t t : on_page)
    for_each_touched(pixel_corners(layout, t, page), page, [&](size_t i) { cover.triangles[next[i]++] = t; });
  return cover;
}

size_t texel_samples(const Layout& layout, const PageCover& cover, uint32_t x, uint32_t y, int samples,
                     const float* jitter, SurfaceSample* out) {
  const size_t texel = static_cast<size_t>(y) * cover.width + x;
  const uint32_t* begin = cover.triangles.data() + cover.first[texel];
  const uint32_t* end = cover.triangles.data() + cover.first[texel + 1];
  if (begin == end) return 0;
  const Page& page = layout.pages[layout.page[*begin]];
  // The corners of a texel's few triangles, computed once per texel.
  constexpr size_t kCached = 16;
  std::array<std::array<P2, 3>, kCached> cached;
  const size_t n_cached = std::min<size_t>(kCached, static_cast<size_t>(end - begin));
  for (size_t i = 0; i < n_cached; ++i)
    cached[i] = pixel_corners(layout, begin[i], page);
  auto corners = [&](size_t i) { return i < kCached ? cached[i] : pixel_corners(layout, begin[i], page); };

  size_t n = 0;
  constexpr double kEdge = 1e-9;
  for (int j = 0; j < samples; ++j)
    for (int i = 0; i < samples; ++i) {
      const float* r = jitter + 2 * (static_cast<size_t>(j) * samples + i);
      const double px = x + (i + r[0]) / samples, py = y + (j + r[1]) / samples;
      for (const uint32_t* t = begin; t != end; ++t) {
        double b1, b2;
        if (barycentrics(corners(t - begin), px, py, &b1, &b2) && b1 >= -kEdge && b2 >= -kEdge &&
            b1 + b2 <= 1 + kEdge) {
          out[n++] = inset(*t, b1, b2);
          break;
        }
      }
    }
  if (n == 0) {
    double b1, b2;
    nearest_point(corners(0), x + 0.5, y + 0.5, &b1, &b2);
    out[n++] = inset(*begin, b1, b2);
  }
  return n;
}

} // namespace aam::filters::baker
