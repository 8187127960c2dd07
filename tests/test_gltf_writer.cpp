// The glTF writer (aam/gltf.h): every expectation comes from the document
// itself (its triangles, masks, groups and positions) or from decoding the
// output with the codecs' own decoders (draco::Decoder,
// meshopt_decodeVertexBuffer / meshopt_decodeIndexBuffer, Debian's
// draco_decoder), never from the writer's own numbers.
#include "cli_run.h"
#include "test_paths.h"

#include <aam/aamio.h>
#include <aam/gltf.h>
#include <aam/mesh_formats.h>
#include <aam/queries.h>

#include <draco/compression/decode.h>
#include <gtest/gtest.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

namespace aam {
namespace {

using nlohmann::json;
using testing::TempDir;

Document load(const std::string& path) {
  std::string why;
  std::optional<std::string> bytes = read_bytes(path, &why);
  EXPECT_TRUE(bytes) << path << ": " << why;
  ReadOptions options;
  options.file_name = path;
  ReadResult r = read_memory(bytes ? *bytes : "", options);
  EXPECT_TRUE(r.ok()) << path;
  return r.ok() ? std::move(*r.document) : Document{};
}

/// Flat normals, one per corner (what the normals filter gives for mask 0):
/// so that NORMAL is exercised without the filters layer.
void add_flat_normals(Document& doc) {
  for (Object& o : doc.objects) {
    o.normals.clear();
    for (Group& g : o.groups) {
      g.normal_indices.clear();
      for (const Triangle& t : g.triangles) {
        const Vec3 a = o.positions[t.v[0]], b = o.positions[t.v[1]], c = o.positions[t.v[2]];
        const Vec3 u{b.x - a.x, b.y - a.y, b.z - a.z}, v{c.x - a.x, c.y - a.y, c.z - a.z};
        o.normals.push_back({u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x});
        const uint32_t n = uint32_t(o.normals.size() - 1);
        g.normal_indices.push_back({n, n, n});
      }
    }
  }
}

/// A parsed glb: its JSON and BIN chunk, checked against the container
/// layout of the glTF 2.0 spec.
struct Glb {
  json doc;
  std::string bin;
};

uint32_t u32(const std::string& s, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

Glb parse_glb(const std::string& bytes) {
  Glb g;
  EXPECT_GE(bytes.size(), 20u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  EXPECT_EQ(u32(bytes, 4), 2u);
  EXPECT_EQ(u32(bytes, 8), bytes.size());
  const uint32_t json_length = u32(bytes, 12);
  EXPECT_EQ(u32(bytes, 16), 0x4E4F534Au);
  EXPECT_EQ(json_length % 4, 0u);
  g.doc = json::parse(bytes.substr(20, json_length));
  const size_t bin_at = 20 + json_length;
  if (bin_at < bytes.size()) {
    const uint32_t bin_length = u32(bytes, bin_at);
    EXPECT_EQ(u32(bytes, bin_at + 4), 0x004E4942u);
    EXPECT_EQ(bin_length % 4, 0u);
    g.bin = bytes.substr(bin_at + 8, bin_length);
    EXPECT_EQ(bin_at + 8 + bin_length, bytes.size());
  }
  return g;
}

/// The bytes of each bufferView as a loader sees them: plain, or the
/// meshopt stream decoded with meshoptimizer's decoders.
std::vector<std::string> view_bytes(const Glb& g) {
  std::vector<std::string> out;
  for (const json& v : g.doc.value("bufferViews", json::array())) {
    const size_t length = v["byteLength"];
    if (v.contains("extensions") && v["extensions"].contains("EXT_meshopt_compression")) {
      const json& e = v["extensions"]["EXT_meshopt_compression"];
      EXPECT_EQ(e["buffer"], 0);
      const size_t stride = e["byteStride"], count = e["count"], at = e["byteOffset"], size = e["byteLength"];
      std::string data(count * stride, '\0');
      const auto* src = reinterpret_cast<const unsigned char*>(g.bin.data() + at);
      // the bitstream headers the extension specifies: 0xa0 attributes,
      // 0xe1 triangles (index codec version 1)
      EXPECT_EQ(size > 0 ? src[0] : 0, e["mode"] == "ATTRIBUTES" ? 0xa0 : 0xe1) << e["mode"];
      int rc = 0;
      if (e["mode"] == "ATTRIBUTES")
        rc = meshopt_decodeVertexBuffer(data.data(), count, stride, src, size);
      else if (stride == 2)
        rc = meshopt_decodeIndexBuffer(reinterpret_cast<uint16_t*>(data.data()), count, src, size);
      else
        rc = meshopt_decodeIndexBuffer(reinterpret_cast<uint32_t*>(data.data()), count, src, size);
      EXPECT_EQ(rc, 0) << "meshopt could not decode a view";
      if (e.value("filter", "NONE") == "OCTAHEDRAL") meshopt_decodeFilterOct(data.data(), count, stride);
      EXPECT_EQ(data.size(), length);
      out.push_back(data);
    } else {
      const size_t at = v.value("byteOffset", 0);
      EXPECT_LE(at + length, g.bin.size());
      out.push_back(g.bin.substr(at, length));
    }
  }
  return out;
}

/// Accessor `index` as doubles (normalized ones dequantized as glTF says).
std::vector<double> read_accessor(const Glb& g, const std::vector<std::string>& views, int index) {
  const json& a = g.doc["accessors"][size_t(index)];
  const int type = a["componentType"];
  const std::string kind = a["type"];
  const size_t components = kind == "SCALAR" ? 1 : kind == "VEC2" ? 2 : kind == "VEC3" ? 3 : 4;
  const size_t size = type == 5126 || type == 5125 ? 4 : type == 5122 || type == 5123 ? 2 : 1;
  const json& view = g.doc["bufferViews"][size_t(a["bufferView"].get<int>())];
  const size_t stride = view.value("byteStride", components * size);
  const std::string& bytes = views[size_t(a["bufferView"].get<int>())];
  const bool normalized = a.value("normalized", false);
  std::vector<double> out;
  const size_t count = a["count"];
  for (size_t i = 0; i < count; ++i)
    for (size_t c = 0; c < components; ++c) {
      const char* p = bytes.data() + a.value("byteOffset", 0) + i * stride + c * size;
      double v = 0;
      switch (type) {
      case 5126: {
        float f;
        std::memcpy(&f, p, 4);
        v = f;
        break;
      }
      case 5125: {
        uint32_t x;
        std::memcpy(&x, p, 4);
        v = x;
        break;
      }
      case 5123: {
        uint16_t x;
        std::memcpy(&x, p, 2);
        v = normalized ? x / 65535.0 : x;
        break;
      }
      case 5122: {
        int16_t x;
        std::memcpy(&x, p, 2);
        v = normalized ? std::max(x / 32767.0, -1.0) : x;
        break;
      }
      case 5121: {
        uint8_t x;
        std::memcpy(&x, p, 1);
        v = normalized ? x / 255.0 : x;
        break;
      }
      case 5120: {
        int8_t x;
        std::memcpy(&x, p, 1);
        v = normalized ? std::max(x / 127.0, -1.0) : x;
        break;
      }
      }
      out.push_back(v);
    }
  return out;
}

/// A triangle as a loader rebuilds it: corner positions (world, node
/// transforms applied), its mask and group from the custom attributes.
struct Corner3 {
  std::array<std::array<double, 3>, 3> p;
  uint32_t smoothing;
  uint32_t group;
};

/// The node carrying each mesh and its translation/scale (the writer uses
/// no rotation and nests mesh nodes one level below object nodes at most).
std::map<int, std::pair<std::array<double, 3>, std::array<double, 3>>> mesh_transforms(const json& doc) {
  std::map<int, std::pair<std::array<double, 3>, std::array<double, 3>>> out;
  for (const json& n : doc["nodes"])
    if (n.contains("mesh")) {
      std::array<double, 3> t{0, 0, 0}, s{1, 1, 1};
      if (n.contains("translation"))
        for (int a = 0; a < 3; ++a)
          t[a] = n["translation"][a];
      if (n.contains("scale"))
        for (int a = 0; a < 3; ++a)
          s[a] = n["scale"][a];
      out[n["mesh"]] = {t, s};
    }
  return out;
}

/// `target` >= 0: the positions of that morph target at weight 1.
std::vector<Corner3> triangles_of_mesh(const Glb& g, const std::vector<std::string>& views, int mesh,
                                       int target = -1) {
  std::vector<Corner3> out;
  const auto [t, s] = mesh_transforms(g.doc)[mesh];
  for (const json& prim : g.doc["meshes"][size_t(mesh)]["primitives"]) {
    std::vector<double> pos = read_accessor(g, views, prim["attributes"]["POSITION"]);
    if (target >= 0) {
      const std::vector<double> delta = read_accessor(g, views, prim["targets"][size_t(target)]["POSITION"]);
      EXPECT_EQ(delta.size(), pos.size());
      for (size_t i = 0; i < pos.size() && i < delta.size(); ++i)
        pos[i] += delta[i];
    }
    const std::vector<double> sm = read_accessor(g, views, prim["attributes"]["_AAM_SMOOTHING"]);
    const std::vector<double> gr = read_accessor(g, views, prim["attributes"]["_AAM_GROUP"]);
    const std::vector<double> idx = read_accessor(g, views, prim["indices"]);
    for (size_t i = 0; i + 2 < idx.size(); i += 3) {
      Corner3 c{};
      for (int k = 0; k < 3; ++k) {
        const size_t v = size_t(idx[i + k]);
        for (int a = 0; a < 3; ++a)
          c.p[k][a] = pos[v * 3 + a] * s[a] + t[a];
        const uint32_t mask = uint32_t(sm[v * 2]) | uint32_t(sm[v * 2 + 1]) << 16;
        if (k == 0) {
          c.smoothing = mask;
          c.group = uint32_t(int32_t(int16_t(uint16_t(gr[v]))));
        } else {
          EXPECT_EQ(mask, c.smoothing) << "a triangle's corners disagree on _AAM_SMOOTHING";
          EXPECT_EQ(uint32_t(int32_t(int16_t(uint16_t(gr[v])))), c.group)
              << "a triangle's corners disagree on _AAM_GROUP";
        }
      }
      out.push_back(c);
    }
  }
  return out;
}

/// The object's own triangles in the same form, and a check that the
/// glTF ones are the same multiset within `tolerance` per coordinate.
void expect_same_triangles(const Object& o, const std::vector<Corner3>& got, double tolerance) {
  std::vector<Corner3> want;
  for (const Group& g : o.groups)
    for (const Triangle& t : g.triangles) {
      Corner3 c{};
      for (int k = 0; k < 3; ++k)
        c.p[k] = {o.positions[t.v[k]].x, o.positions[t.v[k]].y, o.positions[t.v[k]].z};
      c.smoothing = t.smoothing;
      c.group = uint32_t(g.id);
      want.push_back(c);
    }
  ASSERT_EQ(got.size(), want.size()) << o.name;
  // Same order (the writer keeps the group and triangle order within a
  // primitive, and primitives in order of first group): compare after a
  // sort by (group, smoothing, first corner) to be independent of it.
  auto key = [](const Corner3& c) { return std::make_tuple(c.group, c.smoothing, c.p[0][0], c.p[0][1]); };
  auto by_key = [&](const Corner3& a, const Corner3& b) { return key(a) < key(b); };
  // note: with quantization the sort keys move; match greedily instead.
  std::vector<bool> used(want.size(), false);
  for (const Corner3& c : got) {
    bool found = false;
    for (size_t i = 0; i < want.size() && !found; ++i) {
      if (used[i] || want[i].group != c.group || want[i].smoothing != c.smoothing) continue;
      // meshopt's index codec may rotate a triangle's corners (keeping
      // its winding): any rotation matches, a flip does not.
      for (int r = 0; r < 3 && !found; ++r) {
        bool close = true;
        for (int k = 0; k < 3; ++k)
          for (int a = 0; a < 3; ++a)
            close = close && std::abs(want[i].p[(k + r) % 3][a] - c.p[k][a]) <= tolerance;
        if (close) found = used[i] = true;
      }
    }
    ASSERT_TRUE(found) << o.name << ": a glTF triangle matches none of the object's (tolerance " << tolerance
                       << "): (" << c.p[0][0] << ", " << c.p[0][1] << ", " << c.p[0][2] << "), (" << c.p[1][0]
                       << ", " << c.p[1][1] << ", " << c.p[1][2] << "), (" << c.p[2][0] << ", " << c.p[2][1]
                       << ", " << c.p[2][2] << "), mask " << c.smoothing << ", group " << c.group;
  }
  (void)by_key;
}

std::string write(const Document& doc, GltfCompression c, std::vector<GltfSideFile>* drc = nullptr,
                  bool binary = true, bool fallback = false) {
  GltfWriteOptions o;
  o.binary = binary;
  o.compression = c;
  o.draco_fallback = fallback;
  o.generator_version = "test";
  std::string out;
  const Status s = write_gltf(doc, o, &out, drc);
  EXPECT_TRUE(s.ok()) << s.message;
  return out;
}

double position_step(const Object& o, int bits) {
  const Box b = object_box(o);
  const double extent =
      std::max({double(b.max.x) - b.min.x, double(b.max.y) - b.min.y, double(b.max.z) - b.min.z});
  return extent / ((1 << bits) - 1);
}

void check_structure(const Glb& g, const Document& doc) {
  EXPECT_EQ(g.doc["asset"]["version"], "2.0");
  EXPECT_EQ(g.doc["asset"]["generator"], "aamopt test");
  for (const json& v : g.doc.value("bufferViews", json::array())) {
    EXPECT_EQ(v.value("byteOffset", 0) % 4, 0);
    if (v.contains("byteStride")) {
      EXPECT_EQ(v["byteStride"].get<int>() % 4, 0);
    }
  }
  // Nodes named after objects, one mesh per object with triangles.
  std::vector<std::string> names;
  for (const json& n : g.doc["nodes"])
    names.push_back(n["name"]);
  for (const Object& o : doc.objects)
    EXPECT_NE(std::find(names.begin(), names.end(), o.name), names.end()) << o.name;
}

TEST(GltfWriter, PlainGlbKeepsEveryTriangleMaskAndGroup) {
  for (const char* name : {"multimaterial_box.aam", "boxes.aam", "character.aam"}) {
    SCOPED_TRACE(name);
    Document doc = load(testing::data_dir() + "/spec/" + name);
    add_flat_normals(doc);
    const Glb g = parse_glb(write(doc, GltfCompression::None));
    check_structure(g, doc);
    const std::vector<std::string> views = view_bytes(g);
    int mesh = 0;
    for (const Object& o : doc.objects) {
      if (o.triangle_count() == 0) continue;
      expect_same_triangles(o, triangles_of_mesh(g, views, mesh++), 0.0);
    }
    // POSITION min/max are the accessor's own extremes.
    for (const json& m : g.doc["meshes"])
      for (const json& p : m["primitives"]) {
        const int a = p["attributes"]["POSITION"];
        const std::vector<double> pos = read_accessor(g, views, a);
        for (int c = 0; c < 3; ++c) {
          double lo = HUGE_VAL, hi = -HUGE_VAL;
          for (size_t i = size_t(c); i < pos.size(); i += 3)
            lo = std::min(lo, pos[i]), hi = std::max(hi, pos[i]);
          EXPECT_EQ(g.doc["accessors"][size_t(a)]["min"][c].get<double>(), lo);
          EXPECT_EQ(g.doc["accessors"][size_t(a)]["max"][c].get<double>(), hi);
        }
        EXPECT_TRUE(p["attributes"].contains("NORMAL"));
      }
  }
}

TEST(GltfWriter, NormalsAreTheTrianglesUnitNormalsWithinTheirBits) {
  Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  add_flat_normals(doc); // each corner's normal is its triangle's
  for (GltfCompression c : {GltfCompression::None, GltfCompression::Quantize, GltfCompression::Meshopt}) {
    SCOPED_TRACE(int(c));
    const Glb g = parse_glb(write(doc, c));
    const std::vector<std::string> views = view_bytes(g);
    // 10 bits: a step of 1/511 per component; the octahedral filter's
    // renormalization can add one more, and 16-bit storage one 1/32767.
    const double tolerance = c == GltfCompression::None ? 1e-6 : 2.0 / 511 + 1.0 / 32767;
    for (const json& m : g.doc["meshes"])
      for (const json& p : m["primitives"]) {
        const std::vector<double> pos = read_accessor(g, views, p["attributes"]["POSITION"]);
        const std::vector<double> nor = read_accessor(g, views, p["attributes"]["NORMAL"]);
        const std::vector<double> idx = read_accessor(g, views, p["indices"]);
        for (size_t t = 0; t + 2 < idx.size(); t += 3) {
          const size_t a = size_t(idx[t]), b = size_t(idx[t + 1]), cc = size_t(idx[t + 2]);
          double u[3], v[3], f[3];
          for (int k = 0; k < 3; ++k)
            u[k] = pos[b * 3 + k] - pos[a * 3 + k], v[k] = pos[cc * 3 + k] - pos[a * 3 + k];
          f[0] = u[1] * v[2] - u[2] * v[1], f[1] = u[2] * v[0] - u[0] * v[2],
          f[2] = u[0] * v[1] - u[1] * v[0];
          const double len = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
          if (len == 0) continue;
          for (size_t corner : {a, b, cc})
            for (int k = 0; k < 3; ++k)
              EXPECT_NEAR(nor[corner * 3 + k], f[k] / len, tolerance);
        }
      }
  }
}

TEST(GltfWriter, OnePrimitivePerSubMaterialAsXvrPicksIt) {
  Document doc = load(testing::data_dir() + "/spec/multimaterial_box.aam");
  const Glb g = parse_glb(write(doc, GltfCompression::None));
  // Distinct (sub-)materials the groups select, counted here with
  // group_material (id mod NSubs), and the glTF material names they get.
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    std::vector<const Material*> distinct;
    for (const Group& gr : doc.objects[i].groups)
      if (!gr.triangles.empty() && std::find(distinct.begin(), distinct.end(),
                                             group_material(doc, doc.objects[i], gr)) == distinct.end())
        distinct.push_back(group_material(doc, doc.objects[i], gr));
    const json& prims = g.doc["meshes"][i]["primitives"];
    EXPECT_EQ(prims.size(), distinct.size());
    for (size_t k = 0; k < prims.size() && k < distinct.size(); ++k)
      if (distinct[k] && distinct[k]->name) {
        EXPECT_EQ(g.doc["materials"][prims[k]["material"].get<size_t>()]["name"], *distinct[k]->name);
      }
  }
}

TEST(GltfWriter, LightingMapIsMozLightmapOnTexcoord1AndVFlipped) {
  // The lighting maps boxes.aam names, as PNG files (a map is written only
  // when it can be embedded).
  TempDir dir;
  for (const char* name : {"Box01LightingMap.jpg", "Box02LightingMap.jpg"})
    testing::write_file(dir / name, std::string("\x89PNG\r\n\x1a\n", 8) + name);
  Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  GltfWriteOptions o;
  o.texture_directory = dir.str();
  std::string out;
  ASSERT_TRUE(write_gltf(doc, o, &out).ok());
  const Glb g = parse_glb(out);
  const std::vector<std::string> views = view_bytes(g);
  bool lightmap = false;
  for (const json& m : g.doc["materials"])
    if (m.contains("extensions") && m["extensions"].contains("MOZ_lightmap")) {
      lightmap = true;
      EXPECT_EQ(m["extensions"]["MOZ_lightmap"]["texCoord"], 1);
    }
  EXPECT_TRUE(lightmap);
  // Every TEXCOORD_1 value is 1 - v of some TV_List entry.
  for (size_t i = 0; i < doc.objects.size(); ++i)
    for (const json& p : g.doc["meshes"][i]["primitives"]) {
      if (!p["attributes"].contains("TEXCOORD_1")) continue;
      EXPECT_TRUE(p["attributes"].contains("TEXCOORD_0")); // glTF: indices start at 0
      const std::vector<double> uv = read_accessor(g, views, p["attributes"]["TEXCOORD_1"]);
      for (size_t k = 0; k < uv.size(); k += 2) {
        bool found = false;
        for (const Vec2& t : doc.objects[i].tex_coords)
          found = found || (float(uv[k]) == t.x && float(uv[k + 1]) == 1.0f - t.y);
        EXPECT_TRUE(found);
      }
    }
  EXPECT_NE(std::find(g.doc["extensionsUsed"].begin(), g.doc["extensionsUsed"].end(), "MOZ_lightmap"),
            g.doc["extensionsUsed"].end());
}

TEST(GltfWriter, PngAndJpegTexturesAreEmbeddedOthersLeftOutWithANote) {
  // boxes.aam names opengl_logo.jpg (Tx of material 1) and two lighting
  // maps (TS); here the first is a JPEG, Box01's map a PNG written in upper
  // case (found without case, as XVR does), Box02's map a BMP.
  TempDir dir;
  const std::string jpeg = std::string("\xFF\xD8\xFF\xE0", 4) + "jpeg body";
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "png body";
  testing::write_file(dir / "opengl_logo.jpg", jpeg);
  testing::write_file(dir / "BOX01LIGHTINGMAP.JPG", png);
  testing::write_file(dir / "Box02LightingMap.jpg", "BM a bitmap");
  Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  GltfWriteOptions o;
  o.texture_directory = dir.str();
  std::vector<std::string> notes;
  std::string out;
  ASSERT_TRUE(write_gltf(doc, o, &out, nullptr, &notes).ok());
  const Glb g = parse_glb(out);
  const std::vector<std::string> views = view_bytes(g);
  std::map<std::string, std::pair<std::string, std::string>> images; // name -> (mime, bytes)
  for (const json& i : g.doc["images"]) {
    EXPECT_FALSE(i.contains("uri"));
    images[i["name"]] = {i["mimeType"], views.at(i["bufferView"].get<size_t>())};
  }
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images["opengl_logo.jpg"], std::make_pair(std::string("image/jpeg"), jpeg));
  EXPECT_EQ(images["Box01LightingMap.jpg"], std::make_pair(std::string("image/png"), png));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("Box02LightingMap.jpg"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("neither PNG nor JPEG"), std::string::npos) << notes[0];
  // Without a directory nothing is looked up: no image, a note each.
  notes.clear();
  o.texture_directory.clear();
  ASSERT_TRUE(write_gltf(doc, o, &out, nullptr, &notes).ok());
  EXPECT_FALSE(parse_glb(out).doc.contains("images"));
  EXPECT_EQ(notes.size(), 3u);
}

TEST(GltfWriter, SameBytesTwiceAndGltfHoldsTheSameBuffer) {
  Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  for (GltfCompression c :
       {GltfCompression::None, GltfCompression::Quantize, GltfCompression::Meshopt, GltfCompression::Draco})
    EXPECT_EQ(write(doc, c), write(doc, c));
  const Glb g = parse_glb(write(doc, GltfCompression::None));
  const json text = json::parse(write(doc, GltfCompression::None, nullptr, false));
  const std::string uri = text["buffers"][0]["uri"];
  const std::string prefix = "data:application/octet-stream;base64,";
  ASSERT_EQ(uri.compare(0, prefix.size(), prefix), 0);
  // Decode the base64 here.
  std::string bin;
  uint32_t acc = 0;
  int bits = 0;
  for (char ch : uri.substr(prefix.size())) {
    const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = std::strchr(digits, ch);
    if (ch == '=' || !at) break;
    acc = acc << 6 | uint32_t(at - digits);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bin += char((acc >> bits) & 0xFF);
    }
  }
  EXPECT_EQ(bin, g.bin);
}

TEST(GltfWriter, QuantizedPositionsWithinTheGridStep) {
  Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  add_flat_normals(doc);
  for (GltfCompression c : {GltfCompression::Quantize, GltfCompression::Meshopt}) {
    const Glb g = parse_glb(write(doc, c));
    check_structure(g, doc);
    const json& required = g.doc["extensionsRequired"];
    EXPECT_NE(std::find(required.begin(), required.end(), "KHR_mesh_quantization"), required.end());
    if (c == GltfCompression::Meshopt) {
      EXPECT_NE(std::find(required.begin(), required.end(), "EXT_meshopt_compression"), required.end());
      EXPECT_TRUE(g.doc["buffers"][1]["extensions"]["EXT_meshopt_compression"]["fallback"].get<bool>());
      EXPECT_FALSE(g.doc["buffers"][1].contains("uri"));
    }
    const std::vector<std::string> views = view_bytes(g);
    for (size_t i = 0; i < doc.objects.size(); ++i)
      // half a step of rounding, plus float rounding of the transform
      expect_same_triangles(doc.objects[i], triangles_of_mesh(g, views, int(i)),
                            position_step(doc.objects[i], 14) * 0.5 * 1.001 + 1e-6);
  }
}

/// The Draco stream of a primitive, decoded with Draco's decoder.
std::unique_ptr<draco::Mesh> decode_draco(const std::string& bytes) {
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  draco::Decoder decoder;
  auto result = decoder.DecodeMeshFromBuffer(&buffer);
  EXPECT_TRUE(result.ok()) << result.status().error_msg();
  return result.ok() ? std::move(result).value() : nullptr;
}

TEST(GltfWriter, DracoDecodesToTheTrianglesWithinTheQuantizationBound) {
  Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  add_flat_normals(doc);
  for (bool fallback : {false, true}) {
    const Glb g = parse_glb(write(doc, GltfCompression::Draco, nullptr, true, fallback));
    check_structure(g, doc);
    const bool required = g.doc.contains("extensionsRequired");
    EXPECT_EQ(required, !fallback);
    for (size_t i = 0; i < doc.objects.size(); ++i) {
      const Object& o = doc.objects[i];
      std::vector<Corner3> got;
      for (const json& p : g.doc["meshes"][i]["primitives"]) {
        const json& ext = p["extensions"]["KHR_draco_mesh_compression"];
        const json& view = g.doc["bufferViews"][ext["bufferView"].get<size_t>()];
        auto mesh = decode_draco(g.bin.substr(view["byteOffset"], view["byteLength"]));
        ASSERT_TRUE(mesh);
        EXPECT_EQ(g.doc["accessors"][p["indices"].get<size_t>()]["count"].get<size_t>(),
                  mesh->num_faces() * 3);
        EXPECT_EQ(g.doc["accessors"][p["attributes"]["POSITION"].get<size_t>()]["count"].get<size_t>(),
                  mesh->num_points());
        const draco::PointAttribute* pos = mesh->GetAttributeByUniqueId(ext["attributes"]["POSITION"]);
        const draco::PointAttribute* sm = mesh->GetAttributeByUniqueId(ext["attributes"]["_AAM_SMOOTHING"]);
        const draco::PointAttribute* gr = mesh->GetAttributeByUniqueId(ext["attributes"]["_AAM_GROUP"]);
        ASSERT_TRUE(pos && sm && gr);
        for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
          Corner3 c{};
          for (int k = 0; k < 3; ++k) {
            const draco::PointIndex pi = mesh->face(f)[k];
            float xyz[3];
            uint16_t s2[2], g1;
            pos->GetMappedValue(pi, xyz);
            sm->GetMappedValue(pi, s2);
            gr->GetMappedValue(pi, &g1);
            c.p[k] = {xyz[0], xyz[1], xyz[2]};
            c.smoothing = uint32_t(s2[0]) | uint32_t(s2[1]) << 16;
            c.group = uint32_t(int32_t(int16_t(g1)));
          }
          got.push_back(c);
        }
      }
      // Draco quantizes over the primitive's own box: the object's bounds it.
      expect_same_triangles(o, got, position_step(o, 14) * 1.001 + 1e-6);
    }
  }
}

