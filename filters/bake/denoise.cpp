// The edge-aware denoiser (see denoise.h).
//
// Five passes of a 5x5 B-spline kernel with holes (steps 1, 2, 4, 8, 16)
// reach 60 texels across at the cost of 125 taps a texel. Each pass reads
// one buffer and writes another, so the result does not depend on the
// order (or the threads) texels are computed in.
#include "denoise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace aam::filters::baker {

namespace {

constexpr int kPasses = 5;
constexpr float kKernel[3] = {3.0f / 8, 1.0f / 4, 1.0f / 16};
// SVGF's sigma_n, 64 (normals within a few degrees count fully), as six
// squarings: std::pow per tap would cost more than the rest of the tap.
inline float power64(float x) {
  for (int i = 0; i < 6; ++i)
    x *= x;
  return x;
}
constexpr float kPlaneSlope = 0.05f; // how far out of the tangent plane (per unit of distance) still counts
constexpr float kLuminanceSigma = 4; // SVGF's sigma_l: differences within ~4 standard deviations mix

/// The variance a pass uses for its luminance weight: a 3x3 Gaussian of
/// the variance around the texel, as SVGF does (one texel's estimate of its
/// own variance is itself noisy).
std::vector<float> blurred_variance(const LightPage& page, const std::vector<float>& variance) {
  const int w = static_cast<int>(page.width), h = static_cast<int>(page.height);
  std::vector<float> out(variance.size(), 0.0f);
  constexpr float g[2] = {0.25f, 0.125f};
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        if (page.state[i] != TexelState::Lit) continue;
        float sum = 0, weight = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            const size_t j = static_cast<size_t>(ny) * w + nx;
            if (page.state[j] != TexelState::Lit || page.chart[j] != page.chart[i]) continue;
            const float k = g[std::abs(dx)] * g[std::abs(dy)] * 4;
            sum += k * variance[j];
            weight += k;
          }
        out[i] = weight > 0 ? sum / weight : variance[i];
      }
  });
  return out;
}

} // namespace

void denoise(LightPage* page) {
  const int w = static_cast<int>(page->width), h = static_cast<int>(page->height);
  // The page's noisy part and variance become the first pass's input (the
  // caller needs neither afterwards): at 4096^2 each copy would be 200 MB.
  std::vector<float> variance = std::move(page->variance);
  PageImage in = std::move(page->noisy);
  PageImage out = in;
  std::vector<float> next_variance = variance;
  for (int pass = 0; pass < kPasses; ++pass) {
    const int step = 1 << pass;
    const std::vector<float> sigma = blurred_variance(*page, variance);
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
      for (int y = rows.begin(); y < rows.end(); ++y)
        for (int x = 0; x < w; ++x) {
          const size_t i = static_cast<size_t>(y) * w + x;
          if (page->state[i] != TexelState::Lit) continue;
          const float* c = in.at(i);
          const float l = luminance(c);
          const float* p = page->position.data() + 3 * i;
          const float* n = page->normal.data() + 3 * i;
          const float spread = kLuminanceSigma * std::sqrt(std::max(0.0f, sigma[i]));
          if (!(spread > 0)) { // an exact estimate: nothing to smooth it with
            for (int k = 0; k < 3; ++k)
              out.at(i)[k] = c[k];
            next_variance[i] = variance[i];
            continue;
          }
          float sum[3] = {0, 0, 0}, weight = 0, var_sum = 0;
          for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) {
              const int nx = x + dx * step, ny = y + dy * step;
              if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
              const size_t j = static_cast<size_t>(ny) * w + nx;
              if (page->state[j] != TexelState::Lit || page->chart[j] != page->chart[i]) continue;
              const float* cj = in.at(j);
              const float* pj = page->position.data() + 3 * j;
              const float* nj = page->normal.data() + 3 * j;
              const float facing = n[0] * nj[0] + n[1] * nj[1] + n[2] * nj[2];
              if (facing <= 0) continue;
              const float d[3] = {pj[0] - p[0], pj[1] - p[1], pj[2] - p[2]};
              const float dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
              const float off_plane = std::fabs(n[0] * d[0] + n[1] * d[1] + n[2] * d[2]);
              const float w_plane =
                  off_plane > 0 && dist > 0 ? std::exp(-off_plane / (kPlaneSlope * dist)) : 1.0f;
              const float w_normal = power64(facing);
              const float w_lum = std::exp(-std::fabs(luminance(cj) - l) / spread);
              const float k = kKernel[std::abs(dx)] * kKernel[std::abs(dy)] * w_plane * w_normal * w_lum;
              if (!(k > 0)) continue;
              for (int q = 0; q < 3; ++q)
                sum[q] += k * cj[q];
              weight += k;
              var_sum += k * k * variance[j];
            }
          // The texel itself always takes part (its own weight is the
          // kernel's centre), so weight > 0.
          for (int q = 0; q < 3; ++q)
            out.at(i)[q] = sum[q] / weight;
          next_variance[i] = var_sum / (weight * weight);
        }
    });
    std::swap(in, out);
    std::swap(variance, next_variance);
  }
  page->noisy = std::move(in);
}

} // namespace aam::filters::baker
