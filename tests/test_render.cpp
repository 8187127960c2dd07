// aam_render: what a picture shows (colour, head light, textures, lighting
// maps, depth, framing, views, sub-materials, normals), notes for textures
// that cannot be used, and the same pixels for any number of threads.
//
// Expected values are computed here from the documented formulas (sRGB in
// double), and each is checked to lie well away from a rounding boundary,
// so that float shading cannot round it the other way.
//
// With AAM_KEEP_RENDERS=DIR every picture is also written to DIR/NAME.png,
// to look at.
#include <aam/aamio.h>
#include <aam/image/image.h>
#include <aam/render/render.h>

#include "cli_run.h"
#include "generators.h"
#include "normals.h"

#include "srgb_reference.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using aam::Color;
using aam::Document;
using aam::Material;
using aam::Object;
using aam::Vec3;
using aam::image::Image;
using aam::render::RenderOptions;
using aam::render::RenderReport;

constexpr double kPi = 3.14159265358979323846;

using aam::testing::Rgb;
using aam::testing::to_linear;
using aam::testing::to_srgb;

/// The byte of a linear value, failing the test when it is within 0.05 of
/// a rounding boundary (float shading could then round it the other way).
int byte_of(double linear) {
  const double x = 255.0 * to_srgb(linear);
  const double frac = x - std::floor(x);
  EXPECT_GT(std::abs(frac - 0.5), 0.05) << "expected value too close to a rounding boundary: " << x;
  return static_cast<int>(std::floor(x + 0.5));
}

/// What the documented head light gives a material colour (sRGB) at n.l.
int head_lit(float srgb, double ndl) {
  EXPECT_EQ(aam::render::kAmbient, 0.1f);
  return byte_of(to_linear(srgb) * (0.1 + 0.9 * std::max(0.0, ndl)));
}

Rgb pixel(const Image& img, int x, int y) {
  const float* p = img.at(x, y);
  return {aam::image::encode_srgb8(p[0]), aam::image::encode_srgb8(p[1]), aam::image::encode_srgb8(p[2])};
}
Rgb lit(const Color& c, double ndl) {
  return {head_lit(c.r, ndl), head_lit(c.g, ndl), head_lit(c.b, ndl)};
}
Rgb background(const RenderOptions& o) {
  return {byte_of(to_linear(o.background.r)), byte_of(to_linear(o.background.g)),
          byte_of(to_linear(o.background.b))};
}

Material material(int id, Color di, const std::string& tx = "", const std::string& ts = "") {
  Material m;
  m.id = id;
  m.name = "m" + std::to_string(id);
  m.class_name = "Standard";
  m.diffuse = di;
  if (!tx.empty()) {
    m.primary.flag = aam::Flag::Yes;
    m.primary.texture.file = tx;
  } else {
    m.primary.flag = aam::Flag::No;
  }
  if (!ts.empty()) {
    m.secondary.flag = aam::Flag::Yes;
    m.secondary.texture.file = ts;
    m.secondary.texture.channel = 5;
  } else {
    m.secondary.flag = aam::Flag::No;
  }
  return m;
}

Vec3 add(Vec3 a, Vec3 b, float s = 1) {
  return {a.x + s * b.x, a.y + s * b.y, a.z + s * b.z};
}

/// A quad c +- a +- b (two triangles) with UVs (0,0) at c - a - b to (1,1)
/// at c + a + b, in `streams` TI: streams equal to its I: lines.
Object quad(Vec3 c, Vec3 a, Vec3 b, int32_t material_id, int streams, int32_t group_id = 0) {
  Object o;
  o.name = "quad";
  o.material_id = material_id;
  o.positions = {add(add(c, a, -1), b, -1), add(add(c, a), b, -1), add(add(c, a), b), add(add(c, a, -1), b)};
  o.tex_coords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  aam::Group g;
  g.id = group_id;
  g.triangles = {{{0, 1, 2}, 1}, {{0, 2, 3}, 1}};
  for (int k = 0; k < streams; ++k)
    g.tex[k] = {{0, 1, 2}, {0, 2, 3}};
  o.groups.push_back(g);
  return o;
}

