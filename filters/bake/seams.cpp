// Seams: finding them, stitching them, measuring them (see seams.h).
//
// Stitching is the simple form of "seamless" lightmap optimization (as in
// Unity's and Bakery's bakers, or the seamoptimizer library, which solve
// the same equations as one least-squares system): along a seam, samples
// half a texel apart should read the same bilinear value on both sides.
// Each sample is one linear equation over the (up to eight) texels its two
// lookups read; Kaczmarz sweeps project the texels onto each equation in
// turn (the smallest change that satisfies it), which converges to the
// stitched texels nearest the baked ones. Sweeps run over the seams in
// order on one thread, so the result is deterministic.
#include "seams.h"

#include <aam/image/image.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <tuple>

namespace aam::filters::baker {

namespace {

struct EdgeKey {
  std::array<uint32_t, 6> bits; ///< the two positions' float bits, lower first
  uint32_t triangle;
  int edge;     ///< corner index of the edge's start
  bool flipped; ///< the start is the higher position
};

std::array<uint32_t, 3> bits_of(const float* p) {
  std::array<uint32_t, 3> b;
  for (int k = 0; k < 3; ++k) {
    float v = p[k] == 0.0f ? 0.0f : p[k]; // -0 and 0 are one position
    std::memcpy(&b[k], &v, 4);
  }
  return b;
}

bool same_uv(const float* a, const float* b) {
  return std::fabs(a[0] - b[0]) < 1e-6f && std::fabs(a[1] - b[1]) < 1e-6f;
}

/// Whether the shading is continuous at a corner two triangles share: the
/// same smoothing normal on both sides. Across a hard edge (a box's corner)
/// the light differs rightly and is not stitched.
bool smooth(const BakeScene& scene, uint32_t ta, int ca, uint32_t tb, int cb) {
  const float* na = scene.corner_normals.data() + 9 * ta + 3 * ca;
  const float* nb = scene.corner_normals.data() + 9 * tb + 3 * cb;
  return na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2] > 0.999f;
}

/// Samples along a seam: enough for one every half texel on the longer side.
int sample_count(const Seam& s, const std::vector<PageImage>& pages) {
  auto length = [](const float* p0, const float* p1, const PageImage& page) {
    const double dx = (p1[0] - p0[0]) * page.width, dy = (p1[1] - p0[1]) * page.height;
    return std::sqrt(dx * dx + dy * dy);
  };
  const double len = std::max(length(s.a0, s.a1, pages[s.page_a]), length(s.b0, s.b1, pages[s.page_b]));
  return std::clamp(static_cast<int>(std::ceil(2 * len)), 2, 1 << 16);
}

void lerp(const float* p0, const float* p1, float t, float* out) {
  out[0] = p0[0] + t * (p1[0] - p0[0]);
  out[1] = p0[1] + t * (p1[1] - p0[1]);
}

} // namespace

std::vector<Seam> find_seams(const BakeScene& scene, const Layout& layout) {
  std::vector<EdgeKey> edges;
  const std::vector<float>& pos = scene.soup.positions;
  for (uint32_t t = 0; t < layout.page.size(); ++t) {
    if (layout.page[t] < 0 || !layout.baked[t]) continue;
    const uint32_t* idx = scene.soup.indices.data() + 3 * t;
    for (int e = 0; e < 3; ++e) {
      const std::array<uint32_t, 3> a = bits_of(&pos[3 * idx[e]]), b = bits_of(&pos[3 * idx[(e + 1) % 3]]);
      if (a == b) continue;
      const bool flipped = b < a;
      EdgeKey k;
      const auto& lo = flipped ? b : a;
      const auto& hi = flipped ? a : b;
      k.bits = {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};
      k.triangle = t;
      k.edge = e;
      k.flipped = flipped;
      edges.push_back(k);
    }
  }
  std::sort(edges.begin(), edges.end(), [](const EdgeKey& x, const EdgeKey& y) {
    return std::tie(x.bits, x.triangle, x.edge) < std::tie(y.bits, y.triangle, y.edge);
  });
  std::vector<Seam> seams;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].bits == edges[i].bits)
      ++j;
    // Only an edge with exactly two sides is a seam: three or more
    // triangles on one edge are not one surface.
    if (j - i == 2) {
      const EdgeKey& a = edges[i];
      const EdgeKey& b = edges[i + 1];
      const float* ua = layout.uv.data() + 6 * a.triangle;
      const float* ub = layout.uv.data() + 6 * b.triangle;
      // Both sides as lower position -> higher position.
      const int ca0 = a.flipped ? (a.edge + 1) % 3 : a.edge, ca1 = a.flipped ? a.edge : (a.edge + 1) % 3;
      const int cb0 = b.flipped ? (b.edge + 1) % 3 : b.edge, cb1 = b.flipped ? b.edge : (b.edge + 1) % 3;
      const float* a0 = ua + 2 * ca0;
      const float* a1 = ua + 2 * ca1;
      const float* b0 = ub + 2 * cb0;
      const float* b1 = ub + 2 * cb1;
      const bool cut =
          layout.page[a.triangle] != layout.page[b.triangle] || !same_uv(a0, b0) || !same_uv(a1, b1);
      if (cut && smooth(scene, a.triangle, ca0, b.triangle, cb0) &&
          smooth(scene, a.triangle, ca1, b.triangle, cb1)) {
        Seam s;
        s.page_a = static_cast<uint32_t>(layout.page[a.triangle]);
        s.page_b = static_cast<uint32_t>(layout.page[b.triangle]);
        std::copy(a0, a0 + 2, s.a0);
        std::copy(a1, a1 + 2, s.a1);
        std::copy(b0, b0 + 2, s.b0);
        std::copy(b1, b1 + 2, s.b1);
        seams.push_back(s);
      }
    }
    i = j;
  }
  return seams;
}