TEST(GltfWriter, DrcFilesDecodeWithDebiansDracoDecoder) {
  Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  std::vector<GltfSideFile> drc;
  write(doc, GltfCompression::Draco, &drc);
  ASSERT_EQ(drc.size(), doc.objects.size());
  for (size_t i = 0; i < drc.size(); ++i) {
    auto mesh = decode_draco(drc[i].bytes);
    ASSERT_TRUE(mesh);
    EXPECT_EQ(mesh->num_faces(), doc.objects[i].triangle_count());
  }
  if (!std::filesystem::exists("/usr/bin/draco_decoder"))
    GTEST_SKIP() << "/usr/bin/draco_decoder (Debian package draco) is absent";
  TempDir dir;
  for (size_t i = 0; i < drc.size(); ++i) {
    testing::write_file(dir / drc[i].name, drc[i].bytes);
    const std::string cmd = "/usr/bin/draco_decoder -i '" + (dir / drc[i].name) + "' -o '" +
                            (dir / (drc[i].name + ".obj")) + "' > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream obj(dir / (drc[i].name + ".obj"));
    size_t faces = 0;
    for (std::string line; std::getline(obj, line);)
      faces += line.rfind("f ", 0) == 0;
    EXPECT_EQ(faces, doc.objects[i].triangle_count()) << drc[i].name;
  }
}