/// An axis-aligned box from `lo` to `hi`, 12 triangles, no normals (flat).
Object box(Vec3 lo, Vec3 hi, int32_t material_id) {
  Object o;
  o.name = "box";
  o.material_id = material_id;
  for (int i = 0; i < 8; ++i)
    o.positions.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  aam::Group g;
  const uint32_t faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces) {
    g.triangles.push_back({{f[0], f[1], f[2]}, 0});
    g.triangles.push_back({{f[0], f[2], f[3]}, 0});
  }
  o.groups.push_back(g);
  return o;
}

Document document(std::vector<Material> materials, std::vector<Object> objects) {
  Document doc;
  doc.materials = std::move(materials);
  for (size_t i = 0; i < objects.size(); ++i)
    objects[i].id = static_cast<int32_t>(i);
  doc.objects = std::move(objects);
  return doc;
}

void keep(const std::string& name, const Image& img) {
  const char* dir = std::getenv("AAM_KEEP_RENDERS");
  if (!dir || !*dir) return;
  aam::Status s =
      aam::write_bytes_atomic(std::string(dir) + "/" + name + ".png", aam::image::encode_png(img, 1));
  EXPECT_TRUE(s.ok()) << s.message;
}

Image draw(const Document& doc, const RenderOptions& o, RenderReport* report = nullptr,
           const std::string& name = "") {
  Image img;
  aam::Status s = aam::render::render(doc, o, &img, report);
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(img.width, o.width);
  EXPECT_EQ(img.height, o.height);
  EXPECT_EQ(img.channels, 3);
  if (!name.empty() && s.ok()) keep(name, img);
  return img;
}

RenderOptions front_view() {
  RenderOptions o;
  o.azimuth = 0;
  o.elevation = 0;
  return o;
}

const Color kOrange{0.8f, 0.4f, 0.2f};
const Color kTeal{0.2f, 0.6f, 0.6f};

/// A unit quad in the XZ plane at y = 0: facing the front view (-Y).
Document front_quad(Color di) {
  return document({material(0, di)}, {quad({0, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, 0, 0)});
}

TEST(Render, FacingQuadShowsItsColourAndTheBackgroundAtTheCorners) {
  const RenderOptions o = front_view();
  const Image img = draw(front_quad(kOrange), o, nullptr, "facing_quad");
  // n.l = 1: the colour itself.
  EXPECT_EQ(pixel(img, 400, 300), lit(kOrange, 1.0));
  EXPECT_EQ(pixel(img, 400, 300), (Rgb{204, 102, 51}));
  for (auto [x, y] : {std::pair{0, 0}, {799, 0}, {0, 599}, {799, 599}})
    EXPECT_EQ(pixel(img, x, y), background(o)) << x << "," << y;
}

TEST(Render, QuadFacingTheDefaultView) {
  // The default view (30, 25), and a quad across it, spanned by the
  // camera's right and up vectors as RenderOptions documents them.
  const RenderOptions o;
  const double az = o.azimuth * kPi / 180, el = o.elevation * kPi / 180;
  const double r[3] = {std::cos(az), std::sin(az), 0};
  const double f[3] = {-std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), -std::sin(el)};
  const double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
  const Vec3 right{float(0.5 * r[0]), float(0.5 * r[1]), float(0.5 * r[2])};
  const Vec3 up{float(0.5 * u[0]), float(0.5 * u[1]), float(0.5 * u[2])};
  const Document doc = document({material(0, kOrange)}, {quad({1, 2, 3}, right, up, 0, 0)});
  const Image img = draw(doc, o, nullptr, "default_view_quad");
  EXPECT_EQ(pixel(img, 400, 300), lit(kOrange, 1.0));
  EXPECT_EQ(pixel(img, 0, 0), background(o));
  EXPECT_EQ(pixel(img, 799, 599), background(o));
}

