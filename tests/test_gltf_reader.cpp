// The glTF reader (aam/gltf.h, read_gltf): .glb files built by hand in the
// tests (JSON written out, floats packed here) with the expected documents
// worked out by hand: one triangle, a quad with two materials, a TRS node
// under a translated parent, quantized accessors, both UV sets and the
// lighting map, an embedded image, smoothing groups exact and rebuilt from
// normals, Draco made with draco::Encoder, meshopt made with
// meshopt_encodeVertexBuffer; bad inputs each refused with the byte offset
// or JSON path; and the round trip AAM -> glb -> AAM of the real files.
#include "test_paths.h"

#include <aam/aamio.h>
#include <aam/gltf.h>

#include "normals.h"

#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

using namespace aam;

namespace {

// ---- building files ----------------------------------------------------------

void put32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i)
    s.push_back(char((v >> (8 * i)) & 0xFF));
}

/// A .glb: header, JSON chunk padded with spaces, BIN chunk padded with zeros.
std::string glb(std::string json, std::string bin = {}) {
  while (json.size() % 4)
    json += ' ';
  while (bin.size() % 4)
    bin += '\0';
  std::string out = "glTF";
  put32(out, 2);
  put32(out, uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
  put32(out, uint32_t(json.size()));
  out += "JSON";
  out += json;
  if (!bin.empty()) {
    put32(out, uint32_t(bin.size()));
    out += std::string("BIN\0", 4);
    out += bin;
  }
  return out;
}

template <class T> std::string pack(std::initializer_list<T> values) {
  std::string s;
  for (T v : values)
    s.append(reinterpret_cast<const char*>(&v), sizeof v);
  return s;
}

struct Read {
  Status status;
  Document doc;
  std::vector<GltfSideFile> images;
};

Read read(const std::string& bytes, const std::string& path = "test.glb") {
  Read r;
  GltfReadOptions o;
  o.path = path;
  r.status = read_gltf(bytes, o, &r.doc, &r.images);
  if (r.status.ok()) {
    EXPECT_EQ(check_document(r.doc), "");
  }
  return r;
}

void expect_invalid(const std::string& bytes, const std::string& needle) {
  Read r = read(bytes);
  EXPECT_EQ(r.status.code, Status::Code::InvalidInput) << r.status.message;
  EXPECT_NE(r.status.message.find(needle), std::string::npos) << r.status.message;
  EXPECT_EQ(r.status.message.rfind("test.glb: ", 0), 0u) << r.status.message;
}

void expect_near(const Vec3& a, float x, float y, float z, float tol = 1e-6f) {
  EXPECT_NEAR(a.x, x, tol);
  EXPECT_NEAR(a.y, y, tol);
  EXPECT_NEAR(a.z, z, tol);
}

// One triangle: three float positions (36 bytes) then three u16 indices.
const std::string kTriangleBin = pack<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}) + pack<uint16_t>({0, 1, 2});
const char* kTriangleJson = R"({"asset":{"version":"2.0"},
 "scene":0,"scenes":[{"nodes":[0]}],
 "nodes":[{"name":"Tri","mesh":0}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
 "buffers":[{"byteLength":42}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},
              {"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";

std::string triangle_glb() {
  return glb(kTriangleJson, kTriangleBin);
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// ---- documents -----------------------------------------------------------------

TEST(GltfReader, OneTriangle) {
  Read r = read(triangle_glb());
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_EQ(r.doc.objects.size(), 1u);
  const Object& o = r.doc.objects[0];
  EXPECT_EQ(o.name, "Tri");
  EXPECT_EQ(o.material_id, -1);
  ASSERT_EQ(o.positions.size(), 3u);
  expect_near(o.positions[1], 1, 0, 0);
  expect_near(o.positions[2], 0, 1, 0);
  ASSERT_EQ(o.groups.size(), 1u);
  ASSERT_EQ(o.groups[0].triangles.size(), 1u);
  EXPECT_EQ(o.groups[0].triangles[0].v, (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(o.groups[0].triangles[0].smoothing, 0u); // no normals, no _AAM_SMOOTHING: flat
  EXPECT_TRUE(r.doc.smoothing_groups_enabled);
  EXPECT_TRUE(o.tex_coords.empty());
  // The document writes as AAM and reads back.
  ReadResult back = read_memory(write_string(r.doc));
  ASSERT_TRUE(back.document) << back.diagnostics.size();
}

TEST(GltfReader, GltfWithDataUri) {
  // The same triangle as .gltf JSON with the buffer as base64 (computed by
  // the test's own encoder below from the packed bytes).
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string b64;
  const std::string& in = kTriangleBin;
  for (size_t i = 0; i < in.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(in[i])) << 16;
    if (i + 1 < in.size()) v |= uint32_t(uint8_t(in[i + 1])) << 8;
    if (i + 2 < in.size()) v |= uint8_t(in[i + 2]);
    b64 += alphabet[(v >> 18) & 63];
    b64 += alphabet[(v >> 12) & 63];
    b64 += i + 1 < in.size() ? alphabet[(v >> 6) & 63] : '=';
    b64 += i + 2 < in.size() ? alphabet[v & 63] : '=';
  }
  std::string json =
      replace(kTriangleJson, R"({"byteLength":42})",
              R"({"byteLength":42,"uri":"data:application/octet-stream;base64,)" + b64 + "\"}");
  Read r = read(json, "test.gltf");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  expect_near(r.doc.objects[0].positions[1], 1, 0, 0);
}

TEST(GltfReader, GltfWithExternalBuffer) {
  // The buffer in a file next to the .gltf, named relative to it.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "aam_gltf_reader_test";
  std::filesystem::create_directories(dir / "sub dir");
  {
    std::FILE* f = std::fopen((dir / "sub dir" / "tri.bin").c_str(), "wb");
    ASSERT_TRUE(f);
    std::fwrite(kTriangleBin.data(), 1, kTriangleBin.size(), f);
    std::fclose(f);
  }
  std::string json =
      replace(kTriangleJson, R"({"byteLength":42})", R"({"byteLength":42,"uri":"sub%20dir/tri.bin"})");
  GltfReadOptions o;
  o.path = (dir / "tri.gltf").string();
  Document doc;
  Status s = read_gltf(json, o, &doc);
  ASSERT_TRUE(s.ok()) << s.message;
  expect_near(doc.objects[0].positions[2], 0, 1, 0);
  std::filesystem::remove_all(dir);
}

TEST(GltfReader, MorphTargetsBecomeFullFrames) {
  // One target moving vertex 2 by (0, 0, 1), under a node translated by
  // (0, 0, 5): frame 1 = base + displacement, in world space.
  std::string bin = kTriangleBin + std::string(2, '\0') + pack<float>({0, 0, 0, 0, 0, 0, 0, 0, 1});
  std::string json = replace(kTriangleJson, R"("indices":1})", R"("indices":1,"targets":[{"POSITION":2}]})");
  json = replace(json, R"({"name":"Tri","mesh":0})", R"({"name":"Tri","mesh":0,"translation":[0,0,5]})");
  json = replace(json, R"("buffers":[{"byteLength":42}])", R"("buffers":[{"byteLength":80}])");
  json =
      replace(json, R"({"buffer":0,"byteOffset":36,"byteLength":6}])",
              R"({"buffer":0,"byteOffset":36,"byteLength":6},{"buffer":0,"byteOffset":44,"byteLength":36}])");
  json =
      replace(json, R"("count":3,"type":"SCALAR"}])",
              R"("count":3,"type":"SCALAR"},{"bufferView":2,"componentType":5126,"count":3,"type":"VEC3"}])");
  Read r = read(glb(json, bin));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.doc.animation_mode, AnimationMode::Full);
  EXPECT_EQ(r.doc.frame_labels, (std::vector<int32_t>{0, 1}));
  const Object& o = r.doc.objects[0];
  ASSERT_EQ(o.frame_positions.size(), 1u);
  expect_near(o.positions[2], 0, 1, 5);
  expect_near(o.frame_positions[0][2], 0, 1, 6);
  expect_near(o.frame_positions[0][1], 1, 0, 5);
}

TEST(GltfReader, QuadWithTwoMaterials) {
  // Quad (0,0) (1,0) (1,1) (0,1); triangle 0 1 2 is "red", 0 2 3 "glass".
  // glass: linear 0.214041 is sRGB 0.5 (to 5 digits), alpha 0.25 -> Tr 0.75.
  std::string bin = pack<float>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}) + pack<uint16_t>({0, 1, 2, 0, 2, 3});
  std::string json = R"({"asset":{"version":"2.0"},
   "nodes":[{"name":"Quad","mesh":0}],
   "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0},
                            {"attributes":{"POSITION":0},"indices":2,"material":1}]}],
   "materials":[{"name":"red","pbrMetallicRoughness":{"baseColorFactor":[1,0,0,1]}},
                {"name":"glass","pbrMetallicRoughness":{"baseColorFactor":[0.214041,0.214041,0.214041,0.25]}}],
   "buffers":[{"byteLength":60}],
   "bufferViews":[{"buffer":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":12}],
   "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3"},
                {"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"},
                {"bufferView":1,"byteOffset":6,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  Read r = read(glb(json, bin));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_EQ(r.doc.objects.size(), 1u); // no scenes: every root node
  const Object& o = r.doc.objects[0];
  ASSERT_EQ(o.groups.size(), 2u);
  const Material* m0 = group_material(r.doc, o, o.groups[0]);
  const Material* m1 = group_material(r.doc, o, o.groups[1]);
  ASSERT_TRUE(m0 && m1);
  EXPECT_EQ(*m0->name, "red");
  EXPECT_EQ(*m1->name, "glass");
  EXPECT_EQ(m0->diffuse->r, 1.0f);
  EXPECT_EQ(m0->diffuse->g, 0.0f);
  EXPECT_FALSE(m0->transparency);
  EXPECT_NEAR(m1->diffuse->r, 0.5f, 1e-4f);
  EXPECT_NEAR(*m1->transparency, 0.75f, 1e-6f);
  // Each primitive brings its own vertices: 4 + 4; the second triangle is
  // 0 2 3 of the second copy.
  ASSERT_EQ(o.positions.size(), 8u);
  EXPECT_EQ(o.groups[1].triangles[0].v, (std::array<uint32_t, 3>{4, 6, 7}));
  expect_near(o.positions[7], 0, 1, 0);
}

TEST(GltfReader, NodeTransformsThroughTheHierarchy) {
  // Parent: translation (10, 0, 0). Child: T (1, 2, 3), R 90 degrees about Z
  // (quaternion (0, 0, sin 45, cos 45)), S 2. By hand: (1,0,0) -> S (2,0,0)
  // -> R (0,2,0) -> T (1,4,3) -> parent (11,4,3); (0,1,0) -> (0,2,0) ->
  // (-2,0,0) -> (-1,2,3) -> (9,2,3); (0,0,0) -> (1,2,3) -> (11,2,3).
  std::string json = replace(kTriangleJson, R"("nodes":[{"name":"Tri","mesh":0}])",
                             R"("nodes":[{"name":"Parent","translation":[10,0,0],"children":[1]},
                                {"name":"Tri","mesh":0,"translation":[1,2,3],
                                 "rotation":[0,0,0.70710678118654752,0.70710678118654752],"scale":[2,2,2]}])");
  Read r = read(glb(json, kTriangleBin));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_EQ(r.doc.objects.size(), 1u);
  const Object& o = r.doc.objects[0];
  EXPECT_EQ(o.name, "Tri");
  expect_near(o.positions[0], 11, 2, 3, 1e-5f);
  expect_near(o.positions[1], 11, 4, 3, 1e-5f);
  expect_near(o.positions[2], 9, 2, 3, 1e-5f);
  // Rotation and uniform scale keep the winding.
  EXPECT_EQ(o.groups[0].triangles[0].v, (std::array<uint32_t, 3>{0, 1, 2}));
}