TEST(GltfWriter, FullFramesAreMorphTargetsWithAStepAnimation) {
  const Document doc = load(testing::data_dir() + "/spec/multiframe_box.aam");
  ASSERT_EQ(doc.animation_mode, AnimationMode::Full);
  ASSERT_GT(doc.frame_labels.size(), 1u);
  for (GltfCompression c : {GltfCompression::None, GltfCompression::Quantize, GltfCompression::Meshopt}) {
    SCOPED_TRACE(int(c));
    const Glb g = parse_glb(write(doc, c));
    const std::vector<std::string> views = view_bytes(g);
    for (size_t i = 0; i < doc.objects.size(); ++i) {
      ASSERT_EQ(g.doc["meshes"][i]["weights"].size(), doc.frame_labels.size() - 1);
      for (size_t k = 1; k < doc.frame_labels.size(); ++k) {
        Object frame = doc.objects[i];
        frame.positions = doc.objects[i].frame_positions[k - 1];
        const double tolerance =
            c == GltfCompression::None
                ? 1e-3 * position_step(frame, 14)
                : position_step(doc.objects[i], 14) * 0.5 * 1.001 + position_step(frame, 14) * 1e-3;
        expect_same_triangles(frame, triangles_of_mesh(g, views, int(i), int(k - 1)), tolerance);
      }
    }
    // One STEP channel per animated node; at frame k's time (label / 30)
    // target k-1 has weight 1.
    const json& anim = g.doc["animations"][0];
    ASSERT_EQ(anim["channels"].size(), doc.objects.size());
    const json& sampler = anim["samplers"][0];
    EXPECT_EQ(sampler["interpolation"], "STEP");
    const std::vector<double> times = read_accessor(g, views, sampler["input"]);
    const std::vector<double> weights = read_accessor(g, views, sampler["output"]);
    const size_t n = doc.frame_labels.size();
    ASSERT_EQ(times.size(), n);
    ASSERT_EQ(weights.size(), n * (n - 1));
    for (size_t k = 0; k < n; ++k) {
      EXPECT_FLOAT_EQ(times[k], (doc.frame_labels[k] - doc.frame_labels[0]) / 30.0);
      for (size_t t = 0; t + 1 < n; ++t)
        EXPECT_EQ(weights[k * (n - 1) + t], k > 0 && t == k - 1 ? 1.0 : 0.0);
    }
  }
}

