// aam_image: PNG and HDR encoding, decoding BMP, TGA, JPG and PNG, the
// sRGB conversions, refusal of claimed sizes beyond the limits.
//
// Expected values are computed here independently, from the sRGB formula
// in double, never with the library's own tables.
#include <aam/image/image.h>

#include "srgb_reference.h"

#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using aam::image::Image;

using aam::testing::to_linear;
using aam::testing::to_srgb;
/// The byte encode_png should store: round(255 * srgb(v)), halves up.
int expected_byte(float v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 255;
  return static_cast<int>(std::floor(255.0 * to_srgb(v) + 0.5));
}
/// The value decode should give for an sRGB byte.
float expected_linear(int byte) {
  return static_cast<float>(to_linear(byte / 255.0));
}
int alpha_byte(float a) {
  if (!(a > 0)) return 0;
  if (a >= 1) return 255;
  return static_cast<int>(std::floor(255.0 * a + 0.5));
}

/// A picture whose values go through the whole range, with the odd ones
/// (negative, above 1, NaN, the sRGB curve's toe) among them.
Image test_image(int w, int h, int channels) {
  Image img(w, h, channels);
  const float specials[] = {
      -1.0f, 0.0f, 1e-5f, 0.0031308f, 0.002f, 0.5f, 1.0f, 7.0f, std::numeric_limits<float>::quiet_NaN()};
  for (size_t i = 0; i < img.pixels.size(); ++i)
    img.pixels[i] = i < std::size(specials) ? specials[i] : static_cast<float>((i * 7919) % 1000) / 997.0f;
  return img;
}

/// The chunk types of a PNG file, in order.
std::vector<std::string> png_chunks(const std::string& png) {
  std::vector<std::string> out;
  size_t at = 8;
  while (at + 8 <= png.size()) {
    const auto* p = reinterpret_cast<const unsigned char*>(png.data() + at);
    const uint32_t len = (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3];
    out.push_back(png.substr(at + 4, 4));
    at += 12 + len;
  }
  return out;
}

