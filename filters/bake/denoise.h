// The edge-aware denoiser: an à-trous wavelet filter (Dammertz et al.
// 2010) with the edge-stopping weights of SVGF (Schied et al. 2017) —
// guided by each texel's surface position and normal and by the variance
// of its estimate, and never mixing two charts.
#pragma once

#include "integrator.h"

namespace aam::filters::baker {

/// Smooths `page.noisy` in place (the exact part has no noise and is left
/// alone). A neighbour counts when it is Lit, in the same chart, faces the
/// same way (normal weight) and lies in the texel's tangent plane (plane
/// weight); its value counts as much as it agrees with the texel's within
/// the noise both carry (luminance weight, from `page.variance`). Texels
/// whose estimate has no variance (an open plane: every ray escaped) keep
/// their value exactly. `page.variance` is used up (left empty).
void denoise(LightPage* page);

} // namespace aam::filters::baker