TEST(GltfReader, MatrixWithMirrorTurnsTheWinding) {
  // matrix = scale (-1, 1, 1), column-major: (1,0,0) -> (-1,0,0).
  std::string json =
      replace(kTriangleJson, R"("nodes":[{"name":"Tri","mesh":0}])",
              R"("nodes":[{"name":"Tri","mesh":0,"matrix":[-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}])");
  Read r = read(glb(json, kTriangleBin));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  expect_near(r.doc.objects[0].positions[1], -1, 0, 0);
  EXPECT_EQ(r.doc.objects[0].groups[0].triangles[0].v, (std::array<uint32_t, 3>{0, 2, 1}));
}

TEST(GltfReader, UniqueObjectNames) {
  std::string json = replace(kTriangleJson, R"("nodes":[{"name":"Tri","mesh":0}])",
                             R"("nodes":[{"name":"A","mesh":0},{"name":"A","mesh":0},{"mesh":0}])");
  json = replace(json, R"("scenes":[{"nodes":[0]}])", R"("scenes":[{"nodes":[0,1,2]}])");
  Read r = read(glb(json, kTriangleBin));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_EQ(r.doc.objects.size(), 3u);
  EXPECT_EQ(r.doc.objects[0].name, "A");
  EXPECT_EQ(r.doc.objects[1].name, "A_2");
  EXPECT_EQ(r.doc.objects[2].name, "object2");
}

