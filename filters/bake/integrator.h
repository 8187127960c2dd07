// The light at each texel: what a texel holds (bake.h, "What a texel
// holds"), as two parts so that the denoiser touches only what is noisy:
//   exact  hard-shadowed suns and point lights, averaged over the texel's
//          sub-samples (antialiased, not noisy);
//   noisy  the sky times its unoccluded fraction, soft-shadowed lights and
//          interreflection, estimated with random rays (with its variance).
#pragma once

#include "geometry.h"
#include "layout.h"
#include "lights.h"
#include "page_image.h"
#include "texels.h"

#include <aam/raytrace.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aam::filters::baker {

struct LightingSettings {
  Lights lights;
  int samples = 2;          ///< N: N x N sub-samples per texel
  int hemisphere_rays = 64; ///< rays per texel for the sky (AO), leak tests and each bounce
  double ao_distance = 0;   ///< occluders farther than this do not shadow the sky (0: any)
};

enum class TexelState : uint8_t {
  Empty,  ///< no triangle touches it (padding, background)
  Lit,    ///< baked
  Inside, ///< its rays mostly hit back faces: inside geometry, filled later
};

/// One page's baked texels and the guides the post-processing needs.
struct LightPage {
  uint32_t width = 0, height = 0;
  PageImage exact, noisy;
  std::vector<float> variance; ///< of the noisy part's luminance (per texel)
  std::vector<float> position; ///< mean surface point of the sub-samples (3 per texel)
  std::vector<float> normal;   ///< mean smoothing-group normal, unit (3 per texel)
  std::vector<uint32_t> chart; ///< chart of the texel's first sub-sample
  std::vector<TexelState> state;

  LightPage() = default;
  LightPage(uint32_t w, uint32_t h);
  size_t size() const { return static_cast<size_t>(width) * height; }
};

/// For benchmarks: every ray a direct pass traces, row by row, and whether
/// it was an occlusion query (else a closest-hit one), so that the same
/// rays can be traced again with nothing around them.
struct RayLog {
  struct Entry {
    raytrace::Ray ray;
    bool occlusion = false;
  };
  std::vector<std::vector<Entry>> rows; ///< one per row of the page; the caller sizes it
};

class Integrator {
public:
  /// Must: all four outlive the integrator; `rays` is built from scene.soup.
  Integrator(const BakeScene& scene, const raytrace::Scene& rays, const Layout& layout,
             const LightingSettings& settings);

  /// Bakes rows [y0, y1) of `page` (covered by `cover`) into `out`: exact,
  /// noisy, variance, guides, chart and state of each texel. Thread-safe for
  /// disjoint rows. Returns the number of rays traced.
  uint64_t direct_rows(uint32_t page, const PageCover& cover, uint32_t y0, uint32_t y1, LightPage* out) const;

  /// One bounce for rows [y0, y1): the light arriving at each Lit texel
  /// from the surfaces its hemisphere rays hit, each hit's albedo times the
  /// irradiance `previous` holds there (all pages, filled and dilated).
  /// Writes `indirect` (3 per texel) and its luminance's variance
  /// (`variance`, per texel). Returns the number of rays traced.
  uint64_t bounce_rows(uint32_t page, uint32_t bounce, const PageCover& cover, uint32_t y0, uint32_t y1,
                       const std::vector<PageImage>& previous, const LightPage& baked, PageImage* indirect,
                       std::vector<float>* variance) const;

  /// Records the rays of later direct_rows calls into `log` (null: stop).
  void record(RayLog* log) { log_ = log; }

  /// Bounces trace at least this many hemisphere rays per texel.
  static constexpr int kMinBounceRays = 16;

private:
  struct Point;
  /// A texel's turn of the Hammersley set: the shift of its first
  /// coordinate and the cosine and sine of the rotation of its second.
  struct HemisphereTurn {
    float r0, cos, sin;
  };
  static HemisphereTurn turn(float r0, float r1);
  raytrace::Ray hemisphere_ray(const Point& q, int r, int count, const HemisphereTurn& turn,
                               float tfar) const;
  bool occluded(const raytrace::Ray& ray, uint32_t y) const;
  raytrace::Hit intersect(const raytrace::Ray& ray, uint32_t y) const;
  size_t points(uint32_t page, const PageCover& cover, uint32_t x, uint32_t y, Point* out) const;

  const BakeScene& scene_;
  const raytrace::Scene& rays_;
  const Layout& layout_;
  const LightingSettings& settings_;
  double offset_ = 0; ///< ray origin offset along the geometric normal, scaled to the scene
  RayLog* log_ = nullptr;
  std::vector<float> hemi_cos_, hemi_sin_; ///< of 2 pi radical_inverse(r), per hemisphere ray r
};

/// Rec. 709 luminance.
inline float luminance(const float* rgb) {
  return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2];
}

} // namespace aam::filters::baker
