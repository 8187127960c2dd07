// The bake proper: every page's texels traced on all cores, interreflected,
// filled, denoised, dilated and stitched, into linear images.
#pragma once

#include "geometry.h"
#include "integrator.h"
#include "layout.h"
#include "page_image.h"

#include <aam/filter.h>
#include <aam/raytrace.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aam::filters::baker {

struct LightmapSettings {
  LightingSettings lighting;
  int bounces = 0;
  bool denoise = true;
  double exposure = 1; ///< for seam_error only (the images stay linear)
};

struct Lightmaps {
  std::vector<PageImage> pages; ///< linear irradiance, every texel filled
  std::vector<size_t> covered;  ///< texels a triangle touches, per page
  size_t texels_filled = 0;     ///< found inside geometry, filled from their chart
  uint64_t rays = 0;
  size_t seams = 0;
  double seam_error = 0, seam_error_unstitched = 0;
};

/// Bakes every page of `layout`. Progress: `from`..`to` of the filter's
/// fraction, reported from the calling thread between bands of rows (the
/// bands run on all cores with TBB), in the phases "trace", "bounce N" and
/// "post". Cancelled when progress asks.
Status bake_lightmaps(const BakeScene& scene, const raytrace::Scene& rays, const Layout& layout,
                      const LightmapSettings& settings, Lightmaps* out, Progress* progress, double from,
                      double to);

} // namespace aam::filters::baker