TEST(GltfWriter, ParentsNestNodesAndTheDequantizationStaysOffTheChildren) {
  Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  ASSERT_GE(doc.objects.size(), 2u);
  doc.objects[1].parent = doc.objects[0].id;
  doc.objects[0].transform = std::array<float, 15>{1, 0, 0, 0, 1, 0, 0, 0, 1, 5, 6, 7, 1, 1, 1};
  for (GltfCompression c : {GltfCompression::None, GltfCompression::Quantize}) {
    const Glb g = parse_glb(write(doc, c));
    EXPECT_EQ(g.doc["scenes"][0]["nodes"], json::array({0}));
    const json& parent = g.doc["nodes"][0];
    EXPECT_EQ(parent["name"], doc.objects[0].name);
    EXPECT_EQ(parent["extras"]["AAM_TM"][9], 5.0);
    const json& children = parent["children"];
    EXPECT_NE(std::find(children.begin(), children.end(), 1), children.end());
    if (c == GltfCompression::Quantize) {
      // the parent's mesh is on a child node of its own, with the grid's
      // transform; the parent itself has none
      EXPECT_FALSE(parent.contains("mesh"));
      EXPECT_FALSE(parent.contains("scale"));
      EXPECT_EQ(children.size(), 2u);
    }
    const std::vector<std::string> views = view_bytes(g);
    for (size_t i = 0; i < doc.objects.size(); ++i)
      expect_same_triangles(
          doc.objects[i], triangles_of_mesh(g, views, int(i)),
          c == GltfCompression::None ? 0.0 : position_step(doc.objects[i], 14) * 0.5 * 1.001 + 1e-6);
  }
}

