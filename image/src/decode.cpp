// Image files in, through stb_image (see aam/image/image.h). The
// implementation is Debian's libstb.so: no STB_IMAGE_IMPLEMENTATION here.
#include <aam/image/image.h>

#include <stb_image.h>

#include <climits>
#include <cstring>
#include <memory>

namespace aam::image {

namespace {

bool starts_with(std::string_view bytes, std::string_view magic) {
  return bytes.size() >= magic.size() && std::memcmp(bytes.data(), magic.data(), magic.size()) == 0;
}

/// The formats stb_image reads besides ours, by their signatures: refused,
/// so that what decode accepts is what its documentation says (and what
/// XVR loads), not whatever stb_image happens to know. TGA has no
/// signature; it is what is left.
const char* other_format(std::string_view b) {
  if (starts_with(b, "GIF8")) return "GIF";
  if (starts_with(b, "8BPS")) return "PSD";
  if (starts_with(b, "#?")) return "Radiance HDR";
  if (starts_with(b, "\x53\x80\xF6\x34")) return "Softimage PIC";
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '7') return "PNM";
  return nullptr;
}

} // namespace

Status decode(std::string_view bytes, const std::string& name, Image* out) {
  if (const char* other = other_format(bytes))
    return Status::invalid(name + ": a " + other + " image; textures are read as BMP, TGA, JPG or PNG");
  if (bytes.size() > static_cast<size_t>(INT_MAX)) return Status::invalid(name + ": larger than 2 GB");
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int size = static_cast<int>(bytes.size());

  // The size the header claims, checked before anything is allocated for it.
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(data, size, &w, &h, &channels))
    return Status::invalid(name + ": not a BMP, TGA, JPG or PNG image (" + stbi_failure_reason() + ")");
  if (w <= 0 || h <= 0 || channels < 1 || channels > 4)
    return Status::invalid(name + ": the image claims a size of " + std::to_string(w) + "x" +
                           std::to_string(h));
  const size_t floats = static_cast<size_t>(w) * static_cast<size_t>(h) * static_cast<size_t>(channels);
  if (w > kMaxDimension || h > kMaxDimension || floats > kMaxDecodedBytes / sizeof(float))
    return Status::invalid(name + ": the image claims " + std::to_string(w) + "x" + std::to_string(h) +
                           " pixels, more than aamopt decodes (" + std::to_string(kMaxDimension) +
                           " a side, " + std::to_string(kMaxDecodedBytes >> 20) + " MB decoded)");

  // note: the flag is per thread, so another part of the process asking
  // stb_image for flipped images elsewhere cannot turn ours upside down.
  stbi_set_flip_vertically_on_load_thread(0);
  int lw = 0, lh = 0, lc = 0;
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels(stbi_load_from_memory(data, size, &lw, &lh, &lc, channels),
                                                   stbi_image_free);
  if (!pixels) return Status::invalid(name + ": cannot decode the image (" + stbi_failure_reason() + ")");
  if (lw != w || lh != h)
    return Status::invalid(name + ": the image's size changed while decoding (" + std::to_string(lw) + "x" +
                           std::to_string(lh) + ", its header said " + std::to_string(w) + "x" +
                           std::to_string(h) + ")");

  Image image(w, h, channels);
  const bool alpha = channels == 2 || channels == 4;
  const int colour = alpha ? channels - 1 : channels;
  const stbi_uc* src = pixels.get();
  for (size_t i = 0; i < floats; i += channels) {
    for (int k = 0; k < colour; ++k)
      image.pixels[i + k] = decode_srgb8(src[i + k]);
    if (alpha) image.pixels[i + colour] = src[i + colour] / 255.0f;
  }
  *out = std::move(image);
  return Status::success();
}

} // namespace aam::image