TEST(GltfReader, QuantizedAccessors) {
  // KHR_mesh_quantization: POSITION as SHORT (6-byte elements, stride 8),
  // values 0 / 100 with the node scaled by 0.01; TEXCOORD_0 as normalized
  // UNSIGNED_SHORT: 65535 -> 1, 0 -> 0, 13107 -> 0.2 (13107 / 65535).
  std::string bin = pack<int16_t>({0, 0, 0, 0, 100, 0, 0, 0, 0, 100, 0, 0}) +
                    pack<uint16_t>({0, 0, 65535, 13107, 0, 65535}) + pack<uint8_t>({0, 1, 2, 0});
  std::string json = R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_mesh_quantization"],
   "extensionsRequired":["KHR_mesh_quantization"],
   "nodes":[{"name":"Q","mesh":0,"scale":[0.01,0.01,0.01]}],
   "meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1},"indices":2}]}],
   "buffers":[{"byteLength":40}],
   "bufferViews":[{"buffer":0,"byteLength":24,"byteStride":8},{"buffer":0,"byteOffset":24,"byteLength":12},
                  {"buffer":0,"byteOffset":36,"byteLength":3}],
   "accessors":[{"bufferView":0,"componentType":5122,"count":3,"type":"VEC3"},
                {"bufferView":1,"componentType":5123,"normalized":true,"count":3,"type":"VEC2"},
                {"bufferView":2,"componentType":5121,"count":3,"type":"SCALAR"}]})";
  Read r = read(glb(json, bin));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Object& o = r.doc.objects[0];
  expect_near(o.positions[1], 1, 0, 0, 1e-6f);
  expect_near(o.positions[2], 0, 1, 0, 1e-6f);
  ASSERT_EQ(o.tex_coords.size(), 3u);
  // v flipped: v_aam = 1 - v_gltf.
  EXPECT_NEAR(o.tex_coords[0].x, 0, 1e-7);
  EXPECT_NEAR(o.tex_coords[0].y, 1, 1e-7);
  EXPECT_NEAR(o.tex_coords[1].x, 1, 1e-7);
  EXPECT_NEAR(o.tex_coords[1].y, 0.8f, 1e-6);
  EXPECT_NEAR(o.tex_coords[2].y, 0, 1e-7);
  ASSERT_EQ(o.groups[0].tex_stream_count(), 1);
  EXPECT_EQ(o.groups[0].tex[0][0], (std::array<uint32_t, 3>{0, 1, 2}));
}

// Both UV sets, a base colour texture, a lighting map and an embedded image.
std::string two_layer_glb(const std::string& lightmap_image) {
  std::string bin = pack<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}) +            // 0: positions, 36 bytes
                    pack<float>({0, 0, 1, 0, 0, 1}) +                     // 36: TEXCOORD_0, 24
                    pack<float>({0.5f, 0.5f, 0.75f, 0.5f, 0.5f, 0.25f}) + // 60: TEXCOORD_1, 24
                    std::string("\x89PNG-fake", 9);                       // 84: image bytes
  std::string json = R"({"asset":{"version":"2.0"},
   "nodes":[{"name":"Lit","mesh":0}],
   "meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1,"TEXCOORD_1":2},"material":0}]}],
   "materials":[{"name":"wood","pbrMetallicRoughness":{"baseColorTexture":{"index":0}},
                 "extensions":{"MOZ_lightmap":{"index":1,"texCoord":1,"intensity":1}}}],
   "textures":[{"source":0},{"source":1}],
   "images":[{"uri":"wood%20grain.png"},)" +
                     lightmap_image + R"(],
   "buffers":[{"byteLength":93}],
   "bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24},
                  {"buffer":0,"byteOffset":60,"byteLength":24},{"buffer":0,"byteOffset":84,"byteLength":9}],
   "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},
                {"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"},
                {"bufferView":2,"componentType":5126,"count":3,"type":"VEC2"}]})";
  return glb(json, bin);
}

TEST(GltfReader, BothUvLayersAndTheLightingMap) {
  Read r = read(two_layer_glb(R"({"uri":"light.png"})"));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Object& o = r.doc.objects[0];
  // Pre-split: layer 0 at TV[0..3), layer 1 at TV[3..6).
  ASSERT_EQ(o.tex_coords.size(), 6u);
  const Group& g = o.groups[0];
  ASSERT_EQ(g.tex_stream_count(), 2);
  EXPECT_EQ(g.tex[0][0], (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(g.tex[1][0], (std::array<uint32_t, 3>{3, 4, 5}));
  EXPECT_FLOAT_EQ(o.tex_coords[1].x, 1);
  EXPECT_FLOAT_EQ(o.tex_coords[1].y, 1); // glTF v 0
  EXPECT_FLOAT_EQ(o.tex_coords[4].x, 0.75f);
  EXPECT_FLOAT_EQ(o.tex_coords[5].y, 0.75f); // 1 - 0.25
  const Material* m = group_material(r.doc, o, g);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->primary.flag, Flag::Yes);
  EXPECT_EQ(*m->primary.texture.file, "wood grain.png");
  EXPECT_EQ(m->secondary.flag, Flag::Yes);
  EXPECT_EQ(*m->secondary.texture.file, "light.png");
  EXPECT_EQ(*m->secondary.texture.channel, 5);
  EXPECT_EQ(*m->secondary.texture.intensity, 1.0f);
  EXPECT_EQ(texture_layer_of_stream(m, 2, 1), 1);
  EXPECT_TRUE(r.images.empty());
}

TEST(GltfReader, TextureTransformIsBakedIntoTheUvs) {
  // KHR_texture_transform's README example: offset [0, 1], rotation pi/2,
  // scale 0.5 maps [0, 1]^2 onto the image's lower left quadrant. By hand
  // (u' = cos u + sin v, v' = -sin u + cos v after scaling, then offset):
  // (0,0) -> (0,1); (1,0) -> (0,0.5); (0,1) -> (0.5,1); AAM v = 1 - v'.
  std::string bin = pack<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}) + pack<float>({0, 0, 1, 0, 0, 1});
  std::string json = R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_texture_transform"],
   "nodes":[{"name":"T","mesh":0}],
   "meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1},"material":0}]}],
   "materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0,"extensions":{"KHR_texture_transform":
      {"offset":[0,1],"rotation":1.5707963267948966,"scale":[0.5,0.5]}}}}}],
   "textures":[{"source":0}],"images":[{"uri":"a.png"}],
   "buffers":[{"byteLength":60}],
   "bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24}],
   "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},
                {"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"}]})";
  Read r = read(glb(json, bin));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const std::vector<Vec2>& uv = r.doc.objects[0].tex_coords;
  ASSERT_EQ(uv.size(), 3u);
  EXPECT_NEAR(uv[0].x, 0, 1e-6);
  EXPECT_NEAR(uv[0].y, 0, 1e-6);
  EXPECT_NEAR(uv[1].x, 0, 1e-6);
  EXPECT_NEAR(uv[1].y, 0.5, 1e-6);
  EXPECT_NEAR(uv[2].x, 0.5, 1e-6);
  EXPECT_NEAR(uv[2].y, 0, 1e-6);
}

TEST(GltfReader, EmbeddedImageBecomesASideFile) {
  Read r = read(two_layer_glb(R"({"name":"bake","bufferView":3,"mimeType":"image/png"})"));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_EQ(r.images.size(), 1u);
  EXPECT_EQ(r.images[0].name, "bake.png");
  EXPECT_EQ(r.images[0].bytes, std::string("\x89PNG-fake", 9));
  const Material* m = find_material(r.doc, r.doc.objects[0].material_id);
  EXPECT_EQ(*m->secondary.texture.file, "bake.png");
}

// ---- smoothing ---------------------------------------------------------------------

