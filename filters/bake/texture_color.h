// The mean colour of a texture image, for the albedo of bounced light.
#pragma once

#include "lights.h"

#include <string>

namespace aam::filters::baker {

/// Reads and decodes the image at `path` (BMP, TGA, JPG, PNG) and sets
/// `*mean` to its mean linear RGB (grey images: R = G = B; alpha ignored).
/// Returns "" or why it could not.
std::string mean_texture_color(const std::string& path, Rgb* mean);

} // namespace aam::filters::baker
