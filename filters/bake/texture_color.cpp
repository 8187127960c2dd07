// The mean colour of a texture image (see texture_color.h).
#include "texture_color.h"

#include <aam/aamio.h>
#include <aam/image/image.h>

namespace aam::filters::baker {

std::string mean_texture_color(const std::string& path, Rgb* mean) {
  std::string why;
  std::optional<std::string> bytes = read_bytes(path, &why);
  if (!bytes) return why;
  image::Image picture;
  if (Status s = image::decode(*bytes, path, &picture); !s.ok()) return s.message;
  const size_t pixels = static_cast<size_t>(picture.width) * picture.height;
  if (pixels == 0) return "the image is empty";
  const int colour = picture.channels >= 3 ? 3 : 1;
  double sum[3] = {0, 0, 0};
  for (size_t i = 0; i < pixels; ++i)
    for (int c = 0; c < colour; ++c)
      sum[c] += picture.pixels[i * picture.channels + c];
  if (colour == 1) sum[1] = sum[2] = sum[0];
  *mean = {sum[0] / pixels, sum[1] / pixels, sum[2] / pixels};
  return {};
}

} // namespace aam::filters::baker
