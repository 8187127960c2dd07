// Growing values into texels that have none: texels inside geometry get
// their chart's light (fill_inside), and every chart grows over the
// background of its page (dilate), so bilinear filtering and mipmaps never
// read a texel that was not baked.
#pragma once

#include "integrator.h"
#include "page_image.h"

#include <cstddef>
#include <vector>

namespace aam::filters::baker {

/// Gives each Inside texel of `page` the mean of its Lit 8-neighbours of
/// the same chart, ring by ring outwards from the Lit texels (so a region
/// inside geometry takes the light at its border), in both `page.exact`
/// and `page.noisy` (and `variance`). Afterwards they count as Lit for the
/// denoiser's guides. An Inside texel whose chart has no Lit texel gets 0.
/// Returns the number of texels filled.
size_t fill_inside(LightPage* page);

/// The same for one image with `page`'s states and charts (the irradiance
/// a bounce looks up), leaving `page` alone.
void fill_inside(PageImage* image, const LightPage& page);

/// Gives every texel that is not Lit the mean of its 8-neighbours that
/// have a value, ring by ring outwards from the Lit texels, until the
/// page is full (a page without any Lit texel stays 0). Charts are at
/// least two texels apart, so the first ring around a chart takes values
/// from that chart alone. Returns the number of texels given a value.
size_t dilate(PageImage* image, const std::vector<TexelState>& state);

} // namespace aam::filters::baker