TEST(Render, TiltedQuadFollowsTheHeadLight) {
  // Turned 60 degrees about Z: n.l = cos 60 = 0.5, so 0.1 + 0.9 * 0.5.
  const float c = static_cast<float>(std::cos(kPi / 3)), s = static_cast<float>(std::sin(kPi / 3));
  const Color grey{0.6f, 0.6f, 0.6f};
  const Document doc =
      document({material(0, grey)}, {quad({0, 0, 0}, {0.5f * c, 0.5f * s, 0}, {0, 0, 0.5f}, 0, 0)});
  const Image img = draw(doc, front_view(), nullptr, "tilted_quad");
  EXPECT_EQ(pixel(img, 400, 300), lit(grey, 0.5));
}

TEST(Render, FramingFillsNinetyPercentOfTheHeightCentred) {
  // The unit quad is 1 x 1 in a 4:3 picture: its height binds, 5 % margins.
  const Image img = draw(front_quad(kOrange), front_view());
  const Rgb quad_colour = lit(kOrange, 1.0);
  EXPECT_NE(pixel(img, 400, 28), quad_colour);
  EXPECT_EQ(pixel(img, 400, 31), quad_colour);
  EXPECT_EQ(pixel(img, 400, 568), quad_colour);
  EXPECT_NE(pixel(img, 400, 571), quad_colour);
  // 540 pixels wide too, centred: columns 130 .. 669.
  EXPECT_NE(pixel(img, 128, 300), quad_colour);
  EXPECT_EQ(pixel(img, 131, 300), quad_colour);
  EXPECT_EQ(pixel(img, 668, 300), quad_colour);
  EXPECT_NE(pixel(img, 671, 300), quad_colour);
}

/// An 8 x 8 RGB texture (top row first): the top-left 4 x 4 quadrant
/// `corner`, the centre 2 x 2 texels `centre`, the rest `rest` (bytes).
std::string texture_png(Rgb corner, Rgb centre, Rgb rest) {
  Image t(8, 8, 3);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const Rgb c = (x == 3 || x == 4) && (y == 3 || y == 4) ? centre : x < 4 && y < 4 ? corner : rest;
      float* p = t.at(x, y);
      p[0] = aam::image::decode_srgb8(static_cast<unsigned char>(c.r));
      p[1] = aam::image::decode_srgb8(static_cast<unsigned char>(c.g));
      p[2] = aam::image::decode_srgb8(static_cast<unsigned char>(c.b));
    }
  return aam::image::encode_png(t, 1.0);
}