TEST(GltfReader, AamSmoothingAndGroupsExact) {
  // Two triangles, two materials, _AAM_GROUP 3 and 5, _AAM_SMOOTHING
  // (lo, hi) = (2, 1) -> 0x00010002 and (0, 0x8000) -> 0x80000000.
  std::string bin = pack<float>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0}) + // 72
                    pack<uint16_t>({2, 1, 2, 1, 2, 1, 0, 0x8000, 0, 0x8000, 0, 0x8000}) + // 24
                    pack<uint16_t>({3, 3, 3, 5, 5, 5});                                   // 12
  std::string json = R"({"asset":{"version":"2.0"},
   "nodes":[{"name":"S","mesh":0}],
   "meshes":[{"primitives":[
     {"attributes":{"POSITION":0,"_AAM_SMOOTHING":2,"_AAM_GROUP":4},"material":0},
     {"attributes":{"POSITION":1,"_AAM_SMOOTHING":3,"_AAM_GROUP":5},"material":1}]}],
   "materials":[{"name":"A"},{"name":"B"}],
   "buffers":[{"byteLength":108}],
   "bufferViews":[{"buffer":0,"byteLength":72},{"buffer":0,"byteOffset":72,"byteLength":24,"byteStride":4},
                  {"buffer":0,"byteOffset":96,"byteLength":12}],
   "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},
                {"bufferView":0,"byteOffset":36,"componentType":5126,"count":3,"type":"VEC3"},
                {"bufferView":1,"componentType":5123,"count":3,"type":"VEC2"},
                {"bufferView":1,"byteOffset":12,"componentType":5123,"count":3,"type":"VEC2"},
                {"bufferView":2,"componentType":5123,"count":3,"type":"SCALAR"},
                {"bufferView":2,"byteOffset":6,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  Read r = read(glb(json, bin));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Object& o = r.doc.objects[0];
  ASSERT_EQ(o.groups.size(), 2u);
  EXPECT_EQ(o.groups[0].id, 3);
  EXPECT_EQ(o.groups[1].id, 5);
  EXPECT_EQ(o.groups[0].triangles[0].smoothing, 0x00010002u);
  EXPECT_EQ(o.groups[1].triangles[0].smoothing, 0x80000000u);
  // XVR's rule (sub = id mod NSubs) gives each group its material back.
  EXPECT_EQ(*group_material(r.doc, o, o.groups[0])->name, "A");
  EXPECT_EQ(*group_material(r.doc, o, o.groups[1])->name, "B");
}

// Two unit squares folded 90 degrees along the x axis edge, each with its
// own four vertices (as glTF splits at a hard edge) and its face normal:
// square A in z = 0 (normal +z), square B in y = 0 (normal -y).
std::string folded_glb(bool same_normal) {
  const float by = same_normal ? 0.0f : -1.0f, bz = same_normal ? 1.0f : 0.0f;
  std::string bin = pack<float>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,        // A
                                 0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1}) +     // B
                    pack<float>({0, 0,  1,  0, 0,  1,  0, 0,  1,  0, 0,  1, // A normals
                                 0, by, bz, 0, by, bz, 0, by, bz, 0, by, bz}) +
                    pack<uint16_t>({0, 1, 2, 0, 2, 3, 4, 6, 5, 4, 7, 6});
  std::string json = R"({"asset":{"version":"2.0"},
   "nodes":[{"name":"Fold","mesh":0}],
   "meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1},"indices":2}]}],
   "buffers":[{"byteLength":216}],
   "bufferViews":[{"buffer":0,"byteLength":96},{"buffer":0,"byteOffset":96,"byteLength":96},
                  {"buffer":0,"byteOffset":192,"byteLength":24}],
   "accessors":[{"bufferView":0,"componentType":5126,"count":8,"type":"VEC3"},
                {"bufferView":1,"componentType":5126,"count":8,"type":"VEC3"},
                {"bufferView":2,"componentType":5123,"count":12,"type":"SCALAR"}]})";
  return glb(json, bin);
}

TEST(GltfReader, SmoothingRebuiltFromNormals) {
  Read r = read(folded_glb(false));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const std::vector<Triangle>& t = r.doc.objects[0].groups[0].triangles;
  ASSERT_EQ(t.size(), 4u);
  // Within a square the normals agree across the diagonal: one bit, shared.
  EXPECT_NE(t[0].smoothing, 0u);
  EXPECT_EQ(t[0].smoothing, t[1].smoothing);
  EXPECT_NE(t[2].smoothing, 0u);
  EXPECT_EQ(t[2].smoothing, t[3].smoothing);
  // Across the fold they differ and the squares touch: no common bit, or
  // 3ds Max would average them at the edge.
  EXPECT_EQ(t[0].smoothing & t[2].smoothing, 0u);
  EXPECT_EQ(__builtin_popcount(t[0].smoothing), 1);
  EXPECT_EQ(r.doc.objects[0].normals.size(), 8u);
}

TEST(GltfReader, SmoothAcrossWeldedEdge) {
  // Same layout, but B given A's normal at every vertex: the normals agree at
  // both ends of the shared (welded) edge, so all four share one bit.
  Read r = read(folded_glb(true));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const std::vector<Triangle>& t = r.doc.objects[0].groups[0].triangles;
  EXPECT_NE(t[0].smoothing, 0u);
  for (const Triangle& x : t)
    EXPECT_EQ(x.smoothing, t[0].smoothing);
}

// ---- Draco and meshopt -------------------------------------------------------------

