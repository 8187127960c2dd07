// `aamopt render`: the real binary on small documents written here; the
// pictures are decoded (aam_image) and their pixels compared with values
// computed from the documented head light, in sRGB bytes.
#include "cli_run.h"
#include "test_paths.h"

#include <aam/aamio.h>
#include <aam/image/image.h>

#include "srgb_reference.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sys/stat.h>

using namespace aam::testing;

namespace {

constexpr int kDeadlineMs = 20000;
const std::vector<std::string> kCoreOnly = {"AAMOPT_PLUGIN_PATH="};

double to_srgb(double v) {
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}
double to_linear(double s) {
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}
int byte_of(double linear) {
  return static_cast<int>(std::floor(255.0 * to_srgb(linear) + 0.5));
}

using aam::testing::Rgb;

/// The default background, 0.25, 0.25, 0.28 in sRGB.
const Rgb kBackground{64, 64, 71};

/// With AAM_KEEP_RENDERS=DIR, the picture is also copied to DIR/NAME (to
/// look at).
void keep(const std::string& path, const std::string& name) {
  const char* dir = std::getenv("AAM_KEEP_RENDERS");
  if (dir && *dir) write_file(std::string(dir) + "/cli_" + name, read_file(path));
}

aam::image::Image load_png(const std::string& path) {
  aam::image::Image img;
  const std::string bytes = read_file(path);
  aam::Status s = aam::image::decode(bytes, path, &img);
  EXPECT_TRUE(s.ok()) << s.message;
  return img;
}

Rgb pixel(const aam::image::Image& img, int x, int y) {
  const float* p = img.at(x, y);
  return {aam::image::encode_srgb8(p[0]), aam::image::encode_srgb8(p[1]), aam::image::encode_srgb8(p[2])};
}

aam::Material material(aam::Color di, const std::string& tx, const std::string& ts) {
  aam::Material m;
  m.name = "quad material";
  m.class_name = "Standard";
  m.diffuse = di;
  m.primary.flag = tx.empty() ? aam::Flag::No : aam::Flag::Yes;
  if (!tx.empty()) m.primary.texture.file = tx;
  m.secondary.flag = ts.empty() ? aam::Flag::No : aam::Flag::Yes;
  if (!ts.empty()) {
    m.secondary.texture.file = ts;
    m.secondary.texture.channel = 5;
  }
  return m;
}

/// AAM text of a unit quad in the XZ plane (facing the front view, -Y)
/// with Di 0.8 0.4 0.2 and the texture files named (UVs 0..1 over it).
std::string quad_aam(const std::string& tx = "", const std::string& ts = "") {
  aam::Document doc;
  doc.materials.push_back(material({0.8f, 0.4f, 0.2f}, tx, ts));
  aam::Object o;
  o.name = "Quad";
  o.material_id = 0;
  o.positions = {{-0.5f, 0, -0.5f}, {0.5f, 0, -0.5f}, {0.5f, 0, 0.5f}, {-0.5f, 0, 0.5f}};
  o.tex_coords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  aam::Group g;
  g.triangles = {{{0, 1, 2}, 1}, {{0, 2, 3}, 1}};
  const int streams = (tx.empty() ? 0 : 1) + (ts.empty() ? 0 : 1);
  for (int k = 0; k < streams; ++k)
    g.tex[k] = {{0, 1, 2}, {0, 2, 3}};
  o.groups.push_back(g);
  doc.objects.push_back(o);
  return aam::write_string(doc);
}

/// A quad folded along x = 0 (a ridge towards the camera), smoothing mask
/// `mask` on both triangles pairs, no material.
std::string ridge_aam(uint32_t mask) {
  aam::Document doc;
  aam::Object o;
  o.name = "Ridge";
  o.positions = {{-0.5f, 0.4f, -0.5f}, {0, 0, -0.5f},       {0, 0, 0.5f},
                 {-0.5f, 0.4f, 0.5f},  {0.5f, 0.4f, -0.5f}, {0.5f, 0.4f, 0.5f}};
  aam::Group g;
  g.triangles = {{{0, 1, 2}, mask}, {{0, 2, 3}, mask}, {{1, 4, 5}, mask}, {{1, 5, 2}, mask}};
  o.groups.push_back(g);
  doc.objects.push_back(o);
  return aam::write_string(doc);
}

Rgb solid(int v) {
  return {v, v, v};
}

TEST(CliRender, QuadInItsColourWithTheBackgroundAround) {
  TempDir dir;
  write_file(dir / "q.aam", quad_aam());
  const Outcome r =
      run({"render", dir / "q.aam", "-o", dir / "q.png", "--view", "0,0"}, kCoreOnly, kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(r.out,
            dir / "q.aam" + " -> " + dir / "q.png" + " (PNG 800x600, view 0,0): 1 object, 2 triangles\n");
  EXPECT_EQ(r.err, "");
  keep(dir / "q.png", "quad.png");
  const aam::image::Image img = load_png(dir / "q.png");
  ASSERT_EQ(img.width, 800);
  ASSERT_EQ(img.height, 600);
  // Facing the head light: n.l = 1, the colour itself.
  EXPECT_EQ(pixel(img, 400, 300), (Rgb{204, 102, 51}));
  EXPECT_EQ(pixel(img, 0, 0), kBackground);
  EXPECT_EQ(pixel(img, 799, 599), kBackground);
  // The same bytes again.
  ASSERT_EQ(
      run({"render", dir / "q.aam", "-o", dir / "q2.png", "--view", "0,0", "-q"}, kCoreOnly, kDeadlineMs)
          .code,
      0);
  EXPECT_EQ(read_file(dir / "q.png"), read_file(dir / "q2.png"));
}

TEST(CliRender, TextureAndLightingMap) {
  TempDir dir;
  // A texture of one colour, and a grey lighting map.
  aam::image::Image tex(4, 4, 3), light(4, 4, 1);
  for (size_t i = 0; i < tex.pixels.size(); i += 3) {
    tex.pixels[i] = aam::image::decode_srgb8(40);
    tex.pixels[i + 1] = aam::image::decode_srgb8(180);
    tex.pixels[i + 2] = aam::image::decode_srgb8(220);
  }
  std::fill(light.pixels.begin(), light.pixels.end(), aam::image::decode_srgb8(160));
  write_file(dir / "tex.png", aam::image::encode_png(tex, 1.0));
  write_file(dir / "light.png", aam::image::encode_png(light, 1.0));
  write_file(dir / "q.aam", quad_aam("TEX.png", "maps\\..\\light.png"));
  auto centre = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"render", dir / "q.aam", "-o",     dir / "q.png",
                                     "--view", "0,0",         "--size", "80x60"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Outcome r = run(args, kCoreOnly, kDeadlineMs);
    EXPECT_EQ(r.code, 0) << describe(r);
    return pixel(load_png(dir / "q.png"), 40, 30);
  };
  const double l = to_linear(160 / 255.0);
  EXPECT_EQ(centre({}), (Rgb{byte_of(to_linear(40 / 255.0) * l), byte_of(to_linear(180 / 255.0) * l),
                             byte_of(to_linear(220 / 255.0) * l)}));
  EXPECT_EQ(centre({"--no-lightmap"}), (Rgb{40, 180, 220}));
  EXPECT_EQ(centre({"--lightmap-only"}), solid(160));
  const Outcome r = run({"render", dir / "q.aam", "-o", dir / "q.png"}, kCoreOnly, kDeadlineMs);
  EXPECT_NE(r.out.find("1 texture, 1 lighting map"), std::string::npos) << describe(r);
}

TEST(CliRender, MissingTextureIsANoteAndExitZero) {
  TempDir dir;
  write_file(dir / "q.aam", quad_aam("missing.png"));
  const Outcome r =
      run({"render", dir / "q.aam", "-o", dir / "q.png", "--view", "0,0"}, kCoreOnly, kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("q.aam:"), std::string::npos) << r.err;
  EXPECT_NE(
      r.err.find(": note: texture file 'missing.png' (Mat# 0 Tx) not found next to the file; drawn with "
                 "the material's colour"),
      std::string::npos)
      << r.err;
  EXPECT_EQ(pixel(load_png(dir / "q.png"), 400, 300), (Rgb{204, 102, 51}));
  // -q: nothing at all.
  const Outcome quiet = run({"render", dir / "q.aam", "-o", dir / "q.png", "-q"}, kCoreOnly, kDeadlineMs);
  EXPECT_EQ(quiet.code, 0);
  EXPECT_EQ(quiet.out + quiet.err, "");
  // A file that is there but no image: a note too.
  write_file(dir / "missing.png", "GIF89a this is not what it says");
  const Outcome bad = run({"render", dir / "q.aam", "-o", dir / "q.png"}, kCoreOnly, kDeadlineMs);
  EXPECT_EQ(bad.code, 0);
  EXPECT_NE(bad.err.find("note: texture file 'missing.png' (Mat# 0 Tx) cannot be used: "), std::string::npos)
      << bad.err;
}

TEST(CliRender, AFifoAsOutIsRefused) {
  TempDir dir;
  write_file(dir / "q.aam", quad_aam());
  ASSERT_EQ(::mkfifo((dir / "out.png").c_str(), 0644), 0) << std::strerror(errno);
  const Outcome r = run({"render", dir / "q.aam", "-o", dir / "out.png"}, kCoreOnly, kDeadlineMs);
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.code, 3) << describe(r);
  EXPECT_NE(r.err.find("out.png"), std::string::npos) << r.err;
  struct stat st {};
  ASSERT_EQ(::lstat((dir / "out.png").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST(CliRender, SizeAndView) {
  TempDir dir;
  write_file(dir / "q.aam", quad_aam());
  Outcome r = run({"render", dir / "q.aam", "-o", dir / "q.png", "--size", "64X48", "--view", "180,0"},
                  kCoreOnly, kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  aam::image::Image img = load_png(dir / "q.png");
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48);
  // From behind: the other side, lit alike.
  EXPECT_EQ(pixel(img, 32, 24), (Rgb{204, 102, 51}));
  // From straight above the quad is edge-on: background only.
  r = run({"render", dir / "q.aam", "-o", dir / "q.png", "--size", "64x48", "--view=-30,90"}, kCoreOnly,
          kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  img = load_png(dir / "q.png");
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x)
      ASSERT_EQ(pixel(img, x, y), kBackground) << x << "," << y;
  // --up y: the quad lies flat, seen from the front edge-on too.
  r = run({"render", dir / "q.aam", "-o", dir / "q.png", "--size", "64x48", "--view", "0,0", "--up", "Y"},
          kCoreOnly, kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(pixel(load_png(dir / "q.png"), 32, 24), kBackground);
  // The background colour.
  r = run({"render", dir / "q.aam", "-o", dir / "q.png", "--size", "8x8", "--background", "1,0.5,0"},
          kCoreOnly, kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(pixel(load_png(dir / "q.png"), 0, 0), (Rgb{255, 128, 0}));
}

TEST(CliRender, SmoothingGroupsGiveTheNormals) {
  // Flat faces (mask 0) are one colour each; one smoothing group shades
  // across them, the ridge's normal being the average of both sides.
  TempDir dir;
  write_file(dir / "flat.aam", ridge_aam(0));
  write_file(dir / "smooth.aam", ridge_aam(1));
  for (const char* name : {"flat", "smooth"}) {
    const Outcome r = run({"render", dir / (std::string(name) + ".aam"), "-o",
                           dir / (std::string(name) + ".png"), "--view", "0,0"},
                          kCoreOnly, kDeadlineMs);
    ASSERT_EQ(r.code, 0) << describe(r);
  }
  keep(dir / "flat.png", "ridge_flat.png");
  keep(dir / "smooth.png", "ridge_smooth.png");
  const aam::image::Image flat = load_png(dir / "flat.png"), smooth = load_png(dir / "smooth.png");
  EXPECT_EQ(pixel(flat, 200, 300), pixel(flat, 390, 300));
  EXPECT_NE(pixel(smooth, 200, 300), pixel(smooth, 390, 300));
  // Beside the ridge the smooth normal faces the camera: brighter.
  EXPECT_GT(pixel(smooth, 398, 300).r, pixel(flat, 398, 300).r);
}

TEST(CliRender, HdrAndOtherInputFormats) {
  TempDir dir;
  write_file(dir / "q.aam", quad_aam());
  Outcome r = run({"render", dir / "q.aam", "-o", dir / "q.HDR", "--size", "16x12"}, kCoreOnly, kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(read_file(dir / "q.HDR").rfind("#?RADIANCE\n", 0), 0u);
  EXPECT_NE(r.out.find("(HDR 16x12"), std::string::npos) << r.out;
  // Any input aamopt reads: an OBJ quad, no material (grey).
  write_file(dir / "q.obj", "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nf 1 2 3 4\n");
  r = run({"render", dir / "q.obj", "-o", dir / "o.png", "--view", "0,0", "--size", "40x30"}, kCoreOnly,
          kDeadlineMs);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(pixel(load_png(dir / "o.png"), 20, 15), solid(byte_of(to_linear(0.75))));
}

TEST(CliRender, UsageErrors) {
  TempDir dir;
  write_file(dir / "q.aam", quad_aam());
  const std::string in = dir / "q.aam", out = dir / "q.png";
  const std::vector<std::vector<std::string>> cases = {{"--size", "0x10"},
                                                       {"--size", "10"},
                                                       {"--size", "20000x10"},
                                                       {"--size", "8000x8000x"},
                                                       {"--size", "16384x16384"},
                                                       {"--view", "1"},
                                                       {"--view", "0,91"},
                                                       {"--view", "a,b"},
                                                       {"--view", "0,nan"},
                                                       {"--background", "2,0,0"},
                                                       {"--background", "1,1"},
                                                       {"--up", "x"},
                                                       {"--no-lightmap", "--lightmap-only"}};
  for (const auto& extra : cases) {
    std::vector<std::string> args = {"render", in, "-o", out};
    args.insert(args.end(), extra.begin(), extra.end());
    const Outcome r = run(args, kCoreOnly, kDeadlineMs);
    EXPECT_EQ(r.code, 2) << extra[0] << " " << extra.back() << ": " << describe(r);
  }
  EXPECT_EQ(run({"render", in, "-o", dir / "q.jpg"}, kCoreOnly, kDeadlineMs).code, 2);
  EXPECT_EQ(run({"render", in, "-o", in}, kCoreOnly, kDeadlineMs).code, 2);
  EXPECT_EQ(run({"render", in}, kCoreOnly, kDeadlineMs).code, 2);
  EXPECT_EQ(read_file(in), quad_aam());
  // Invalid input is 1, a missing one 3; nothing is written.
  write_file(dir / "bad.aam", "AAM_MESH\nMATERIALS\nMatCount: x\n");
  EXPECT_EQ(run({"render", dir / "bad.aam", "-o", out}, kCoreOnly, kDeadlineMs).code, 1);
  EXPECT_EQ(run({"render", dir / "absent.aam", "-o", out}, kCoreOnly, kDeadlineMs).code, 3);
  EXPECT_FALSE(std::filesystem::exists(out));
}

} // namespace