TEST(Render, TexturedQuadShowsTheTexture) {
  aam::testing::TempDir dir;
  const Rgb corner{30, 160, 40}, centre{200, 30, 90}, rest{20, 20, 220};
  aam::testing::write_file(dir / "tex.png", texture_png(corner, centre, rest));
  const Document doc =
      document({material(0, kOrange, "TEX.PNG")}, {quad({0, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, 0, 1)});
  RenderOptions o = front_view();
  o.texture_directory = dir.str();
  RenderReport report;
  const Image img = draw(doc, o, &report, "textured_quad");
  EXPECT_TRUE(report.notes.empty());
  EXPECT_EQ(report.textures, 1u);
  // UV (0.5, 0.5) is between the centre texels; the head light gives n.l = 1.
  EXPECT_EQ(pixel(img, 400, 300), centre);
  // UV (0.25, 0.75), the upper left of the quad: v = 0 is the texture's
  // bottom row, so this is its top-left quadrant.
  EXPECT_EQ(pixel(img, 400 - 135, 300 - 135), corner);
  EXPECT_EQ(pixel(img, 400 + 135, 300 + 135), rest);
}

TEST(Render, LightingMapMultipliesTheColour) {
  aam::testing::TempDir dir;
  const int grey = 128;
  Image lm(4, 4, 1);
  std::fill(lm.pixels.begin(), lm.pixels.end(), aam::image::decode_srgb8(grey));
  aam::testing::write_file(dir / "light.png", aam::image::encode_png(lm, 1.0));
  // Tx: N, TS: Y: the single TI: stream addresses the lighting map.
  const Document doc =
      document({material(0, kTeal, "", "light.png")}, {quad({0, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, 0, 1)});
  RenderOptions o = front_view();
  o.texture_directory = dir.str();
  RenderReport report;
  const double g = to_linear(grey / 255.0);
  Image img = draw(doc, o, &report, "lightmap_quad");
  EXPECT_EQ(report.lighting_maps, 1u);
  EXPECT_EQ(pixel(img, 400, 300), (Rgb{byte_of(to_linear(kTeal.r) * g), byte_of(to_linear(kTeal.g) * g),
                                       byte_of(to_linear(kTeal.b) * g)}));

  o.lightmap = aam::render::Lightmap::Only;
  img = draw(doc, o, &report, "lightmap_only_quad");
  EXPECT_EQ(pixel(img, 400, 300), (Rgb{grey, grey, grey}));

  o.lightmap = aam::render::Lightmap::Off;
  img = draw(doc, o, &report);
  EXPECT_EQ(report.lighting_maps, 0u);
  EXPECT_EQ(pixel(img, 400, 300), lit(kTeal, 1.0));
}

TEST(Render, TextureTimesLightingMap) {
  aam::testing::TempDir dir;
  const Rgb tex{200, 200, 100};
  aam::testing::write_file(dir / "t.png", texture_png(tex, tex, tex));
  Image lm(2, 2, 3);
  for (size_t i = 0; i < lm.pixels.size(); i += 3) {
    lm.pixels[i] = aam::image::decode_srgb8(255);
    lm.pixels[i + 1] = aam::image::decode_srgb8(100);
    lm.pixels[i + 2] = aam::image::decode_srgb8(160);
  }
  aam::testing::write_file(dir / "l.png", aam::image::encode_png(lm, 1.0));
  const Document doc =
      document({material(0, kTeal, "t.png", "l.png")}, {quad({0, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, 0, 2)});
  RenderOptions o = front_view();
  o.texture_directory = dir.str();
  const Image img = draw(doc, o);
  auto product = [](int a, int b) { return byte_of(to_linear(a / 255.0) * to_linear(b / 255.0)); };
  EXPECT_EQ(pixel(img, 400, 300), (Rgb{product(200, 255), product(200, 100), product(100, 160)}));
}

TEST(Render, TextureThatCannotBeUsedIsANoteAndTheColourIsDrawn) {
  aam::testing::TempDir dir;
  aam::testing::write_file(dir / "broken.png", "not an image");
  // A FIFO is no texture file (find_texture looks for regular files): never
  // opened, never waited on.
  ASSERT_EQ(::mkfifo((dir / "fifo.png").c_str(), 0644), 0);
  // Two materials name the missing file: one note for it.
  std::vector<Material> materials = {material(0, kOrange, "missing.jpg"), material(1, kTeal, "missing.jpg"),
                                     material(2, kTeal, "broken.png", "fifo.png")};
  materials[0].primary.texture.file_position = {17, 3, 100};
  materials[1].primary.texture.file_position = {40, 3, 400};
  materials[2].primary.texture.file_position = {60, 3, 600};
  materials[2].secondary.texture.file_position = {70, 3, 700};
  const Document doc = document(std::move(materials), {quad({0, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, 0, 1),
                                                       quad({2, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, 1, 1),
                                                       quad({4, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, 2, 2)});
  RenderOptions o = front_view();
  o.texture_directory = dir.str();
  RenderReport report;
  const Image img = draw(doc, o, &report, "missing_texture");
  ASSERT_EQ(report.notes.size(), 3u);
  EXPECT_EQ(report.notes[0].file, "missing.jpg");
  EXPECT_EQ(report.notes[0].material, "Mat# 0");
  EXPECT_EQ(report.notes[0].layer, 0);
  EXPECT_EQ(report.notes[0].position.line, 17u);
  EXPECT_EQ(report.notes[0].problem.rfind("not found", 0), 0u) << report.notes[0].problem;
  EXPECT_EQ(report.notes[1].file, "broken.png");
  EXPECT_NE(report.notes[1].problem.find("broken.png: "), std::string::npos) << report.notes[1].problem;
  EXPECT_EQ(report.notes[2].file, "fifo.png");
  EXPECT_EQ(report.notes[2].layer, 1);
  EXPECT_EQ(report.notes[2].problem.rfind("not found", 0), 0u) << report.notes[2].problem;
  EXPECT_EQ(report.textures, 0u);
  // The middle quad (x = 2) is at the picture's centre, in its colour.
  EXPECT_EQ(pixel(img, 400, 300), lit(kTeal, 1.0));
}

TEST(Render, BoxInFrontHidesThePlane) {
  const Color plane_colour{0.32f, 0.32f, 0.92f}, box_colour{0.88f, 0.68f, 0.12f};
  // A wall at y = 2 behind a box around the origin, seen from the front;
  // in both orders in the document.
  for (bool box_first : {false, true}) {
    SCOPED_TRACE(box_first);
    std::vector<Object> objects = {quad({0, 2, 0}, {2, 0, 0}, {0, 0, 2}, 0, 0),
                                   box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}, 1)};
    if (box_first) std::swap(objects[0], objects[1]);
    const Document doc = document({material(0, plane_colour), material(1, box_colour)}, std::move(objects));
    const Image img = draw(doc, front_view(), nullptr, box_first ? "box_and_wall_2" : "box_and_wall");
    EXPECT_EQ(pixel(img, 400, 300), lit(box_colour, 1.0));
    EXPECT_EQ(pixel(img, 400, 150), lit(plane_colour, 1.0));
    EXPECT_EQ(pixel(img, 250, 300), lit(plane_colour, 1.0));
  }
  // From the top: the box's top face over the floor.
  const Document doc =
      document({material(0, plane_colour), material(1, box_colour)},
               {quad({0, 0, 0}, {2, 0, 0}, {0, 2, 0}, 0, 0), box({-0.5f, -0.5f, 0}, {0.5f, 0.5f, 1}, 1)});
  RenderOptions top;
  top.elevation = 90;
  const Image img = draw(doc, top, nullptr, "box_on_floor_top");
  EXPECT_EQ(pixel(img, 400, 300), lit(box_colour, 1.0));
  EXPECT_EQ(pixel(img, 400, 150), lit(plane_colour, 1.0));
}

TEST(Render, SizeAndView) {
  RenderOptions o = front_view();
  o.width = 64;
  o.height = 32;
  Image img = draw(front_quad(kOrange), o);
  EXPECT_EQ(pixel(img, 32, 16), lit(kOrange, 1.0));
  // From behind: the other side, lit the same.
  o.azimuth = 180;
  img = draw(front_quad(kOrange), o);
  EXPECT_EQ(pixel(img, 32, 16), lit(kOrange, 1.0));
  // From above the quad is edge-on: nothing but background.
  o.elevation = 90;
  img = draw(front_quad(kOrange), o);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x)
      ASSERT_EQ(pixel(img, x, y), background(o)) << x << "," << y;
  // Azimuth 90 looks from +X: a quad facing +X shows, one facing -Y does not.
  o.azimuth = 90;
  o.elevation = 0;
  const Document side = document({material(0, kOrange)}, {quad({0, 0, 0}, {0, 0.5f, 0}, {0, 0, 0.5f}, 0, 0)});
  EXPECT_EQ(pixel(draw(side, o), 32, 16), lit(kOrange, 1.0));
}

TEST(Render, UpAxisY) {
  // A quad in the XY plane faces +Z, the front of a Y-up view.
  const Document doc = document({material(0, kOrange)}, {quad({0, 0, 0}, {0.5f, 0, 0}, {0, 0.5f, 0}, 0, 0)});
  RenderOptions o = front_view();
  o.up = aam::render::UpAxis::Y;
  const Image img = draw(doc, o);
  EXPECT_EQ(pixel(img, 400, 300), lit(kOrange, 1.0));
  o.up = aam::render::UpAxis::Z; // edge-on from the Z-up front
  EXPECT_EQ(pixel(draw(doc, o), 400, 300), background(o));
}

TEST(Render, MultiMaterialPicksTheSubMaterialByGroupId) {
  Material multi;
  multi.id = 0;
  multi.class_name = "Multi";
  multi.sub_materials = std::vector<Material>{material(0, kOrange), material(1, kTeal)};
  // Group 3 wraps to sub-material 1 (3 mod 2).
  Object o = quad({-0.5f, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, 0, 0, 0);
  Object right = quad({0.5f, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, 0, 0, 3);
  const uint32_t base = static_cast<uint32_t>(o.positions.size());
  o.positions.insert(o.positions.end(), right.positions.begin(), right.positions.end());
  for (aam::Triangle& t : right.groups[0].triangles)
    for (uint32_t& i : t.v)
      i += base;
  o.groups.push_back(right.groups[0]);
  const Image img = draw(document({multi}, {o}), front_view(), nullptr, "multi_material");
  EXPECT_EQ(pixel(img, 300, 300), lit(kOrange, 1.0));
  EXPECT_EQ(pixel(img, 500, 300), lit(kTeal, 1.0));
  // Without a material: grey.
  const Image none = draw(document({}, {quad({0, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, -1, 0)}), front_view());
  const float g = aam::render::kDefaultGrey;
  EXPECT_EQ(pixel(none, 400, 300), lit(Color{g, g, g}, 1.0));
}

TEST(Render, RenderNormalsAreInterpolated) {
  // A quad facing the front view whose render normals all lean 60 degrees
  // away: the head light sees n.l = 0.5, not the face's 1. Without them
  // the face is flat (reported).
  Document doc = front_quad(kOrange);
  Object& o = doc.objects[0];
  const float c = static_cast<float>(std::cos(kPi / 3)), s = static_cast<float>(std::sin(kPi / 3));
  o.normals = {{s, -c, 0}, {-s, -c, 0}};
  o.groups[0].normal_indices = {{0, 0, 0}, {0, 0, 0}};
  RenderReport report;
  Image img = draw(doc, front_view(), &report);
  EXPECT_EQ(report.flat_groups, 0u);
  EXPECT_EQ(pixel(img, 400, 300), lit(kOrange, 0.5));
  // Half the corners lean left, half right: at the middle of the shared
  // edge the normal is their average, straight at the camera.
  o.groups[0].normal_indices = {{0, 1, 1}, {0, 1, 0}}; // corners 0,1,2 / 0,2,3; corners 0 and 2 meet mid-way
  img = draw(doc, front_view(), &report);
  EXPECT_EQ(pixel(img, 400, 300), lit(kOrange, 1.0));
  o.groups[0].normal_indices.clear();
  draw(doc, front_view(), &report);
  EXPECT_EQ(report.flat_groups, 1u);
}

TEST(Render, SameBytesForOneAndTwoThreads) {
  // A generated height field, coplanar duplicate quads of different
  // colours (exact ties for the closest hit), supersampled.
  Document doc = aam::testing::make_large_mesh(20000, 7);
  doc.materials.push_back(material(7, kOrange));
  doc.materials.push_back(material(8, kTeal));
  // The terrain is Y-up: the quads lie in its horizontal plane, over most of it.
  Document quads = document(
      {}, {quad({0, 1.1f, 0}, {1, 0, 0}, {0, 0, 1}, 7, 0), quad({0, 1.1f, 0}, {1, 0, 0}, {0, 0, 1}, 8, 0)});
  for (Object& o : quads.objects) {
    o.id = static_cast<int32_t>(doc.objects.size());
    doc.objects.push_back(o);
  }
  aam::filters::NormalsOptions normals;
  ASSERT_TRUE(aam::filters::normals(doc, normals).ok());
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.up = aam::render::UpAxis::Y;
  o.supersample = true;
  std::vector<Image> images;
  for (int threads : {1, 2, 1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    images.push_back(draw(doc, o, nullptr, "threads_" + std::to_string(threads)));
  }
  for (size_t i = 1; i < images.size(); ++i) {
    ASSERT_EQ(images[i].pixels.size(), images[0].pixels.size());
    EXPECT_EQ(std::memcmp(images[i].pixels.data(), images[0].pixels.data(),
                          images[0].pixels.size() * sizeof(float)),
              0)
        << "picture " << i;
    EXPECT_EQ(aam::image::encode_png(images[i], 1), aam::image::encode_png(images[0], 1));
  }
}

TEST(Render, RefusesBadOptionsAndBadIndices) {
  Image img;
  RenderOptions o;
  o.width = 0;
  EXPECT_EQ(aam::render::render(front_quad(kOrange), o, &img).code, aam::Status::Code::InvalidInput);
  o = RenderOptions{};
  o.width = o.height = 16384; // 256 Mpixels
  EXPECT_EQ(aam::render::render(front_quad(kOrange), o, &img).code, aam::Status::Code::InvalidInput);
  o = RenderOptions{};
  o.elevation = 91;
  EXPECT_EQ(aam::render::render(front_quad(kOrange), o, &img).code, aam::Status::Code::InvalidInput);
  o.elevation = std::nan("");
  EXPECT_EQ(aam::render::render(front_quad(kOrange), o, &img).code, aam::Status::Code::InvalidInput);
  Document bad = front_quad(kOrange);
  bad.objects[0].groups[0].triangles[1].v[2] = 4;
  aam::Status s = aam::render::render(bad, RenderOptions{}, &img);
  EXPECT_EQ(s.code, aam::Status::Code::InvalidInput);
  EXPECT_NE(s.message.find("V_List"), std::string::npos) << s.message;
  bad = front_quad(kOrange);
  bad.objects[0].groups[0].tex[0] = {{0, 1, 2}};
  EXPECT_EQ(aam::render::render(bad, RenderOptions{}, &img).code, aam::Status::Code::InvalidInput);
}

TEST(Render, EmptyDocumentIsBackground) {
  RenderOptions o;
  o.width = 8;
  o.height = 8;
  o.background = {1, 1, 1};
  RenderReport report;
  const Image img = draw(Document{}, o, &report);
  EXPECT_EQ(report.triangles, 0u);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      EXPECT_EQ(pixel(img, x, y), (Rgb{255, 255, 255}));
}

TEST(Render, TextureCacheDecodesOnce) {
  aam::testing::TempDir dir;
  aam::testing::write_file(dir / "t.png", texture_png({1, 2, 3}, {4, 5, 6}, {7, 8, 9}));
  aam::render::TextureCache cache;
  RenderOptions o = front_view();
  o.width = o.height = 16;
  o.texture_directory = dir.str();
  o.textures = &cache;
  const Document doc =
      document({material(0, kOrange, "t.png")}, {quad({0, 0, 0}, {0.5f, 0, 0}, {0, 0, 0.5f}, 0, 1)});
  draw(doc, o);
  ASSERT_EQ(cache.size(), 1u);
  std::string error;
  const Image* first = cache.get(dir / "t.png", &error);
  ASSERT_NE(first, nullptr) << error;
  // A second picture through the same cache decodes nothing again, even
  // with the file's content gone bad.
  aam::testing::write_file(dir / "t.png", "garbage");
  RenderReport report;
  draw(doc, o, &report);
  EXPECT_TRUE(report.notes.empty());
  EXPECT_EQ(cache.get(dir / "t.png", &error), first);
  EXPECT_EQ(cache.get(dir / "absent.png", &error), nullptr);
  EXPECT_NE(error.find("absent.png"), std::string::npos) << error;
}

} // namespace