TEST(GltfReader, Draco) {
  const float pos[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0.5f}, {0, 1, 0.5f}};
  const int tris[2][3] = {{0, 1, 2}, {0, 2, 3}};
  draco::TriangleSoupMeshBuilder builder;
  builder.Start(2);
  const int att = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  for (int f = 0; f < 2; ++f)
    builder.SetAttributeValuesForFace(att, draco::FaceIndex(f), pos[tris[f][0]], pos[tris[f][1]],
                                      pos[tris[f][2]]);
  std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
  ASSERT_TRUE(mesh);
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 14);
  draco::EncoderBuffer buffer;
  ASSERT_TRUE(encoder.EncodeMeshToBuffer(*mesh, &buffer).ok());
  const std::string stream(buffer.data(), buffer.size());
  const int id = int(mesh->attribute(att)->unique_id());
  const size_t points = mesh->num_points();
  std::string json = R"({"asset":{"version":"2.0"},
   "extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"],
   "nodes":[{"name":"D","mesh":0}],
   "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,
      "extensions":{"KHR_draco_mesh_compression":{"bufferView":0,"attributes":{"POSITION":)" +
                     std::to_string(id) + R"(}}}}]}],
   "buffers":[{"byteLength":)" +
                     std::to_string(stream.size()) + R"(}],
   "bufferViews":[{"buffer":0,"byteLength":)" +
                     std::to_string(stream.size()) + R"(}],
   "accessors":[{"componentType":5126,"count":)" +
                     std::to_string(points) + R"(,"type":"VEC3"},
                {"componentType":5123,"count":6,"type":"SCALAR"}]})";
  Read r = read(glb(json, stream));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Object& o = r.doc.objects[0];
  ASSERT_EQ(o.groups[0].triangles.size(), 2u);
  // Draco may reorder; every decoded triangle must be an input triangle
  // (same corners in the same rotation order) within the quantization step:
  // range 2 over 2^14 - 1 steps.
  const float tol = 2.0f / 16383;
  for (const Triangle& t : o.groups[0].triangles) {
    bool found = false;
    for (const auto& in : tris)
      for (int rot = 0; rot < 3 && !found; ++rot) {
        bool all = true;
        for (int k = 0; k < 3; ++k) {
          const Vec3& p = o.positions[t.v[size_t(k)]];
          const float* q = pos[in[(k + rot) % 3]];
          all &= std::fabs(p.x - q[0]) <= tol && std::fabs(p.y - q[1]) <= tol && std::fabs(p.z - q[2]) <= tol;
        }
        found = all;
      }
    EXPECT_TRUE(found);
  }

  // A header claiming more faces and points than the stream could hold
  // (2^28 each in a stream of a few dozen bytes) is refused before Draco's
  // decoder sizes its tables by them. Edgebreaker (method 1), bitstream 2.2:
  // the 11-byte header, the traversal type, then num_encoded_vertices and
  // num_faces as LEB128 varints.
  ASSERT_EQ(stream.substr(0, 5), "DRACO");
  ASSERT_EQ(int(stream[8]), 1);
  size_t at = 12;
  for (int n = 0; n < 2; ++n)
    while (uint8_t(stream[at++]) & 0x80) {
    }
  const std::string huge = std::string("\x80\x80\x80\x80\x01", 5); // 2^28
  Read rh = read(glb(json, stream.substr(0, 12) + huge + huge + stream.substr(at)));
  EXPECT_EQ(rh.status.code, Status::Code::InvalidInput);
  EXPECT_NE(rh.status.message.find("claims 268435456 faces"), std::string::npos) << rh.status.message;

  // Corrupted streams: an error naming the bufferView, never a crash.
  std::string bad = stream;
  bad[0] = 'X'; // the "DRACO" magic
  Read rb = read(glb(json, bad));
  EXPECT_EQ(rb.status.code, Status::Code::InvalidInput);
  EXPECT_NE(rb.status.message.find("bufferViews[0]"), std::string::npos) << rb.status.message;
  EXPECT_NE(rb.status.message.find("byte"), std::string::npos) << rb.status.message;
  bad = stream.substr(0, stream.size() / 2) + std::string(stream.size() - stream.size() / 2, '\xff');
  rb = read(glb(json, bad));
  EXPECT_FALSE(rb.status.ok());
  for (size_t i = 0; i < stream.size(); ++i) { // every single-byte flip: ok or refused
    bad = stream;
    bad[i] = char(bad[i] ^ 0x5A);
    Read x = read(glb(json, bad));
    if (!x.status.ok()) {
      EXPECT_TRUE(x.status.code == Status::Code::InvalidInput || x.status.code == Status::Code::Unsupported)
          << x.status.message;
    }
  }
}

TEST(GltfReader, Meshopt) {
  const std::vector<float> pos{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const std::vector<uint32_t> idx{0, 1, 2, 0, 2, 3};
  std::vector<unsigned char> vb(meshopt_encodeVertexBufferBound(4, 12));
  vb.resize(meshopt_encodeVertexBuffer(vb.data(), vb.size(), pos.data(), 4, 12));
  std::vector<unsigned char> ib(meshopt_encodeIndexBufferBound(6, 4));
  ib.resize(meshopt_encodeIndexBuffer(ib.data(), ib.size(), idx.data(), 6));
  std::string bin(vb.begin(), vb.end());
  while (bin.size() % 4)
    bin += '\0';
  const size_t ib_offset = bin.size();
  bin.append(ib.begin(), ib.end());
  std::string json = R"({"asset":{"version":"2.0"},
   "extensionsUsed":["EXT_meshopt_compression"],"extensionsRequired":["EXT_meshopt_compression"],
   "nodes":[{"name":"M","mesh":0}],
   "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
   "buffers":[{"byteLength":)" +
                     std::to_string(bin.size()) + R"(},
              {"byteLength":72,"extensions":{"EXT_meshopt_compression":{"fallback":true}}}],
   "bufferViews":[
     {"buffer":1,"byteLength":48,"byteStride":12,"extensions":{"EXT_meshopt_compression":
       {"buffer":0,"byteLength":)" +
                     std::to_string(vb.size()) + R"(,"byteStride":12,"count":4,"mode":"ATTRIBUTES"}}},
     {"buffer":1,"byteOffset":48,"byteLength":24,"extensions":{"EXT_meshopt_compression":
       {"buffer":0,"byteOffset":)" +
                     std::to_string(ib_offset) + R"(,"byteLength":)" + std::to_string(ib.size()) +
                     R"(,"byteStride":4,"count":6,"mode":"TRIANGLES"}}}],
   "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3"},
                {"bufferView":1,"componentType":5125,"count":6,"type":"SCALAR"}]})";
  Read r = read(glb(json, bin));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Object& o = r.doc.objects[0];
  ASSERT_EQ(o.positions.size(), 4u);
  for (size_t i = 0; i < 4; ++i)
    expect_near(o.positions[i], pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], 0);
  EXPECT_EQ(o.groups[0].triangles[1].v, (std::array<uint32_t, 3>{0, 2, 3}));

  // A count the compressed bytes cannot produce is refused before allocating.
  std::string lying = replace(json, R"("byteStride":12,"count":4,)", R"("byteStride":12,"count":400000000,)");
  expect_invalid(glb(lying, bin), "count");
  // Garbage instead of the vertex stream.
  std::string bad = bin;
  for (size_t i = 0; i < vb.size(); ++i)
    bad[i] = char(0xFF);
  expect_invalid(glb(json, bad), "bufferViews[0].extensions.EXT_meshopt_compression");
}

// ---- bad input ---------------------------------------------------------------------

TEST(GltfReaderErrors, TruncatedGlbAtEveryLength) {
  const std::string good = triangle_glb();
  for (size_t n = 0; n < good.size(); ++n) {
    Read r = read(good.substr(0, n));
    EXPECT_EQ(r.status.code, Status::Code::InvalidInput) << n;
  }
  expect_invalid(good.substr(0, 10), "byte 10");
  expect_invalid(good.substr(0, good.size() - 4), "byte 8: expected the GLB length");
}

TEST(GltfReaderErrors, WrongMagicOrVersion) {
  std::string s = triangle_glb();
  s[3] = 'X';
  expect_invalid(s, "byte 0: expected the GLB magic \"glTF\" or a JSON object, found byte 0x67");
  s = triangle_glb();
  s[4] = 1;
  expect_invalid(s, "byte 4: expected GLB version 2, found 1");
}

TEST(GltfReaderErrors, ChunkLengthBeyondTheFile) {
  std::string s = triangle_glb();
  s[12 + 3] = 0x10; // JSON chunk length + 256 MiB
  expect_invalid(s, "byte 12: expected a chunk length of at most");
}

TEST(GltfReaderErrors, BufferViewOutOfRange) {
  std::string json = replace(kTriangleJson, R"({"buffer":0,"byteOffset":36,"byteLength":6})",
                             R"({"buffer":0,"byteOffset":36,"byteLength":600})");
  expect_invalid(glb(json, kTriangleBin), "bufferViews[1]: bytes 36..636 lie outside buffers[0]");
  json = replace(kTriangleJson, R"("buffers":[{"byteLength":42}])", R"("buffers":[{"byteLength":4200}])");
  expect_invalid(glb(json, kTriangleBin), "buffers[0].byteLength");
}

TEST(GltfReaderErrors, AccessorCountLying) {
  std::string json = replace(kTriangleJson, R"("componentType":5126,"count":3)",
                             R"("componentType":5126,"count":3000000000)");
  expect_invalid(glb(json, kTriangleBin), "accessors[0].count: 3000000000 elements of 12 bytes");
  expect_invalid(glb(json, kTriangleBin), "need bytes 0..36000000000 of bufferViews[0], which has 36");
}

TEST(GltfReaderErrors, IndexOutOfRange) {
  std::string bin = pack<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}) + pack<uint16_t>({0, 7, 2});
  expect_invalid(glb(kTriangleJson, bin), "meshes[0].primitives[0].indices: index 7");
}

