// The bake proper (see lightmap.h).
//
// Order of the work, and why:
//   1. rasterize every page (which triangles touch which texel);
//   2. trace the direct light of every texel (bands of rows, all cores);
//   3. bounces: each looks up the light of the previous one at its hits, so
//      that light is first filled inside geometry and dilated (a hit near a
//      chart's edge reads padding bilinearly);
//   4. fill texels inside geometry from their chart, denoise the noisy part,
//      add the exact part, dilate over the page;
//   5. stitch seams last, on the finished values.
// Each texel's value depends only on its own random numbers and on whole
// earlier passes, so the thread count changes nothing.
#include "lightmap.h"

#include "denoise.h"
#include "fill.h"
#include "seams.h"
#include "texels.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>

namespace aam::filters::baker {

namespace {

/// Runs `rows(page, y0, y1)` (returning rays traced) over every row of
/// every page in bands of about 64k texels, each band on all cores, and
/// reports progress between bands. False when cancelled.
template <class Rows>
bool for_all_rows(const std::vector<PageCover>& covers, Progress* progress, double from, double to,
                  uint64_t* rays, Rows rows) {
  size_t total = 0, done = 0;
  for (const PageCover& c : covers)
    total += c.height;
  for (uint32_t p = 0; p < covers.size(); ++p) {
    const PageCover& cover = covers[p];
    const uint32_t band = std::max<uint32_t>(1, 65536 / std::max<uint32_t>(1, cover.width));
    std::vector<uint64_t> counts(cover.height, 0);
    for (uint32_t y0 = 0; y0 < cover.height; y0 += band) {
      const uint32_t y1 = std::min(cover.height, y0 + band);
      tbb::parallel_for(tbb::blocked_range<uint32_t>(y0, y1, 1), [&](const tbb::blocked_range<uint32_t>& r) {
        for (uint32_t y = r.begin(); y < r.end(); ++y)
          counts[y] = rows(p, y, y + 1);
      });
      done += y1 - y0;
      if (progress &&
          !progress->update(from + (to - from) * static_cast<double>(done) / std::max<size_t>(1, total)))
        return false;
    }
    *rays += std::accumulate(counts.begin(), counts.end(), uint64_t{0});
  }
  return true;
}

/// exact + noisy (+ indirect) of a page.
PageImage sum(const LightPage& page, const PageImage* indirect) {
  PageImage out = page.exact;
  for (size_t i = 0; i < out.rgb.size(); ++i)
    out.rgb[i] += page.noisy.rgb[i] + (indirect ? indirect->rgb[i] : 0.0f);
  return out;
}

} // namespace

Status bake_lightmaps(const BakeScene& scene, const raytrace::Scene& rays, const Layout& layout,
                      const LightmapSettings& settings, Lightmaps* out, Progress* progress, double from,
                      double to) {
  const size_t pages = layout.pages.size();
  std::vector<PageCover> covers(pages);
  tbb::parallel_for(size_t{0}, pages,
                    [&](size_t p) { covers[p] = rasterize_page(layout, static_cast<uint32_t>(p)); });

  const Integrator integrator(scene, rays, layout, settings.lighting);
  std::vector<LightPage> lit;
  lit.reserve(pages);
  for (const Page& p : layout.pages)
    lit.emplace_back(p.width, p.height);

  // Progress: the direct pass and each bounce share the tracing range.
  const double passes = 1.0 + settings.bounces;
  const double trace_to = from + (to - from) * 0.9;
  auto pass_range = [&](int pass, double* a, double* b) {
    *a = from + (trace_to - from) * pass / passes;
    *b = from + (trace_to - from) * (pass + 1) / passes;
  };
  size_t texels = 0;
  for (const PageCover& c : covers)
    texels += static_cast<size_t>(c.width) * c.height;
  double a, b;
  pass_range(0, &a, &b);
  if (progress) progress->phase("trace", a, b, texels, "texels");
  uint64_t traced = 0;
  if (!for_all_rows(covers, progress, a, b, &traced, [&](uint32_t p, uint32_t y0, uint32_t y1) {
        return integrator.direct_rows(p, covers[p], y0, y1, &lit[p]);
      }))
    return Status::cancelled("bake: cancelled");

  std::vector<PageImage> indirect;
  std::vector<std::vector<float>> indirect_variance;
  for (int bounce = 0; bounce < settings.bounces; ++bounce) {
    std::vector<PageImage> previous(pages);
    for (size_t p = 0; p < pages; ++p) {
      previous[p] = sum(lit[p], indirect.empty() ? nullptr : &indirect[p]);
      fill_inside(&previous[p], lit[p]);
      dilate(&previous[p], lit[p].state);
    }
    std::vector<PageImage> next;
    std::vector<std::vector<float>> next_variance;
    for (const Page& p : layout.pages) {
      next.emplace_back(p.width, p.height);
      next_variance.emplace_back(static_cast<size_t>(p.width) * p.height, 0.0f);
    }
    pass_range(1 + bounce, &a, &b);
    if (progress) progress->phase("bounce " + std::to_string(bounce + 1), a, b, texels, "texels");
    if (!for_all_rows(covers, progress, a, b, &traced, [&](uint32_t p, uint32_t y0, uint32_t y1) {
          return integrator.bounce_rows(p, static_cast<uint32_t>(bounce), covers[p], y0, y1, previous, lit[p],
                                        &next[p], &next_variance[p]);
        }))
      return Status::cancelled("bake: cancelled");
    indirect = std::move(next);
    indirect_variance = std::move(next_variance);
  }
  if (progress) progress->phase("post", trace_to, to, texels, "texels");
  std::vector<size_t> covered;
  for (const PageCover& c : covers)
    covered.push_back(c.covered_count());
  covers = {}; // what the rest needs is in the pages: their memory goes first
  Lightmaps result;
  result.rays = traced;
  for (size_t p = 0; p < pages; ++p) {
    LightPage& page = lit[p];
    if (!indirect.empty())
      for (size_t i = 0; i < page.size(); ++i) {
        for (int c = 0; c < 3; ++c)
          page.noisy.at(i)[c] += indirect[p].at(i)[c];
        page.variance[i] += indirect_variance[p][i];
      }
    result.covered.push_back(covered[p]);
    if (!indirect.empty()) {
      indirect[p] = {};
      indirect_variance[p] = {};
    }
    result.texels_filled += fill_inside(&page);
    if (settings.denoise) denoise(&page);
    // The sum is made in the exact part's memory, not in a new page.
    PageImage image = std::move(page.exact);
    for (size_t i = 0; i < image.rgb.size(); ++i)
      image.rgb[i] += page.noisy.rgb[i];
    dilate(&image, page.state);
    page = LightPage(); // done with it
    result.pages.push_back(std::move(image));
    if (progress && !progress->update(trace_to + (to - trace_to) * 0.8 * (p + 1) / pages))
      return Status::cancelled("bake: cancelled");
  }
  const std::vector<Seam> seams = find_seams(scene, layout);
  result.seams = seams.size();
  result.seam_error_unstitched = seam_error(seams, result.pages, settings.exposure);
  stitch(seams, &result.pages);
  result.seam_error = seam_error(seams, result.pages, settings.exposure);
  if (progress && !progress->update(to)) return Status::cancelled("bake: cancelled");
  *out = std::move(result);
  return Status::success();
}

} // namespace aam::filters::baker