TEST(Srgb, EncodeMatchesTheFormulaForFloatsAcrossTheRange) {
  // Every 997th float bit pattern of [0, 1]: the table search must give
  // exactly the formula's byte, thresholds included.
  for (uint32_t bits = 0; bits <= 0x3F800000u; bits += 997) {
    float v;
    std::memcpy(&v, &bits, sizeof v);
    ASSERT_EQ(aam::image::encode_srgb8(v), expected_byte(v)) << v;
  }
  for (int b = 0; b < 256; ++b) {
    EXPECT_EQ(aam::image::decode_srgb8(static_cast<unsigned char>(b)), expected_linear(b));
    // 8-bit values survive decode then encode.
    EXPECT_EQ(aam::image::encode_srgb8(aam::image::decode_srgb8(static_cast<unsigned char>(b))), b);
  }
  EXPECT_EQ(aam::image::encode_srgb8(-0.5f), 0);
  EXPECT_EQ(aam::image::encode_srgb8(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(aam::image::encode_srgb8(2.0f), 255);
}

TEST(Png, RoundTripGivesTheQuantizedValues) {
  for (int channels = 1; channels <= 4; ++channels) {
    SCOPED_TRACE(channels);
    const Image img = test_image(13, 7, channels);
    for (double exposure : {1.0, 2.5}) {
      const std::string png = aam::image::encode_png(img, exposure);
      Image back;
      aam::Status s = aam::image::decode(png, "t.png", &back);
      ASSERT_TRUE(s.ok()) << s.message;
      ASSERT_EQ(back.width, 13);
      ASSERT_EQ(back.height, 7);
      ASSERT_EQ(back.channels, channels);
      const bool alpha = channels == 2 || channels == 4;
      for (size_t i = 0; i < img.pixels.size(); ++i) {
        const bool is_alpha = alpha && static_cast<int>(i % channels) == channels - 1;
        const float v = img.pixels[i];
        const float expected = is_alpha ? alpha_byte(v) / 255.0f
                                        : expected_linear(expected_byte(static_cast<float>(v * exposure)));
        ASSERT_EQ(back.pixels[i], expected) << "value " << i << " = " << v << ", exposure " << exposure;
      }
    }
  }
}

TEST(Png, WithoutSrgbStoresTheValuesAsTheyAre) {
  Image img(4, 1, 3);
  const float values[] = {0.0f, 0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f, 1.0f, 1.5f};
  std::copy(std::begin(values), std::end(values), img.pixels.begin());
  const std::string png = aam::image::encode_png(img, 1.0, false);
  Image back;
  ASSERT_TRUE(aam::image::decode(png, "t.png", &back).ok());
  // decode reads 8-bit files as sRGB, so the stored byte shows through it.
  for (size_t i = 0; i < img.pixels.size(); ++i)
    EXPECT_EQ(back.pixels[i], expected_linear(alpha_byte(values[i]))) << i;
  const std::vector<std::string> chunks = png_chunks(png);
  EXPECT_EQ(std::count(chunks.begin(), chunks.end(), "sRGB"), 0);
}

TEST(Png, SameBytesEveryTimeAndOnlyTheNeededChunks) {
  const Image img = test_image(64, 48, 3);
  const std::string a = aam::image::encode_png(img, 1.0), b = aam::image::encode_png(img, 1.0);
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const std::vector<std::string> chunks = png_chunks(a);
  ASSERT_GE(chunks.size(), 4u);
  EXPECT_EQ(chunks.front(), "IHDR");
  EXPECT_EQ(chunks[1], "sRGB");
  EXPECT_EQ(chunks.back(), "IEND");
  for (size_t i = 2; i + 1 < chunks.size(); ++i)
    EXPECT_EQ(chunks[i], "IDAT");
}

TEST(Png, RefusesAnImageWhoseSizesDoNotAgree) {
  Image img(4, 4, 3);
  img.pixels.pop_back();
  EXPECT_THROW(aam::image::encode_png(img, 1.0), std::invalid_argument);
  Image five(1, 1, 1);
  five.channels = 5;
  EXPECT_THROW(aam::image::encode_hdr(five), std::invalid_argument);
}

/// A minimal RGBE reader: the header up to the blank line, the resolution
/// line, then flat pixels (what encode_hdr writes).
struct Hdr {
  std::vector<std::string> header;
  int width = 0, height = 0;
  std::vector<unsigned char> rgbe;
  float value(size_t pixel, int channel) const {
    const unsigned char* p = &rgbe[4 * pixel];
    return p[3] == 0 ? 0.0f : static_cast<float>(std::ldexp(p[channel] / 256.0, p[3] - 128));
  }
};

Hdr parse_hdr(const std::string& bytes) {
  Hdr h;
  size_t at = 0;
  for (;;) {
    const size_t nl = bytes.find('\n', at);
    if (nl == std::string::npos) ADD_FAILURE() << "no end of header";
    if (nl == std::string::npos) return h;
    const std::string line = bytes.substr(at, nl - at);
    at = nl + 1;
    if (line.empty()) break;
    h.header.push_back(line);
  }
  const size_t nl = bytes.find('\n', at);
  const std::string res = bytes.substr(at, nl - at);
  EXPECT_EQ(std::sscanf(res.c_str(), "-Y %d +X %d", &h.height, &h.width), 2) << res;
  at = nl + 1;
  h.rgbe.assign(bytes.begin() + at, bytes.end());
  EXPECT_EQ(h.rgbe.size(), static_cast<size_t>(4) * h.width * h.height);
  return h;
}

TEST(Hdr, KnownValuesComeBack) {
  Image img(3, 2, 3);
  const float values[] = {1.0f,  0.5f,  0.25f, 0.0f,    0.0f,    0.0f,    1000.0f, 3.0f, 0.001f,
                          -2.0f, 0.75f, 0.1f,  6.0e-5f, 6.0e-5f, 6.0e-5f, 2.0f,    2.0f, 2.0f};
  std::copy(std::begin(values), std::end(values), img.pixels.begin());
  const Hdr h = parse_hdr(aam::image::encode_hdr(img));
  ASSERT_EQ(h.header.size(), 2u);
  EXPECT_EQ(h.header[0], "#?RADIANCE");
  EXPECT_EQ(h.header[1], "FORMAT=32-bit_rle_rgbe");
  ASSERT_EQ(h.width, 3);
  ASSERT_EQ(h.height, 2);
  // 1, 0.5, 0.25: mantissas 128, 64, 32 with exponent 1 (+128), exactly.
  EXPECT_EQ(h.rgbe[0], 128);
  EXPECT_EQ(h.rgbe[1], 64);
  EXPECT_EQ(h.rgbe[2], 32);
  EXPECT_EQ(h.rgbe[3], 129);
  // Black is all zero, a negative channel counts as 0.
  EXPECT_EQ(h.rgbe[4] + h.rgbe[5] + h.rgbe[6] + h.rgbe[7], 0);
  for (size_t p = 0; p < 6; ++p) {
    float largest = 0;
    for (int c = 0; c < 3; ++c)
      largest = std::max(largest, std::max(0.0f, values[3 * p + c]));
    for (int c = 0; c < 3; ++c) {
      const float v = std::max(0.0f, values[3 * p + c]);
      // Truncated 8-bit mantissas shared by the three channels.
      EXPECT_LE(h.value(p, c), v) << p << " " << c;
      EXPECT_GE(h.value(p, c), v - largest / 128) << p << " " << c;
    }
  }
  EXPECT_EQ(h.value(5, 0), 2.0f);
}

TEST(Hdr, GreyIsWrittenAsThreeEqualChannels) {
  Image img(2, 1, 2);
  img.pixels = {0.5f, 1.0f, 4.0f, 0.0f};
  const Hdr h = parse_hdr(aam::image::encode_hdr(img));
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(h.value(0, c), 0.5f);
    EXPECT_EQ(h.value(1, c), 4.0f);
  }
}

void put16(std::string& s, uint32_t v) {
  s += static_cast<char>(v & 255);
  s += static_cast<char>((v >> 8) & 255);
}
void put32(std::string& s, uint32_t v) {
  put16(s, v & 0xFFFF);
  put16(s, v >> 16);
}

/// A 24-bit BMP (BITMAPINFOHEADER, rows bottom-up, padded to 4 bytes) of
/// `w` x `h` pixels given top row first as RGB bytes; `claimed_w/h` are
/// what the header says.
std::string bmp(int w, int h, const std::vector<unsigned char>& rgb, int claimed_w, int claimed_h) {
  const int row = (3 * w + 3) / 4 * 4;
  std::string s = "BM";
  put32(s, 54 + row * h);
  put32(s, 0);
  put32(s, 54);
  put32(s, 40);
  put32(s, static_cast<uint32_t>(claimed_w));
  put32(s, static_cast<uint32_t>(claimed_h));
  put16(s, 1);
  put16(s, 24);
  put32(s, 0);
  put32(s, row * h);
  put32(s, 2835);
  put32(s, 2835);
  put32(s, 0);
  put32(s, 0);
  for (int y = h - 1; y >= 0; --y) {
    for (int x = 0; x < w; ++x) {
      const unsigned char* p = &rgb[3 * (y * w + x)];
      s += static_cast<char>(p[2]);
      s += static_cast<char>(p[1]);
      s += static_cast<char>(p[0]);
    }
    s.append(row - 3 * w, '\0');
  }
  return s;
}

void expect_pixels(const Image& img, const std::vector<unsigned char>& rgb) {
  ASSERT_EQ(img.channels, 3);
  ASSERT_EQ(img.pixels.size(), rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i)
    EXPECT_EQ(img.pixels[i], expected_linear(rgb[i])) << "value " << i;
}

TEST(Decode, HandMadeBmp) {
  // 3 x 2: red, green, blue / white, black, grey 128; the odd width pads rows.
  const std::vector<unsigned char> rgb = {255, 0,   0,   0, 255, 0, 0,   0,   255,
                                          255, 255, 255, 0, 0,   0, 128, 128, 128};
  Image img;
  aam::Status s = aam::image::decode(bmp(3, 2, rgb, 3, 2), "a.bmp", &img);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(img.width, 3);
  EXPECT_EQ(img.height, 2);
  expect_pixels(img, rgb);
}

TEST(Decode, HandMadeTga) {
  // Uncompressed true colour (type 2), 24 bits, BGR; one top-left origin
  // (descriptor bit 5) and one bottom-left (TGA's default).
  const std::vector<unsigned char> rgb = {10, 20, 30, 40, 50, 60, 70, 80, 90, 200, 150, 100};
  for (bool top_first : {true, false}) {
    SCOPED_TRACE(top_first);
    std::string s;
    s += '\0';         // id length
    s += '\0';         // no colour map
    s += '\2';         // uncompressed true colour
    s.append(5, '\0'); // colour map spec
    put16(s, 0);       // x origin
    put16(s, 0);       // y origin
    put16(s, 2);       // width
    put16(s, 2);       // height
    s += '\x18';       // 24 bits per pixel
    s += top_first ? '\x20' : '\0';
    for (int r = 0; r < 2; ++r) {
      const int y = top_first ? r : 1 - r;
      for (int x = 0; x < 2; ++x) {
        const unsigned char* p = &rgb[3 * (y * 2 + x)];
        s += static_cast<char>(p[2]);
        s += static_cast<char>(p[1]);
        s += static_cast<char>(p[0]);
      }
    }
    Image img;
    aam::Status st = aam::image::decode(s, "a.tga", &img);
    ASSERT_TRUE(st.ok()) << st.message;
    EXPECT_EQ(img.width, 2);
    EXPECT_EQ(img.height, 2);
    expect_pixels(img, rgb);
  }
}

TEST(Decode, JpgFromStbImageWrite) {
  // No JPG is written by hand: stb_image_write's encoder (in libstb.so)
  // makes one of a 16 x 16 two-colour picture, at quality 100.
  std::vector<unsigned char> rgb(16 * 16 * 3);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      unsigned char* p = &rgb[3 * (y * 16 + x)];
      p[0] = y < 8 ? 200 : 40, p[1] = y < 8 ? 120 : 90, p[2] = y < 8 ? 30 : 220;
    }
  std::string jpg;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), size);
  };
  ASSERT_NE(stbi_write_jpg_to_func(append, &jpg, 16, 16, 3, rgb.data(), 100), 0);
  Image img;
  aam::Status s = aam::image::decode(jpg, "a.jpg", &img);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(img.width, 16);
  ASSERT_EQ(img.height, 16);
  ASSERT_EQ(img.channels, 3);
  // Lossy, but close away from the colour edge (rows 2 and 13).
  for (int y : {2, 13})
    for (int x : {2, 13})
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(aam::image::encode_srgb8(img.at(x, y)[c]), rgb[3 * (y * 16 + x) + c], 4) << x << "," << y;
}