TEST(GltfReaderErrors, MissingAccessorNamesThePath) {
  std::string json = replace(kTriangleJson, R"("POSITION":0)", R"("POSITION":7)");
  expect_invalid(glb(json, kTriangleBin),
                 "meshes[0].primitives[0].attributes.POSITION: accessor 7 does not exist");
}

TEST(GltfReaderErrors, WrongJsonTypes) {
  expect_invalid(
      glb(replace(kTriangleJson, R"("count":3,"type":"VEC3")", R"("count":"3","type":"VEC3")"), kTriangleBin),
      "accessors[0].count: expected a non-negative integer, found the string \"3\"");
  expect_invalid(glb(replace(kTriangleJson, R"("version":"2.0")", R"("version":"1.0")"), kTriangleBin),
                 "asset.version");
  Read lines = read(glb(replace(kTriangleJson, R"("indices":1})", R"("indices":1,"mode":1})"), kTriangleBin));
  EXPECT_EQ(lines.status.code, Status::Code::Unsupported);
  EXPECT_NE(lines.status.message.find("meshes[0].primitives[0].mode: 1"), std::string::npos)
      << lines.status.message;
  expect_invalid(glb("{\"asset\":", kTriangleBin), "byte ");
}

TEST(GltfReaderErrors, NoExternalFileOutsideRegularFiles) {
  std::string json = replace(kTriangleJson, R"({"byteLength":42})", R"({"byteLength":42,"uri":"/dev/zero"})");
  expect_invalid(glb(json), "buffers[0].uri");
  json = replace(kTriangleJson, R"({"byteLength":42})", R"({"byteLength":42,"uri":"missing.bin"})");
  expect_invalid(glb(json), "buffers[0].uri: cannot read");
}

TEST(GltfReaderErrors, EveryByteFlippedNeverCrashes) {
  // Each file of the tests above with each byte changed: read or refused
  // as invalid input, nothing else (and under ASan, no bad access).
  const std::vector<std::string> files{
      triangle_glb(), two_layer_glb(R"({"name":"bake","bufferView":3,"mimeType":"image/png"})"),
      folded_glb(false)};
  for (const std::string& good : files)
    for (size_t i = 0; i < good.size(); ++i)
      for (unsigned char x : {0x01, 0x80, 0xFF}) {
        std::string bad = good;
        bad[i] = char(uint8_t(bad[i]) ^ x);
        Read r = read(bad);
        if (!r.status.ok()) {
          EXPECT_TRUE(r.status.code == Status::Code::InvalidInput ||
                      r.status.code == Status::Code::Unsupported)
              << i << ": " << r.status.message;
        }
      }
}

TEST(GltfReaderErrors, WriterOutputMutatedNeverCrashes) {
  // The writer's Draco and meshopt files of a small real mesh with bytes
  // changed all over (JSON, Draco and meshopt streams): read or refused.
  std::vector<std::string> files = aam::testing::real_files();
  auto small = std::find_if(files.begin(), files.end(),
                            [](const std::string& f) { return f.find("leftArrow") != std::string::npos; });
  if (small == files.end()) GTEST_SKIP() << "no ../shared/data/aam-real/leftArrow.aam (set AAM_SHARED_DIR)";
  ReadResult in = read_file(*small);
  ASSERT_TRUE(in.document);
  for (GltfCompression c : {GltfCompression::Draco, GltfCompression::Meshopt, GltfCompression::Quantize}) {
    GltfWriteOptions wo;
    wo.compression = c;
    std::string good;
    ASSERT_TRUE(write_gltf(*in.document, wo, &good).ok());
    ASSERT_TRUE(read(good).status.ok());
    for (size_t i = 0; i < good.size(); ++i) {
      std::string bad = good;
      bad[i] = char(uint8_t(bad[i]) ^ (i % 2 ? 0xFF : 0x10));
      Read r = read(bad);
      if (!r.status.ok()) {
        EXPECT_TRUE(r.status.code == Status::Code::InvalidInput || r.status.code == Status::Code::Unsupported)
            << i << ": " << r.status.message;
      }
    }
  }
}

// ---- round trip ----------------------------------------------------------------