/// The largest distance of a primitive's TEXCOORD_1 from the nearest
/// flipped TV_List entry, over the document; -1 when a set is not quantized.
double uv1_error(const Document& doc, const GltfWriteOptions& o) {
  std::string out;
  EXPECT_TRUE(write_gltf(doc, o, &out).ok());
  const Glb g = parse_glb(out);
  const std::vector<std::string> views = view_bytes(g);
  double worst = 0;
  for (size_t i = 0; i < doc.objects.size(); ++i)
    for (const json& p : g.doc["meshes"][i]["primitives"]) {
      if (!p["attributes"].contains("TEXCOORD_1")) continue;
      const int a = p["attributes"]["TEXCOORD_1"];
      if (g.doc["accessors"][size_t(a)]["componentType"] != 5123) return -1;
      const std::vector<double> uv = read_accessor(g, views, a);
      for (size_t k = 0; k < uv.size(); k += 2) {
        double best = HUGE_VAL;
        for (const Vec2& t : doc.objects[i].tex_coords)
          best = std::min(best, std::max(std::abs(uv[k] - t.x), std::abs(uv[k + 1] - (1.0 - double(t.y)))));
        worst = std::max(worst, best);
      }
    }
  return worst;
}

TEST(GltfWriter, LightmapResolutionRaisesTheUvBits) {
  Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  GltfWriteOptions o;
  o.compression = GltfCompression::Quantize;
  const double coarse = uv1_error(doc, o); // 12 bits
  if (coarse < 0) GTEST_SKIP() << "boxes.aam's lighting-map UVs leave 0..1: kept as floats";
  EXPECT_LE(coarse, 0.5 / 4095 + 0.5 / 65535 + 1e-9);
  o.lightmap_resolution = 16384; // log2 + 2 = 16 bits
  const double fine = uv1_error(doc, o);
  EXPECT_LE(fine, 0.5 / 65535 + 1e-9);
  EXPECT_LT(fine, coarse);
}

