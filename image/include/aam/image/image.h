// aam_image — pictures in memory and the image files they come from and go
// to: PNG and Radiance HDR out (the renderer's pictures, lighting maps),
// BMP, TGA, JPG and PNG in (the textures AAM materials name).
//
// Beside the layers: it uses nothing of aamopt but libaamio's Status. No
// libpng or stb type appears here.
//
// Conventions, everywhere in aamopt: pixel values are linear light (what
// shading multiplies and adds), not the sRGB-encoded values 8-bit files
// store; files are converted on the way in (decode) and out (encode_png).
// Colour 0 is black and 1 the brightest an 8-bit file holds; HDR keeps more.
// Alpha, when present, is coverage 0..1 and is never sRGB-encoded.
#pragma once

#include <aam/diagnostics.h>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace aam::image {

/// A picture: `channels` floats per pixel (1 grey, 2 grey + alpha, 3 RGB,
/// 4 RGBA), rows top first, each row left to right: pixel (x, y) starts at
/// pixels[(y * width + x) * channels]. Colour values are linear (see above).
struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;

  Image() = default;
  /// A black (all zero) picture. Must: width, height >= 0, channels 1..4.
  Image(int w, int h, int c)
      : width(w), height(h), channels(c), pixels(static_cast<size_t>(w) * h * c, 0.0f) {}

  float* at(int x, int y) { return pixels.data() + (static_cast<size_t>(y) * width + x) * channels; }
  const float* at(int x, int y) const {
    return pixels.data() + (static_cast<size_t>(y) * width + x) * channels;
  }
  /// Whether the sizes agree: channels 1..4, width and height > 0,
  /// pixels.size() == width * height * channels.
  bool valid() const;
};

/// The sRGB transfer function (IEC 61966-2-1, the piecewise curve with the
/// linear toe, not a 2.2 power): linear 0..1 to encoded 0..1. Outside 0..1
/// the value is clamped first.
double linear_to_srgb(double linear);
/// The inverse: encoded 0..1 to linear 0..1 (clamped first).
double srgb_to_linear(double encoded);

/// The 8-bit value encode_png stores for a linear colour value `v`: 0 for
/// v <= 0 or NaN, 255 for v >= 1, else round(255 * linear_to_srgb(v)) to
/// nearest (computed in double from the float: exact for every float).
unsigned char encode_srgb8(float v);
/// The linear value decode gives for an 8-bit sRGB value:
/// float(srgb_to_linear(b / 255.0)).
float decode_srgb8(unsigned char b);

/// A PNG file of `image`, 8 bits per channel (grey, grey + alpha, RGB or
/// RGBA as the image has channels), for people to look at.
///
/// Colour values are multiplied by `exposure` (rounded to float) and, with
/// `srgb`, encoded by encode_srgb8 and marked with an sRGB chunk; without,
/// stored as round(255 * v) clamped, with no colour chunk (data such as
/// masks, not pictures). Alpha is round(255 * a), clamped, never exposed.
///
/// Deterministic: the same image gives the same bytes (fixed zlib level 6,
/// every filter tried by libpng's fixed heuristic, no time, text or gamma
/// chunk). The caller writes the bytes (atomically, aam::write_bytes_atomic).
/// Must: image.valid(). Throws std::bad_alloc when memory runs out.
/// Cost: one pass over the pixels (a table lookup per value), then
/// deflate, which dominates.
std::string encode_png(const Image& image, double exposure, bool srgb = true);

/// A Radiance .hdr (RGBE) file of the linear values of `image`: the
/// standard header (`#?RADIANCE`, `FORMAT=32-bit_rle_rgbe`, `-Y H +X W`,
/// rows top first) and flat, uncompressed RGBE pixels (every reader
/// accepts them). Grey is written as R = G = B; alpha is dropped; negative
/// values and NaN become 0. RGBE keeps 8 bits of mantissa shared by the
/// three channels: values come back within 1/128 of the largest channel.
/// Must: image.valid().
std::string encode_hdr(const Image& image);

/// What decode refuses before allocating anything for the pixels: a side
/// longer than this, or more decoded floats than kMaxDecodedBytes holds.
constexpr int kMaxDimension = 16384;
constexpr size_t kMaxDecodedBytes = size_t{512} << 20;

/// Decodes a BMP, TGA, JPG or PNG file held in `bytes` (by its content,
/// not its name) into `*out`: as many channels as the file has (grey,
/// grey + alpha, RGB, RGBA; 16-bit PNGs are reduced to 8 bits), colour
/// converted from 8-bit sRGB to linear by decode_srgb8, alpha b / 255.
///
/// The size the file claims is checked against kMaxDimension and
/// kMaxDecodedBytes before anything is allocated for it. Bad data, another
/// format (GIF, PSD, HDR, ...) or a refused size give InvalidInput, the
/// message starting with `name`; `*out` is then left unchanged.
/// Thread-safe (stb_image's error text is per thread).
Status decode(std::string_view bytes, const std::string& name, Image* out);

} // namespace aam::image