/// AAM -> glb -> AAM on the real files (the writer's conventions, gltf.h).
void round_trip(GltfCompression compression) {
  std::vector<std::string> files = aam::testing::real_files();
  if (files.empty()) GTEST_SKIP() << "no ../shared/data/aam-real (set AAM_SHARED_DIR)";
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    ReadResult in = read_file(file);
    ASSERT_TRUE(in.document);
    const Document& a = *in.document;
    GltfWriteOptions wo;
    wo.compression = compression;
    wo.texture_directory = std::filesystem::path(file).parent_path().string();
    std::string bytes;
    Status ws = write_gltf(a, wo, &bytes);
    if (ws.code == Status::Code::Unsupported) GTEST_SKIP() << "write_gltf: " << ws.message;
    ASSERT_TRUE(ws.ok()) << ws.message;
    Read r = read(bytes, "rt.glb");
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    const Document& b = r.doc;
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (size_t i = 0; i < a.objects.size(); ++i) {
      const Object &oa = a.objects[i], &ob = b.objects[i];
      SCOPED_TRACE(oa.name);
      EXPECT_EQ(oa.name, ob.name);
      // Per triangle in group order: corner positions, UVs of both layers,
      // smoothing mask, group id, material name.
      std::vector<const Group*> ga, gb;
      for (const Group& g : oa.groups)
        ga.push_back(&g);
      for (const Group& g : ob.groups)
        gb.push_back(&g);
      // Group order is not kept within one primitive (the reader orders by id).
      auto by_id = [](const Group* g, const Group* h) { return g->id < h->id; };
      std::stable_sort(ga.begin(), ga.end(), by_id);
      std::stable_sort(gb.begin(), gb.end(), by_id);
      size_t ta = 0, tb = 0;
      for (const Group* g : ga)
        ta += g->triangles.size();
      for (const Group* g : gb)
        tb += g->triangles.size();
      ASSERT_EQ(ta, tb);
      // The bounding box diagonal sets the quantization step.
      float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
      for (const Vec3& p : oa.positions) {
        const float c[3] = {p.x, p.y, p.z};
        for (int k = 0; k < 3; ++k)
          lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
      }
      float range = 0;
      for (int k = 0; k < 3; ++k)
        range = std::max(range, hi[k] - lo[k]);
      const float tol = compression == GltfCompression::None
                            ? range * 1e-6f + 1e-6f
                            : range / float((1 << wo.bits.position) - 1) + 1e-6f;
      // Groups in order, same id and material name; triangles matched by
      // their corners (Draco and meshopt may reorder triangles and rotate
      // corners): a triangle of the input whose corners, in some rotation,
      // lie within the quantization step, then its smoothing mask and both
      // UV layers must agree.
      ASSERT_EQ(ga.size(), gb.size());
      for (size_t gi = 0; gi < ga.size(); ++gi) {
        const Group &x = *ga[gi], &y = *gb[gi];
        EXPECT_EQ(x.id, y.id);
        ASSERT_EQ(x.triangles.size(), y.triangles.size());
        const Material* mx = group_material(a, oa, x);
        const Material* my = group_material(b, ob, y);
        EXPECT_EQ(mx == nullptr, my == nullptr);
        if (mx && my) {
          EXPECT_EQ(mx->name, my->name);
          // Tx and TS: the writer embeds a texture only when it finds a
          // PNG or JPEG of that name next to the input (gltf.h,
          // texture_directory; none here is); what comes back keeps the
          // file name, without its directory.
          for (const TextureSlot* sx_slot : {&mx->primary, &mx->secondary}) {
            const TextureSlot* sy_slot = sx_slot == &mx->primary ? &my->primary : &my->secondary;
            if (sy_slot->flag != Flag::Yes) continue;
            ASSERT_TRUE(sx_slot->flag == Flag::Yes && sx_slot->texture.file && sy_slot->texture.file);
            std::string f = *sx_slot->texture.file;
            f = f.substr(f.find_last_of("/\\") == std::string::npos ? 0 : f.find_last_of("/\\") + 1);
            EXPECT_EQ(f, *sy_slot->texture.file);
          }
          if (mx->primary.flag != Flag::Yes && mx->diffuse && my->diffuse) {
            EXPECT_NEAR(mx->diffuse->r, my->diffuse->r, 1e-3);
            EXPECT_NEAR(mx->diffuse->g, my->diffuse->g, 1e-3);
            EXPECT_NEAR(mx->diffuse->b, my->diffuse->b, 1e-3);
          }
        }
        auto centroid_x = [](const Object& o, const Triangle& t) {
          return (o.positions[t.v[0]].x + o.positions[t.v[1]].x + o.positions[t.v[2]].x) / 3;
        };
        std::vector<std::pair<float, size_t>> by_x;
        for (size_t t = 0; t < x.triangles.size(); ++t)
          by_x.emplace_back(centroid_x(oa, x.triangles[t]), t);
        std::sort(by_x.begin(), by_x.end());
        const int sx = x.tex_stream_count(), sy_count = y.tex_stream_count();
        // For each layer of x's streams, y's stream addressing the same layer.
        std::vector<int> sy_of(size_t(sx), -1);
        for (int s = 0; s < sx; ++s)
          for (int j = 0; j < sy_count; ++j)
            if (texture_layer_of_stream(my, sy_count, j) == texture_layer_of_stream(mx, sx, s))
              sy_of[size_t(s)] = j;
        for (int s = 0; s < sx; ++s)
          ASSERT_GE(sy_of[size_t(s)], 0) << "UV stream " << s << " lost";
        // UVs: quantized to bits.uv, over [0, 1] (a normalized accessor:
        // quantize, meshopt) or over the UVs' own range (Draco): one step of
        // the larger of the two.
        float uv_range = 1;
        {
          float ulo = 1e30f, uhi = -1e30f, vlo = 1e30f, vhi = -1e30f;
          for (const Vec2& u : oa.tex_coords)
            ulo = std::min(ulo, u.x), uhi = std::max(uhi, u.x), vlo = std::min(vlo, u.y),
            vhi = std::max(vhi, u.y);
          if (!oa.tex_coords.empty()) uv_range = std::max({uv_range, uhi - ulo, vhi - vlo});
        }
        const float uvtol =
            compression == GltfCompression::None ? 1e-6f : uv_range / float((1 << wo.bits.uv) - 1) + 1e-6f;
        size_t unmatched = 0;
        for (size_t t = 0; t < y.triangles.size(); ++t) {
          const Triangle& ty = y.triangles[t];
          const float cx = centroid_x(ob, ty);
          bool matched = false;
          auto it = std::lower_bound(by_x.begin(), by_x.end(), std::make_pair(cx - 2 * tol, size_t(0)));
          for (; it != by_x.end() && it->first <= cx + 2 * tol && !matched; ++it) {
            const Triangle& tx = x.triangles[it->second];
            for (int rot = 0; rot < 3 && !matched; ++rot) {
              bool ok = true;
              for (int k = 0; k < 3 && ok; ++k) {
                const Vec3& p = oa.positions[tx.v[size_t((k + rot) % 3)]];
                const Vec3& q = ob.positions[ty.v[size_t(k)]];
                ok =
                    std::fabs(p.x - q.x) <= tol && std::fabs(p.y - q.y) <= tol && std::fabs(p.z - q.z) <= tol;
              }
              if (!ok || tx.smoothing != ty.smoothing) continue;
              for (int s = 0; s < sx && ok; ++s)
                for (int k = 0; k < 3 && ok; ++k) {
                  const Vec2& u = oa.tex_coords[x.tex[size_t(s)][it->second][size_t((k + rot) % 3)]];
                  const Vec2& v = ob.tex_coords[y.tex[size_t(sy_of[size_t(s)])][t][size_t(k)]];
                  ok = std::fabs(u.x - v.x) <= uvtol + std::fabs(u.x) * 1e-6f &&
                       std::fabs(u.y - v.y) <= uvtol + std::fabs(u.y) * 1e-6f;
                }
              matched = ok;
            }
          }
          if (!matched && ++unmatched <= 3)
            ADD_FAILURE() << "group " << gi << " triangle " << t
                          << ": no input triangle with these corners, smoothing mask and UVs";
        }
        EXPECT_EQ(unmatched, 0u) << "group " << gi;
      }
    }
  }
}

/// The chunks of a .glb (the test's own reading, for editing the JSON).
void split_glb(const std::string& glb_bytes, std::string* json, std::string* bin) {
  auto u32 = [&](size_t at) {
    uint32_t v;
    std::memcpy(&v, glb_bytes.data() + at, 4);
    return v;
  };
  const uint32_t jlen = u32(12);
  *json = glb_bytes.substr(20, jlen);
  *bin = glb_bytes.size() > 20 + jlen ? glb_bytes.substr(28 + jlen, u32(20 + jlen)) : std::string();
}