TEST(Decode, RefusesAHugeClaimedSizeBeforeAllocating) {
  // A 54-byte header claiming 100000 x 100000 pixels (30 GB of RGB).
  const std::string huge = bmp(1, 1, {1, 2, 3}, 100000, 100000);
  Image img(1, 1, 1);
  img.pixels[0] = 0.5f;
  aam::Status s = aam::image::decode(huge, "huge.bmp", &img);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code, aam::Status::Code::InvalidInput);
  EXPECT_EQ(s.message.rfind("huge.bmp: ", 0), 0u) << s.message;
  EXPECT_NE(s.message.find("100000x100000"), std::string::npos) << s.message;
  // Unchanged on failure.
  EXPECT_EQ(img.width, 1);
  EXPECT_EQ(img.pixels[0], 0.5f);

  // Within each side's limit, beyond the decoded-bytes limit: 16384 x
  // 16384 x 3 floats is 3 GB.
  s = aam::image::decode(bmp(1, 1, {1, 2, 3}, 16384, 16384), "big.bmp", &img);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message.find("512 MB"), std::string::npos) << s.message;
}

TEST(Decode, BadDataNamesTheFile) {
  Image img;
  for (const std::string& bytes : {std::string("hello, this is no image at all"), std::string(),
                                   std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16)}) {
    aam::Status s = aam::image::decode(bytes, "dir/x.png", &img);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.code, aam::Status::Code::InvalidInput);
    EXPECT_EQ(s.message.rfind("dir/x.png: ", 0), 0u) << s.message;
  }
  // A PNG cut short after its header: the size is known, the pixels not.
  const std::string png = aam::image::encode_png(test_image(32, 32, 3), 1.0);
  aam::Status s = aam::image::decode(png.substr(0, png.size() / 2), "cut.png", &img);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message.rfind("cut.png: ", 0), 0u) << s.message;
  // Formats stb_image knows but textures are not read as.
  s = aam::image::decode("GIF89a\x01\x00\x01\x00", "a.gif", &img);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message.find("GIF"), std::string::npos) << s.message;
}

} // namespace