TEST(GltfWriter, OutputIsSniffedAsGltfAndNamedByExtension) {
  const Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  const std::string glb = write(doc, GltfCompression::None);
  const std::string text = write(doc, GltfCompression::Meshopt, nullptr, false);
  EXPECT_EQ(sniff_format(glb, glb.size()), Format::Glb);
  EXPECT_EQ(sniff_format(std::string_view(text).substr(0, 4096), text.size()), Format::Gltf);
  EXPECT_EQ(sniff_format("  {\"accessors\": [", 100), Format::Gltf); // "asset" beyond the first bytes
  EXPECT_EQ(sniff_format("{\"foo\": 1}", 10), std::nullopt);
  EXPECT_EQ(format_from_path("a/B.GLB"), Format::Glb);
  EXPECT_EQ(format_from_path("b.gltf"), Format::Gltf);
  Document empty;
  const Glb g = parse_glb(write(empty, GltfCompression::Draco));
  EXPECT_FALSE(g.doc.contains("extensionsUsed"));
  EXPECT_TRUE(g.bin.empty());
}

TEST(GltfWriter, BadBitsAndBadIndicesAreErrors) {
  Document doc = load(testing::data_dir() + "/spec/boxes.aam");
  GltfWriteOptions o;
  o.compression = GltfCompression::Quantize;
  o.bits.position = 17;
  std::string out;
  EXPECT_EQ(write_gltf(doc, o, &out).code, Status::Code::InvalidInput);
  doc.objects[0].groups[0].triangles[0].v[0] = 1000000;
  EXPECT_EQ(write_gltf(doc, GltfWriteOptions{}, &out).code, Status::Code::InvalidInput);
}