TEST(GltfRoundTrip, SmoothingRebuiltFromNormalsShadesTheSame) {
  // A glTF with NORMAL but no _AAM_SMOOTHING (what other tools write): the
  // rebuilt masks must make the normals filter (3ds Max semantics, what XVR
  // shows) give back the glTF's normals. Source: each real file with its
  // normals from its own smoothing groups; corners compared by angle.
  std::vector<std::string> files = aam::testing::real_files();
  if (files.empty()) GTEST_SKIP() << "no ../shared/data/aam-real (set AAM_SHARED_DIR)";
  size_t corners = 0, same = 0;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const size_t corners0 = corners, same0 = same;
    ReadResult in = read_file(file);
    ASSERT_TRUE(in.document);
    Document a = *in.document;
    ASSERT_TRUE(filters::normals(a, filters::NormalsOptions{}).ok());
    std::string bytes;
    ASSERT_TRUE(write_gltf(a, GltfWriteOptions{}, &bytes).ok());
    std::string json_text, bin;
    split_glb(bytes, &json_text, &bin);
    nlohmann::json j = nlohmann::json::parse(json_text);
    for (auto& mesh : j["meshes"])
      for (auto& prim : mesh["primitives"])
        prim["attributes"].erase("_AAM_SMOOTHING");
    Read r = read(glb(j.dump(), bin), "rt.glb");
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    // The glTF's normals, as the reader kept them (one per vertex).
    Document b = r.doc;
    ASSERT_TRUE(filters::normals(b, filters::NormalsOptions{}).ok());
    for (size_t i = 0; i < b.objects.size(); ++i) {
      const Object &glt = r.doc.objects[i], &xvr = b.objects[i];
      if (glt.normals.empty()) continue;
      for (size_t g = 0; g < glt.groups.size(); ++g)
        for (size_t t = 0; t < glt.groups[g].triangles.size(); ++t)
          for (int k = 0; k < 3; ++k) {
            const Vec3& n = glt.normals[glt.groups[g].normal_indices[t][size_t(k)]];
            const Vec3& m = xvr.normals[xvr.groups[g].normal_indices[t][size_t(k)]];
            ++corners;
            same += n.x * m.x + n.y * m.y + n.z * m.z >= 0.999f;
          }
    }
    std::printf("  %s: %zu of %zu corners\n", file.substr(file.find_last_of('/') + 1).c_str(), same - same0,
                corners - corners0);
  }
  // Not every mask pattern can be told from normals alone (3ds Max's rule is
  // not transitive: masks 1, 1|2, 2 around a vertex give three different
  // normals there, none shared across an edge). The Blender exporter's files
  // (icons_*, leftArrow) write such masks (a face's mask is a running
  // number, sharing bits at random): those shade differently; every other
  // file here shades the same at 99% of its corners or more.
  std::printf("corners shaded the same after rebuilding smoothing groups: %zu of %zu\n", same, corners);
  EXPECT_GE(double(same), 0.98 * double(corners));
}

TEST(GltfRoundTrip, FullFramesComeBackAsFrames) {
  // data/spec/multiframe_box.aam: Full frames -> morph targets (the writer)
  // -> frames again, every position within float rounding of base + delta.
  ReadResult in = read_file(aam::testing::data_dir() + "/spec/multiframe_box.aam");
  ASSERT_TRUE(in.document);
  const Document& a = *in.document;
  std::string bytes;
  Status ws = write_gltf(a, GltfWriteOptions{}, &bytes);
  ASSERT_TRUE(ws.ok()) << ws.message;
  Read r = read(bytes, "rt.glb");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Document& b = r.doc;
  EXPECT_EQ(b.animation_mode, AnimationMode::Full);
  ASSERT_EQ(a.frame_labels.size(), b.frame_labels.size());
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const Object &oa = a.objects[i], &ob = b.objects[i];
    // Per triangle corner: the position in every frame.
    std::vector<std::array<uint32_t, 3>> ta, tb;
    for (const Group& g : oa.groups)
      for (const Triangle& t : g.triangles)
        ta.push_back(t.v);
    for (const Group& g : ob.groups)
      for (const Triangle& t : g.triangles)
        tb.push_back(t.v);
    ASSERT_EQ(ta.size(), tb.size());
    for (size_t f = 0; f < oa.frame_positions.size(); ++f)
      for (size_t t = 0; t < ta.size(); ++t)
        for (size_t k = 0; k < 3; ++k) {
          const Vec3& p = oa.frame_positions[f][ta[t][k]];
          const Vec3& q = ob.frame_positions[f][tb[t][k]];
          ASSERT_NEAR(p.x, q.x, 1e-5f * (1 + std::fabs(p.x))) << "frame " << f + 1;
          ASSERT_NEAR(p.y, q.y, 1e-5f * (1 + std::fabs(p.y))) << "frame " << f + 1;
          ASSERT_NEAR(p.z, q.z, 1e-5f * (1 + std::fabs(p.z))) << "frame " << f + 1;
        }
  }
}

TEST(GltfRoundTrip, EmbeddedTexturesComeBackByName) {
  // A material with Tx "wood grain.png" and TS "light.jpg" next to the
  // input: the writer embeds both; the reader names them again, returns
  // their bytes as side files and puts Tx / TS (Ch 5) back.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "aam_gltf_reader_tex";
  std::filesystem::create_directories(dir);
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "not really pixels";
  const std::string jpg = std::string("\xFF\xD8\xFF\xE0", 4) + "not really pixels";
  for (auto [name, bytes] :
       {std::pair<const char*, const std::string*>{"wood grain.png", &png}, {"light.jpg", &jpg}}) {
    std::FILE* f = std::fopen((dir / name).c_str(), "wb");
    ASSERT_TRUE(f);
    std::fwrite(bytes->data(), 1, bytes->size(), f);
    std::fclose(f);
  }
  Read tri = read(two_layer_glb(R"({"uri":"light.png"})"));
  ASSERT_TRUE(tri.status.ok());
  Document a = tri.doc;
  a.materials[0].primary.texture.file = "wood grain.png";
  a.materials[0].secondary.texture.file = "light.jpg";
  GltfWriteOptions wo;
  wo.texture_directory = dir.string();
  std::string bytes;
  Status ws = write_gltf(a, wo, &bytes);
  ASSERT_TRUE(ws.ok()) << ws.message;
  Read r = read(bytes, "rt.glb");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Material* m = find_material(r.doc, r.doc.objects[0].material_id);
  ASSERT_TRUE(m);
  ASSERT_EQ(m->primary.flag, Flag::Yes);
  EXPECT_EQ(*m->primary.texture.file, "wood grain.png");
  ASSERT_EQ(m->secondary.flag, Flag::Yes);
  EXPECT_EQ(*m->secondary.texture.file, "light.jpg");
  EXPECT_EQ(*m->secondary.texture.channel, 5);
  ASSERT_EQ(r.images.size(), 2u);
  for (const GltfSideFile& f : r.images)
    EXPECT_EQ(f.bytes, f.name == "light.jpg" ? jpg : png) << f.name;
  std::filesystem::remove_all(dir);
}

TEST(GltfRoundTrip, RealFilesPlain) {
  round_trip(GltfCompression::None);
}
TEST(GltfRoundTrip, RealFilesDraco) {
  round_trip(GltfCompression::Draco);
}
TEST(GltfRoundTrip, RealFilesQuantized) {
  round_trip(GltfCompression::Quantize);
}
TEST(GltfRoundTrip, RealFilesMeshopt) {
  round_trip(GltfCompression::Meshopt);
}

} // namespace