void stitch(const std::vector<Seam>& seams, std::vector<PageImage>* pages) {
  constexpr int kSweeps = 32;
  for (int sweep = 0; sweep < kSweeps; ++sweep)
    for (const Seam& s : seams) {
      PageImage& pa = (*pages)[s.page_a];
      PageImage& pb = (*pages)[s.page_b];
      const int n = sample_count(s, *pages);
      for (int k = 0; k < n; ++k) {
        const float t = (k + 0.5f) / n;
        float ua[2], ub[2];
        lerp(s.a0, s.a1, t, ua);
        lerp(s.b0, s.b1, t, ub);
        const Bilinear ba = bilinear(pa.width, pa.height, ua[0], ua[1]);
        const Bilinear bb = bilinear(pb.width, pb.height, ub[0], ub[1]);
        // The constraint lookup_a - lookup_b = 0 as one linear form over
        // the texels it reads (a texel read by both sides, or twice by one
        // at a clamped border, counts once with its weights summed).
        struct Term {
          float* texel;
          float g;
        };
        Term terms[8];
        int count = 0;
        auto add = [&](float* texel, float g) {
          for (int i = 0; i < count; ++i)
            if (terms[i].texel == texel) {
              terms[i].g += g;
              return;
            }
          terms[count++] = {texel, g};
        };
        for (int q = 0; q < 4; ++q) {
          add(pa.rgb.data() + 3 * ba.texel[q], ba.weight[q]);
          add(pb.rgb.data() + 3 * bb.texel[q], -bb.weight[q]);
        }
        float norm = 0;
        for (int i = 0; i < count; ++i)
          norm += terms[i].g * terms[i].g;
        if (!(norm > 1e-12f)) continue;
        // Kaczmarz: the smallest change of the texels that satisfies it.
        for (int c = 0; c < 3; ++c) {
          float r = 0;
          for (int i = 0; i < count; ++i)
            r += terms[i].g * terms[i].texel[c];
          for (int i = 0; i < count; ++i)
            terms[i].texel[c] -= r * terms[i].g / norm;
        }
      }
    }
  for (PageImage& p : *pages)
    for (float& v : p.rgb)
      v = std::max(0.0f, v);
}

double seam_error(const std::vector<Seam>& seams, const std::vector<PageImage>& pages, double exposure) {
  double worst = 0;
  for (const Seam& s : seams) {
    const int n = sample_count(s, pages);
    for (int k = 0; k < n; ++k) {
      const float t = (k + 0.5f) / n;
      float ua[2], ub[2], va[3], vb[3];
      lerp(s.a0, s.a1, t, ua);
      lerp(s.b0, s.b1, t, ub);
      sample(pages[s.page_a], ua[0], ua[1], va);
      sample(pages[s.page_b], ub[0], ub[1], vb);
      for (int c = 0; c < 3; ++c) {
        const double a = 255 * image::linear_to_srgb(va[c] * exposure);
        const double b = 255 * image::linear_to_srgb(vb[c] * exposure);
        worst = std::max(worst, std::fabs(a - b));
      }
    }
  }
  return worst;
}

} // namespace aam::filters::baker