TEST(GltfWriter, RealFilesInEveryMode) {
  AAM_REQUIRE_REAL_FILES();
  for (const std::string& path : testing::real_files()) {
    SCOPED_TRACE(path);
    Document doc = load(path);
    for (GltfCompression c : {GltfCompression::None, GltfCompression::Quantize, GltfCompression::Meshopt,
                              GltfCompression::Draco}) {
      const Glb g = parse_glb(write(doc, c));
      check_structure(g, doc);
      size_t triangles = 0;
      for (const json& m : g.doc.value("meshes", json::array()))
        for (const json& p : m["primitives"])
          triangles += g.doc["accessors"][p["indices"].get<size_t>()]["count"].get<size_t>() / 3;
      if (c != GltfCompression::Draco) {
        EXPECT_EQ(triangles, doc.triangle_count()) << int(c);
      }
      if (c == GltfCompression::Meshopt) view_bytes(g); // every stream decodes
    }
  }
}

TEST(GltfWriter, CliConvertsRealFilesInEveryMode) {
  AAM_REQUIRE_REAL_FILES();
  TempDir dir;
  for (const std::string& path : testing::real_files()) {
    for (const std::vector<std::string>& mode : std::vector<std::vector<std::string>>{
             {}, {"--quantize"}, {"--meshopt"}, {"--draco", "--draco-files", dir.str()}}) {
      std::vector<std::string> args{"convert", path, dir / "out.glb", "-q"};
      args.insert(args.end(), mode.begin(), mode.end());
      const testing::Outcome r = testing::run(args);
      EXPECT_EQ(r.code, 0) << path << " " << testing::describe(r);
      const Glb g = parse_glb(testing::read_file(dir / "out.glb"));
      for (const json& m : g.doc.value("meshes", json::array()))
        for (const json& p : m["primitives"])
          EXPECT_TRUE(p["attributes"].contains("NORMAL")) << path; // the normals filter ran
    }
  }
}

TEST(GltfWriter, CliBakedSceneGoesToGlbAndBackWithItsLightingMaps) {
  // A scene baked by aamopt has its lighting maps as PNG pages beside it:
  // a meshopt glb of it embeds them, and the glb converted back to AAM
  // writes them beside the new OUT, byte for byte the pages the bake made,
  // under the names its TS blocks give.
  TempDir dir;
  const std::string lit = dir / "lit.aam";
  testing::Outcome r = testing::run({"bake", testing::data_dir() + "/spec/boxes.aam", "-o", lit,
                                     "--resolution", "64", "--ao", "8", "--sun", "0.3,-0.5,0.8:1", "-q"});
  ASSERT_EQ(r.code, 0) << testing::describe(r);
  r = testing::run({"convert", lit, dir / "lit.glb", "--meshopt", "-q"});
  ASSERT_EQ(r.code, 0) << testing::describe(r);
  std::filesystem::create_directory(dir / "back");
  r = testing::run({"convert", dir / "lit.glb", dir / "back/back.aam", "-q"});
  ASSERT_EQ(r.code, 0) << testing::describe(r);
  for (const char* page : {"lit_lm_m0.png", "lit_lm_m1.png"}) {
    const std::string made = testing::read_file(dir / page);
    ASSERT_FALSE(made.empty()) << page;
    EXPECT_EQ(testing::read_file(dir / (std::string("back/") + page)), made) << page;
  }
  const Document back = load(dir / "back/back.aam");
  size_t lightmaps = 0;
  for (const Material& m : back.materials)
    if (m.secondary.flag == Flag::Yes && m.secondary.texture.file) {
      ++lightmaps;
      EXPECT_TRUE(std::filesystem::exists(dir / ("back/" + *m.secondary.texture.file)))
          << *m.secondary.texture.file;
    }
  EXPECT_EQ(lightmaps, 2u);
  r = testing::run({"validate", "--strict", dir / "back/back.aam"});
  EXPECT_EQ(r.code, 0) << testing::describe(r);
}

TEST(GltfWriter, CliUsageErrors) {
  TempDir dir;
  const std::string in = testing::data_dir() + "/spec/boxes.aam";
  const std::vector<std::vector<std::string>> bad{
      {"convert", in, dir / "a.obj", "--draco"},
      {"convert", in, dir / "a.glb", "--fallback"},
      {"convert", in, dir / "a.glb", "--bits", "position=14"},
      {"convert", in, dir / "a.glb", "--quantize", "--bits", "position=99"},
      {"convert", in, dir / "a.glb", "--quantize", "--bits", "colour=8"},
      {"convert", in, dir / "a.glb", "--draco", "--meshopt"},
      {"convert", in, dir / "a.glb", "--draco-files", dir.str()},
      {"convert", in, dir / "a.glb", "--binary"},
  };
  for (const auto& args : bad) {
    const testing::Outcome r = testing::run(args);
    EXPECT_EQ(r.code, 2) << args[3] << " " << testing::describe(r);
    EXPECT_FALSE(std::filesystem::exists(dir / "a.glb"));
  }
  const testing::Outcome ok = testing::run({"convert", in, dir / "a.gltf", "--draco", "--fallback"});
  EXPECT_EQ(ok.code, 0) << testing::describe(ok);
}

} // namespace
} // namespace aam
