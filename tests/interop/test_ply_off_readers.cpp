// The PLY and OFF readers of libaamio/interop (ply_reader.h, off_reader.h):
// hand-made files written inline with their documents counted by hand, the
// same meshes in ASCII and both binary byte orders, triangle strips decoded
// by hand, the hardening promises (counts checked against the bytes before
// any allocation, messages with locations, no hang, no throw), and the real
// scans of the shared corpus (skipped when it is absent).
#include "off_reader.h"
#include "plain_mesh.h"
#include "ply_reader.h"
#include "test_paths.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <vector>

// ---- the largest single allocation ---------------------------------------------

// A count the file cannot back must be refused before anything is sized by
// it; the tests below check that no allocation of more than a small size
// happens on such input, which catches a reserve() or resize() done before
// the check (it would ask for gigabytes).
static size_t g_largest_allocation = 0;

// note: out of line, so that the compiler does not pair an inlined free()
// with the operator new it sees at the call site (-Wmismatched-new-delete).
__attribute__((noinline)) void* operator new(size_t n) {
  if (n > g_largest_allocation) g_largest_allocation = n;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void* operator new[](size_t n) {
  return operator new(n);
}
__attribute__((noinline)) void operator delete(void* p) noexcept {
  std::free(p);
}
__attribute__((noinline)) void operator delete[](void* p) noexcept {
  std::free(p);
}
__attribute__((noinline)) void operator delete(void* p, size_t) noexcept {
  std::free(p);
}
__attribute__((noinline)) void operator delete[](void* p, size_t) noexcept {
  std::free(p);
}

namespace aam::interop {
namespace {

// ---- helpers ------------------------------------------------------------------------

struct Result {
  Status status;
  Document doc;
  MeshReadStats stats;
};

Result ply(const std::string& bytes, const std::string& name = "t.ply", bool lenient = false) {
  Result r;
  MeshReadOptions options;
  options.lenient = lenient;
  r.status = read_ply(bytes, name, "mesh", &r.doc, &r.stats, options);
  return r;
}
Result off(const std::string& bytes, const std::string& name = "t.off", bool lenient = false) {
  Result r;
  MeshReadOptions options;
  options.lenient = lenient;
  r.status = read_off(bytes, name, "mesh", &r.doc, &r.stats, options);
  return r;
}

using plain_mesh::expected;
using plain_mesh::tri;

// A description of a PLY file, written in any of the three encodings, so
// one mesh checks them all.
enum class Enc { Ascii, Little, Big };
const Enc kEncodings[] = {Enc::Ascii, Enc::Little, Enc::Big};
const char* enc_name(Enc e) {
  return e == Enc::Ascii ? "ascii" : e == Enc::Little ? "binary_little_endian" : "binary_big_endian";
}

struct Prop {
  std::string type; ///< value type (list: entry type)
  std::string name;
  std::string count = ""; ///< list length type; empty for a scalar
};
struct Elem {
  std::string name;
  std::vector<Prop> props;
  /// Per record, per property, its values (one for a scalar).
  std::vector<std::vector<std::vector<double>>> records;
};

constexpr bool kHostBig = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

template <class T> void put(std::string& out, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big != kHostBig) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

void put_value(std::string& out, const std::string& type, double v, Enc enc) {
  if (enc == Enc::Ascii) {
    char buf[64];
    if (type == "float" || type == "float32" || type == "double" || type == "float64")
      std::snprintf(buf, sizeof buf, "%.17g", v);
    else
      std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
    if (!out.empty() && out.back() != '\n') out += ' ';
    out += buf;
    return;
  }
  const bool big = enc == Enc::Big;
  if (type == "char" || type == "int8")
    put(out, static_cast<int8_t>(v), big);
  else if (type == "uchar" || type == "uint8")
    put(out, static_cast<uint8_t>(v), big);
  else if (type == "short" || type == "int16")
    put(out, static_cast<int16_t>(v), big);
  else if (type == "ushort" || type == "uint16")
    put(out, static_cast<uint16_t>(v), big);
  else if (type == "int" || type == "int32")
    put(out, static_cast<int32_t>(v), big);
  else if (type == "uint" || type == "uint32")
    put(out, static_cast<uint32_t>(static_cast<int64_t>(v)), big);
  else if (type == "float" || type == "float32")
    put(out, static_cast<float>(v), big);
  else if (type == "double" || type == "float64")
    put(out, v, big);
  else
    ADD_FAILURE() << "unknown type " << type;
}

std::string make_ply(const std::vector<Elem>& elems, Enc enc) {
  std::string out = "ply\nformat " + std::string(enc_name(enc)) + " 1.0\ncomment written by the test\n";
  for (const Elem& e : elems) {
    out += "element " + e.name + " " + std::to_string(e.records.size()) + "\n";
    for (const Prop& p : e.props)
      out += p.count.empty() ? "property " + p.type + " " + p.name + "\n"
                             : "property list " + p.count + " " + p.type + " " + p.name + "\n";
  }
  out += "end_header\n";
  std::string data;
  for (const Elem& e : elems)
    for (const auto& record : e.records) {
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Prop& p = e.props[k];
        if (!p.count.empty()) put_value(data, p.count, static_cast<double>(record[k].size()), enc);
        for (double v : record[k])
          put_value(data, p.type, v, enc);
      }
      if (enc == Enc::Ascii) data += '\n';
    }
  return out + data;
}

/// A vertex element of float x y z from positions.
Elem vertex_element(const std::vector<Vec3>& positions) {
  Elem e{"vertex", {{"float", "x"}, {"float", "y"}, {"float", "z"}}, {}};
  for (const Vec3& p : positions)
    e.records.push_back({{p.x}, {p.y}, {p.z}});
  return e;
}
Elem face_element(const std::vector<std::vector<double>>& faces, const std::string& count = "uchar",
                  const std::string& type = "int") {
  Elem e{"face", {{type, "vertex_indices", count}}, {}};
  for (const auto& f : faces)
    e.records.push_back({f});
  return e;
}

// The house: a square (quad), a roof (triangle), the whole outline as a
// pentagon, and a sixth vertex no face uses.
const std::vector<Vec3> kHouse = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0},
                                  {0, 2, 0}, {1, 3, 0}, {0.1f, -2.5e-3f, 1e10f}};
const std::vector<std::vector<double>> kHouseFaces = {{0, 1, 2, 3}, {3, 2, 4}, {0, 1, 2, 4, 3}};
// Fans from the first corner: (0,1,2) (0,2,3); (3,2,4); (0,1,2) (0,2,4) (0,4,3).
const std::vector<Triangle> kHouseTriangles = {tri(0, 1, 2), tri(0, 2, 3), tri(3, 2, 4),
                                               tri(0, 1, 2), tri(0, 2, 4), tri(0, 4, 3)};

const char* kHouseAscii = "ply\n"
                          "format ascii 1.0\n"
                          "comment a house\n"
                          "element vertex 6\n"
                          "property float x\n"
                          "property float y\n"
                          "property float z\n"
                          "element face 3\n"
                          "property list uchar int vertex_indices\n"
                          "end_header\n"
                          "0 0 0\n"
                          "2 0 0\n"
                          "2 2 0\n"
                          "0 2 0\n"
                          "1 3 0\n"
                          "0.1 -2.5e-3 1e10\n"
                          "4 0 1 2 3\n"
                          "3 3 2 4\n"
                          "5 0 1 2 4 3\n";

// ---- PLY: the document ----------------------------------------------------------------

TEST(PlyReader, AsciiHouseGivesTheHandCountedDocument) {
  Result r = ply(kHouseAscii);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected(kHouse, kHouseTriangles));
  // Spelled out, beyond first_difference: what document_from_openmesh gives.
  EXPECT_EQ(r.doc.header, Header::Mesh);
  EXPECT_FALSE(r.doc.smoothing_groups_enabled);
  EXPECT_EQ(r.doc.frame_labels, std::vector<int32_t>{0});
  ASSERT_EQ(r.doc.objects.size(), 1u);
  const Object& o = r.doc.objects[0];
  EXPECT_EQ(o.positions.size(), 6u); // the unused vertex 5 is kept
  EXPECT_EQ(o.positions[5].x, 0.1f);
  EXPECT_EQ(o.positions[5].y, -2.5e-3f);
  EXPECT_EQ(o.positions[5].z, 1e10f);
  EXPECT_TRUE(o.tex_coords.empty());
  ASSERT_EQ(o.groups.size(), 1u);
  EXPECT_EQ(o.groups[0].tex_stream_count(), 0);
  for (const Triangle& t : o.groups[0].triangles)
    EXPECT_EQ(t.smoothing, 0u);
  EXPECT_EQ(r.stats.faces, 3u);
  EXPECT_EQ(r.stats.invalid_faces, 0u);
  EXPECT_EQ(r.stats.first_invalid, "");
  EXPECT_EQ(r.stats.degenerate_triangles, 0u);
}

TEST(PlyReader, EveryEncodingGivesTheSameDocument) {
  for (Enc enc : kEncodings) {
    SCOPED_TRACE(enc_name(enc));
    Result r = ply(make_ply({vertex_element(kHouse), face_element(kHouseFaces)}, enc));
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_DOC(r.doc, expected(kHouse, kHouseTriangles));
    EXPECT_EQ(r.stats.trailing_bytes, 0u);
  }
}

TEST(PlyReader, CoordinatesAndIndicesOfEveryType) {
  // x as char, y as ushort, z as double (one below the float range: -0.0,
  // as a float conversion gives it); indices of several types and lengths
  // of several others.
  const std::vector<std::pair<std::string, std::string>> index_types = {
      {"int", "ushort"}, {"uint8", "uint"}, {"uint16", "short"}, {"char", "int32"}, {"uint32", "uint8"}};
  Elem v{"vertex", {{"char", "x"}, {"ushort", "y"}, {"double", "z"}}, {}};
  v.records = {{{-3}, {0}, {0.5}}, {{4}, {65535}, {-1e-300}}, {{127}, {7}, {1048576.25}}};
  const Document want =
      expected({{-3, 0, 0.5f}, {4, 65535, -0.0f}, {127, 7, 1048576.25f}}, {tri(0, 1, 2), tri(2, 1, 0)});
  for (const auto& [count, index] : index_types) {
    for (Enc enc : kEncodings) {
      SCOPED_TRACE(std::string(enc_name(enc)) + " list " + count + " " + index);
      Result r = ply(make_ply({v, face_element({{0, 1, 2}, {2, 1, 0}}, count, index)}, enc));
      ASSERT_TRUE(r.status.ok()) << r.status.message;
      EXPECT_DOC(r.doc, want);
    }
  }
}

TEST(PlyReader, SkipsEveryOtherPropertyAndElementOfEveryType) {
  const std::vector<std::string> types = {"char",  "uchar",  "short",   "ushort", "int",   "uint",
                                          "float", "double", "int8",    "uint8",  "int16", "uint16",
                                          "int32", "uint32", "float32", "float64"};
  const std::vector<std::string> counts = {"char", "uchar", "short", "ushort", "int",   "uint",
                                           "int8", "uint8", "int16", "uint16", "int32", "uint32"};
  // The vertex: x, then every scalar type, y, every list count type with a
  // rotating entry type, z, normals and colors.
  Elem v{"vertex", {{"float", "x"}}, {}};
  for (const std::string& t : types)
    v.props.push_back({t, "s_" + t});
  v.props.push_back({"float", "y"});
  for (size_t i = 0; i < counts.size(); ++i)
    v.props.push_back({types[i % types.size()], "l_" + counts[i], counts[i]});
  v.props.push_back({"float", "z"});
  for (const char* n : {"nx", "ny", "nz", "confidence", "intensity"})
    v.props.push_back({"float", n});
  for (const char* n : {"red", "green", "blue", "alpha"})
    v.props.push_back({"uchar", n});
  for (size_t i = 0; i < kHouse.size(); ++i) {
    std::vector<std::vector<double>> rec = {{kHouse[i].x}};
    for (size_t k = 0; k < types.size(); ++k)
      rec.push_back({double((i + k) % 100)});
    rec.push_back({kHouse[i].y});
    for (size_t k = 0; k < counts.size(); ++k)
      rec.push_back(std::vector<double>((i + k) % 4, 9.0)); // lengths 0..3
    rec.push_back({kHouse[i].z});
    for (int k = 0; k < 5; ++k)
      rec.push_back({0.25});
    for (int k = 0; k < 4; ++k)
      rec.push_back({200});
    v.records.push_back(rec);
  }
  // An element before the faces (with lists of every count type) and one
  // after, and face properties before and after the index list.
  Elem extra{"range_grid", {}, {}};
  for (const std::string& c : counts)
    extra.props.push_back({"int", "l_" + c, c});
  extra.props.push_back({"double", "weight"});
  for (int i = 0; i < 3; ++i) {
    std::vector<std::vector<double>> rec;
    for (size_t k = 0; k < counts.size(); ++k)
      rec.push_back(std::vector<double>((i + k) % 3, 5.0));
    rec.push_back({1.5});
    extra.records.push_back(rec);
  }
  Elem f{"face",
         {{"int", "flags"},
          {"float", "texcoord", "uchar"},
          {"uint", "vertex_indices", "ushort"},
          {"uchar", "red"},
          {"double", "quality"}},
         {}};
  for (const auto& face : kHouseFaces)
    f.records.push_back({{3}, std::vector<double>(face.size() * 2, 0.5), face, {7}, {0.125}});
  Elem camera{"camera", {{"float", "view_px"}, {"int", "viewportx"}}, {{{1.0}, {640}}}};
  for (Enc enc : kEncodings) {
    SCOPED_TRACE(enc_name(enc));
    Result r = ply(make_ply({camera, v, extra, f, camera}, enc));
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_DOC(r.doc, expected(kHouse, kHouseTriangles));
  }
}

TEST(PlyReader, HeaderWithCrLfLinesAndBinaryData) {
  std::string bytes = make_ply({vertex_element(kHouse), face_element(kHouseFaces)}, Enc::Little);
  const size_t header_end = bytes.find("end_header\n") + 11;
  std::string header = bytes.substr(0, header_end), data = bytes.substr(header_end);
  std::string crlf;
  for (char c : header)
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  Result r = ply(crlf + data);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected(kHouse, kHouseTriangles));
}

TEST(PlyReader, VertexTextureCoordinatesUnderEveryName) {
  // UVs: v0 (0.5,0.5), v1 (0,0), v2 (0.5,0.5) again, v3 (1,1), v4 (-0,0).
  // Faces (1,0,2) and (2,3,0,4): corners in order of first use give TV 0 =
  // (0,0) [v1], 1 = (0.5,0.5) [v0, v2], 2 = (1,1) [v3], 3 = (-0,0) [v4]:
  // -0.0 is its own value, compared by bits.
  const std::vector<Vec3> pos = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 2, 0}};
  const std::vector<Vec2> uv = {{0.5f, 0.5f}, {0, 0}, {0.5f, 0.5f}, {1, 1}, {-0.0f, 0}};
  const Document want =
      expected(pos, {tri(1, 0, 2), tri(2, 3, 0), tri(2, 0, 4)}, {{0, 0}, {0.5f, 0.5f}, {1, 1}, {-0.0f, 0}},
               {{0, 1, 1}, {1, 2, 1}, {1, 1, 3}});
  const std::vector<std::pair<std::string, std::string>> names = {
      {"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texcoord_u", "texcoord_v"}};
  for (const auto& [un, vn] : names)
    for (Enc enc : kEncodings) {
      SCOPED_TRACE(un + " " + vn + " " + enc_name(enc));
      // The UVs after a color and in double precision, v before u.
      Elem v{
          "vertex",
          {{"float", "x"}, {"float", "y"}, {"float", "z"}, {"uchar", "red"}, {"double", vn}, {"float", un}},
          {}};
      for (size_t i = 0; i < pos.size(); ++i)
        v.records.push_back({{pos[i].x}, {pos[i].y}, {pos[i].z}, {9}, {uv[i].y}, {uv[i].x}});
      Result r = ply(make_ply({v, face_element({{1, 0, 2}, {2, 3, 0, 4}})}, enc));
      ASSERT_TRUE(r.status.ok()) << r.status.message;
      EXPECT_DOC(r.doc, want);
    }
}

TEST(PlyReader, OnlyOneTextureCoordinateIsNoUvLayer) {
  Elem v{"vertex", {{"float", "x"}, {"float", "y"}, {"float", "z"}, {"float", "u"}}, {}};
  for (const Vec3& p : kHouse)
    v.records.push_back({{p.x}, {p.y}, {p.z}, {0.5}});
  Result r = ply(make_ply({v, face_element(kHouseFaces)}, Enc::Ascii));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected(kHouse, kHouseTriangles));
}

TEST(PlyReader, ShortFacesAreInvalidAndDegenerateTrianglesDropped) {
  // Face 1 has 2 corners, face 2 none: invalid, an error; lenient, dropped
  // and counted. Face 3 (0,2,2,3) fans into (0,2,2), dropped, and (0,2,3);
  // face 4 (1,1,2) is dropped whole (degenerate, not invalid).
  // Lines: 10 of header, 6 vertices, then face 0 on line 17.
  const std::string bytes = make_ply(
      {vertex_element(kHouse), face_element({{0, 1, 2}, {0, 1}, {}, {0, 2, 2, 3}, {1, 1, 2}})}, Enc::Ascii);
  const std::string first =
      "t.ply:18:1: expected 3 or more entries in 'vertex_indices' of face 1 (a face has "
      "at least 3 corners), found '2'";
  EXPECT_EQ(ply(bytes).status.message, first);
  Result r = ply(bytes, "t.ply", true);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected(kHouse, {tri(0, 1, 2), tri(0, 2, 3)}));
  EXPECT_EQ(r.stats.faces, 5u);
  EXPECT_EQ(r.stats.invalid_faces, 2u);
  EXPECT_EQ(r.stats.first_invalid, first);
  EXPECT_EQ(r.stats.degenerate_triangles, 2u);
}

TEST(PlyReader, LenientDropsFacesWithIndicesOutOfRange) {
  // Face 1 names vertex 9 of 6, face 3 vertex -1: both dropped whole (the
  // corners before the bad one too), the others kept.
  for (Enc enc : kEncodings) {
    SCOPED_TRACE(enc_name(enc));
    const std::string bytes = make_ply(
        {vertex_element(kHouse), face_element({{0, 1, 2}, {0, 1, 9, 3}, {3, 2, 4}, {0, -1, 2}})}, enc);
    const Status strict = ply(bytes).status;
    EXPECT_FALSE(strict.ok());
    Result r = ply(bytes, "t.ply", true);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_DOC(r.doc, expected(kHouse, {tri(0, 1, 2), tri(3, 2, 4)}));
    EXPECT_EQ(r.stats.faces, 4u);
    EXPECT_EQ(r.stats.invalid_faces, 2u);
    EXPECT_EQ(r.stats.first_invalid, strict.message); // what the error would have been
    if (enc == Enc::Ascii) {
      EXPECT_EQ(r.stats.first_invalid,
                "t.ply:18:7: expected a vertex index in 0..5 for corner 2 of face 1, found '9'");
    }
  }
}

// ---- PLY: triangle strips -------------------------------------------------------------

// Eight vertices in a zigzag: even ones on y = 0, odd ones on y = 1, x
// growing, so a strip over them, decoded right, winds every triangle the
// same way (counter-clockwise seen from +z).
std::vector<Vec3> zigzag() {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i)
    p.push_back({float(i), float(i % 2), 0});
  return p;
}

float normal_z(const std::vector<Vec3>& p, const Triangle& t) {
  const Vec3 &a = p[t.v[0]], &b = p[t.v[1]], &c = p[t.v[2]];
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

TEST(PlyReader, TristripsWithRestartsAndAlternateWinding) {
  // List 0: strip 0 1 2 3 4, -1, strip 5 6 7 (starting at an odd position
  // in the list: parity counts from each strip's start), -1, -1 (an empty
  // strip), strip 3 3 4 5 (a repeated index: degenerate join).
  // List 1: 2 3 4 (parity starts again with each list).
  //   strip 0 1 2 3 4: (0,1,2), odd (2,1,3), (2,3,4)
  //   strip 5 6 7:     (5,6,7)
  //   strip 3 3 4 5:   (3,3,4) dropped, odd: (4,3,5)
  //   list 1, 2 3 4:   (2,3,4)
  Elem strips{"tristrips", {{"int", "vertex_indices", "int"}}, {}};
  strips.records.push_back({{0, 1, 2, 3, 4, -1, 5, 6, 7, -1, -1, 3, 3, 4, 5}});
  strips.records.push_back({{2, 3, 4}});
  const std::vector<Vec3> p = zigzag();
  const std::vector<Triangle> want = {tri(0, 1, 2), tri(2, 1, 3), tri(2, 3, 4),
                                      tri(5, 6, 7), tri(4, 3, 5), tri(2, 3, 4)};
  for (Enc enc : kEncodings) {
    SCOPED_TRACE(enc_name(enc));
    Result r = ply(make_ply({vertex_element(p), strips}, enc));
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_DOC(r.doc, expected(p, want));
    EXPECT_EQ(r.stats.strips, 2u);
    EXPECT_EQ(r.stats.degenerate_triangles, 1u);
  }
  // Decoded right, the triangles of one strip over the zigzag all wind the
  // same way: clockwise seen from +z for a strip starting on y = 0 (0 1 2
  // 3 4, and 2 3 4), counter-clockwise for one starting on y = 1 (5 6 7).
  // A repeated index shifts the parity on purpose (that is how strips turn
  // a corner): 3 3 4 5 gives (4,3,5), wound like a strip from y = 0.
  for (const Triangle& t : {tri(0, 1, 2), tri(2, 1, 3), tri(2, 3, 4), tri(4, 3, 5)})
    EXPECT_LT(normal_z(p, t), 0);
  EXPECT_GT(normal_z(p, tri(5, 6, 7)), 0);
}

TEST(PlyReader, TristripsWithUnsignedEntriesEndStripsAtTheLargestValue) {
  // uint entries cannot hold -1: writers store 4294967295.
  Elem strips{"tristrips", {{"uint", "vertex_indices", "uchar"}}, {}};
  strips.records.push_back({{0, 1, 2, 3, 4294967295.0, 4, 5, 6}});
  for (Enc enc : kEncodings) {
    SCOPED_TRACE(enc_name(enc));
    Result r = ply(make_ply({vertex_element(zigzag()), strips}, enc));
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_DOC(r.doc, expected(zigzag(), {tri(0, 1, 2), tri(2, 1, 3), tri(4, 5, 6)}));
  }
}

TEST(PlyReader, LenientEndsAStripAtAnEntryOutOfRange) {
  // 0 1 2 3 9 4 5 6: entry 4 (9) is no vertex. Strict: an error. Lenient:
  // the strip ends there like at -1, counted as one invalid face; the
  // triangles before it stay and 4 5 6 starts a new strip.
  Elem strips{"tristrips", {{"int", "vertex_indices", "int"}}, {{{0, 1, 2, 3, 9, 4, 5, 6}}}};
  for (Enc enc : kEncodings) {
    SCOPED_TRACE(enc_name(enc));
    const std::string bytes = make_ply({vertex_element(zigzag()), strips}, enc);
    const Status strict = ply(bytes).status;
    EXPECT_NE(strict.message.find("expected a vertex index in 0..7 for entry 4 of tristrips list 0 (or -1)"),
              std::string::npos)
        << strict.message;
    Result r = ply(bytes, "t.ply", true);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_DOC(r.doc, expected(zigzag(), {tri(0, 1, 2), tri(2, 1, 3), tri(4, 5, 6)}));
    EXPECT_EQ(r.stats.invalid_faces, 1u);
    EXPECT_EQ(r.stats.first_invalid, strict.message);
  }
}

TEST(PlyReader, FacesAndTristripsTogether) {
  Elem strips{"tristrips", {{"int", "vertex_indices", "int"}}, {{{4, 5, 6, 7}}}};
  Result r = ply(make_ply({vertex_element(zigzag()), face_element({{0, 1, 2}}), strips}, Enc::Little));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected(zigzag(), {tri(0, 1, 2), tri(4, 5, 6), tri(6, 5, 7)}));
}

TEST(PlyReader, TristripsWithAnUnexpectedLayoutSaySo) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement tristrips 1\n";
  const std::string data = "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  Result scalar = ply(head + "property int vertex_indices\n" + data);
  EXPECT_EQ(scalar.status.message, "t.ply:8:10: expected a property 'list <integer type> <integer type> "
                                   "vertex_indices' on element 'tristrips', found a scalar 'int'");
  Result floats = ply(head + "property list int float vertex_indices\n" + data);
  EXPECT_EQ(floats.status.message, "t.ply:8:19: expected an integer type for the entries of 'vertex_indices' "
                                   "on 'tristrips', found 'float'");
  Result other = ply(head + "property list int int strip\nproperty float q\n" + data);
  EXPECT_EQ(other.status.message,
            "t.ply:7:9: expected a property 'list <integer type> <integer type> vertex_indices' on element "
            "'tristrips', found properties 'strip' (list of int), 'q' (float)");
}

// ---- PLY: header errors -----------------------------------------------------------------

TEST(PlyReaderErrors, HeaderErrorsNameWhatWasFound) {
  const std::string v = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  struct Case {
    std::string bytes, message;
  };
  const std::vector<Case> cases = {
      {"", "t.ply:1:1: expected 'ply' (the first line of a PLY file), found end of file"},
      {"PLX\n", "t.ply:1:1: expected 'ply' (the first line of a PLY file), found 'PLX'"},
      {"ply\nformat binary_middle_endian 1.0\n" + v + "end_header\n",
       "t.ply:2:8: expected 'ascii', 'binary_little_endian' or 'binary_big_endian', found "
       "'binary_middle_endian'"},
      {"ply\nformat ascii\n", "t.ply:2:13: expected a format version ('1.0'), found end of line"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty int64 x\n",
       "t.ply:4:10: expected 'list' or a PLY type (char, uchar, short, ushort, int, uint, float, double, "
       "int8, "
       "uint8, int16, uint16, int32, uint32, float32, float64), found 'int64'"},
      {"ply\nformat ascii 1.0\nproperty float x\n",
       "t.ply:3:1: expected an 'element' line before the first 'property', found 'property'"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty list uchar float x\nproperty float y\nproperty "
       "float z\n"
       "element face 0\nproperty list uchar int vertex_indices\nend_header\n",
       "t.ply:4:10: expected a scalar property 'x' on element 'vertex', found a list"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty list float int vertex_indices\n",
       "t.ply:4:15: expected an integer type for the length of a list, found 'float'"},
      {"ply\nformat ascii 1.0\nelement vertex -3\n",
       "t.ply:3:16: expected an element count (0 or more), found '-3'"},
      {"ply\nformat ascii 1.0\nelement vertex 3 4\n",
       "t.ply:3:18: expected the end of the 'element' line, found '4'"},
      {"ply\nformat ascii 1.0\n" + v + "property float x\n",
       "t.ply:7:16: expected a property name not yet given for element 'vertex', found 'x'"},
      {"ply\nformat ascii 1.0\nelemnt vertex 3\n",
       "t.ply:3:1: expected 'format', 'element', 'property', 'comment' or 'end_header', found 'elemnt'"},
      {"ply\n" + v + "end_header\n",
       "t.ply:6:1: expected a 'format' line before 'end_header', found 'end_header'"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float z\nelement face 0\n"
       "property list uchar int vertex_indices\nend_header\n",
       "t.ply:3:9: expected properties 'x', 'y' and 'z' on element 'vertex', found properties 'x' (float), "
       "'z' "
       "(float)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.bytes);
    Result r = ply(c.bytes);
    EXPECT_EQ(r.status.code, Status::Code::InvalidInput);
    EXPECT_EQ(r.status.message, c.message);
  }
}

TEST(PlyReaderErrors, HeaderWithoutEndHeaderFailsInOnePass) {
  // Truncated inside a line, after a complete line, and after a long run
  // of header lines that never end: an error at the end, quickly.
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelement vert").status.message,
            "t.ply:3:13: expected an element count (0 or more), found end of file");
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelement vertex 3\n").status.message,
            "t.ply:4:1: expected 'end_header', found end of file");
  std::string many = "ply\nformat binary_little_endian 1.0\n";
  for (int i = 0; i < 200000; ++i)
    many += "comment no end in sight\n";
  EXPECT_EQ(ply(many).status.message, "t.ply:200003:1: expected 'end_header', found end of file");
}

TEST(PlyReaderErrors, ElementsWithoutPropertiesAreSkippedWhateverTheirCount) {
  // No bytes back such an element, so its count cannot be checked against
  // them; reading must not loop over it.
  for (Enc enc : kEncodings) {
    SCOPED_TRACE(enc_name(enc));
    std::string bytes = make_ply({vertex_element(kHouse), face_element(kHouseFaces)}, enc);
    bytes.insert(bytes.find("element face"), "element nothing 18446744073709551615\n");
    Result r = ply(bytes);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_DOC(r.doc, expected(kHouse, kHouseTriangles));
  }
}

TEST(PlyReaderErrors, ALoneCarriageReturnEndsAHeaderLine) {
  // As text_position counts lines: the text after the CR is a line of its own.
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelement vertex 3\rjunk\n").status.message,
            "t.ply:4:1: expected 'format', 'element', 'property', 'comment' or 'end_header', found 'junk'");
}

TEST(PlyReaderErrors, NoFacesNamesTheElementsFound) {
  EXPECT_EQ(
      ply("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
          "element range_grid 5\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
          "0\n0\n1 2\n0\n0\n",
          "scan.ply")
          .status.message,
      "scan.ply: no faces: elements are 'vertex' (3), 'range_grid' (5); faces are read from 'face' or "
      "'tristrips'");
  // A face element whose faces give no triangle (lenient: the short face
  // is dropped, not an error).
  EXPECT_EQ(
      ply(make_ply({vertex_element(kHouse), face_element({{0, 1}, {2, 2, 3}})}, Enc::Ascii), "t.ply", true)
          .status.message,
      "t.ply: no faces: elements are 'vertex' (6), 'face' (2); faces are read from 'face' or 'tristrips' "
      "(1 invalid faces dropped, 1 triangles with a repeated vertex dropped)");
  EXPECT_EQ(ply("ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n")
                .status.message,
            "t.ply: no vertices: elements are 'face' (0); vertices are read from 'vertex'");
}

// ---- PLY: counts against the bytes ---------------------------------------------------------

TEST(PlyReaderErrors, CountsBeyondTheBytesAreRefusedBeforeAllocating) {
  struct Case {
    std::string bytes, message;
  };
  const std::string head_bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string head_ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1000000\nproperty list uchar int vertex_indices\n"
      "end_header\n";
  std::string four_faces_ascii = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  std::string bin_data(24, '\0'); // two vertices' worth
  const std::vector<Case> cases = {
      // 24 bytes: 2 vertices of 12 bytes (x y z).
      {head_bin + bin_data,
       "t.ply:3:16: expected a 'vertex' count the data can hold (at most 2: 12 bytes each "
       "at least, 24 bytes left), found '1000000000'"},
      // 26 bytes: the 3 vertices take 9 numbers, 18 bytes; 8 are left for
      // faces of at least one number (the list length) each: 4 of them.
      {"ply\nformat binary_big_endian 1.0\nelement vertex 5000000000\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           bin_data,
       "t.ply:3:16: expected at most 4294967295 vertices (AAM indices are 32-bit), found '5000000000'"},
      {head_ascii + four_faces_ascii, "t.ply:7:14: expected a 'face' count the data can hold (at most 4: 1 "
                                      "numbers each, 2 bytes per number at "
                                      "least, 8 bytes left), found '1000000'"},
  };
  for (const Case& c : cases) {
    g_largest_allocation = 0;
    Result r = ply(c.bytes);
    EXPECT_EQ(r.status.code, Status::Code::InvalidInput);
    EXPECT_EQ(r.status.message, c.message);
    EXPECT_LT(g_largest_allocation, size_t(64 * 1024));
  }
}

TEST(PlyReaderErrors, AListClaimingABillionCornersFailsOnTheBytes) {
  std::string bytes =
      make_ply({vertex_element(zigzag()), face_element({{0, 1, 2}}, "uint", "int")}, Enc::Little);
  // The face's length is the 4 bytes after the 8 vertices of 12 bytes.
  const size_t length_at = bytes.find("end_header\n") + 11 + 8 * 12;
  std::string billion;
  put(billion, uint32_t(1000000000), false);
  bytes.replace(length_at, 4, billion);
  g_largest_allocation = 0;
  Result r = ply(bytes);
  EXPECT_EQ(r.status.message,
            "t.ply: byte " + std::to_string(length_at + 4) +
                ": expected 4000000000 bytes for the 1000000000 entries of 'vertex_indices' of "
                "face 0, found 12 (the file ends)");
  EXPECT_LT(g_largest_allocation, size_t(64 * 1024));
  // The same in ASCII.
  g_largest_allocation = 0;
  std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
      "1000000000 0 1 2\n";
  EXPECT_EQ(
      ply(ascii).status.message,
      "t.ply:13:1: expected the length of 'vertex_indices' of face 0 that the rest of the file can hold (at "
      "most 3 entries in its 7 bytes), found '1000000000'");
  EXPECT_LT(g_largest_allocation, size_t(64 * 1024));
}

TEST(PlyReaderErrors, TruncatedDataNamesItsLocation) {
  // Binary: 8 vertices, then a triangle whose indices are cut after 5 of
  // their 12 bytes.
  std::string bytes = make_ply({vertex_element(zigzag()), face_element({{0, 1, 2}})}, Enc::Big);
  const size_t data = bytes.find("end_header\n") + 11;
  Result cut = ply(bytes.substr(0, data + 8 * 12 + 1 + 5));
  EXPECT_EQ(cut.status.message,
            "t.ply: byte " + std::to_string(data + 97) +
                ": expected 12 bytes for the 3 entries of 'vertex_indices' of face 0, found 5 "
                "(the file ends)");
  // A face record cut before its length: its minimum (1 byte) is missing.
  Result no_length = ply(make_ply({vertex_element(zigzag()), face_element({{0, 1, 2}, {0, 1, 2}})}, Enc::Big)
                             .substr(0, data + 8 * 12 + 13));
  EXPECT_EQ(no_length.status.message, "t.ply: byte " + std::to_string(data + 8 * 12 + 13) +
                                          ": expected at least 1 bytes of face 1, found 0 (the file ends)");
  // Cut in the vertices: the vertex count is more than the bytes hold.
  Result in_vertices = ply(bytes.substr(0, data + 30));
  EXPECT_EQ(in_vertices.status.message,
            "t.ply:4:16: expected a 'vertex' count the data can hold (at most 2: 12 "
            "bytes each at least, 30 bytes left), found '8'");
  // A list of variable length cut in a skipped element.
  std::string skipped =
      make_ply({vertex_element(zigzag()), Elem{"extra", {{"double", "w", "uchar"}}, {{{1, 2, 3}}}},
                face_element({{0, 1, 2}})},
               Enc::Little);
  const size_t extra_at = skipped.find("end_header\n") + 11 + 8 * 12;
  EXPECT_EQ(ply(skipped.substr(0, extra_at + 1 + 20)).status.message,
            "t.ply: byte " + std::to_string(extra_at + 1) +
                ": expected 24 bytes for the 3 entries of property 'w' of element 'extra' 0, found 20 (the "
                "file ends)");
  // ASCII: a list longer than the bytes left is refused on its length; a
  // file cut between vertices (with numbers long enough that the counts
  // still fit) at the next value.
  EXPECT_EQ(
      ply(std::string(kHouseAscii).substr(0, std::string(kHouseAscii).size() - 4)).status.message,
      "t.ply:19:1: expected the length of 'vertex_indices' of face 2 that the rest of the file can hold (at "
      "most 3 entries in its 7 bytes), found '5'");
  std::vector<Vec3> long_numbers;
  for (int i = 0; i < 8; ++i)
    long_numbers.push_back({i * 0.1f, (i % 2) * 0.3f, 0.7f});
  std::string ascii = make_ply({vertex_element(long_numbers), face_element({{0, 1, 2}})}, Enc::Ascii);
  size_t at = ascii.find("end_header\n") + 11;
  for (int line = 0; line < 3; ++line)
    at = ascii.find('\n', at) + 1;
  EXPECT_EQ(ply(ascii.substr(0, at)).status.message,
            "t.ply:14:1: expected the x coordinate of vertex 3 (a number), found end of file");
}

TEST(PlyReaderErrors, TrailingData) {
  // ASCII: anything after the last element means the counts are wrong.
  EXPECT_EQ(
      ply(std::string(kHouseAscii) + "3 0 1 2\n").status.message,
      "t.ply:20:1: expected the end of the file after the last element (the header's counts are used up), "
      "found '3'");
  Result spaces = ply(std::string(kHouseAscii) + "\n  \r\n\t");
  EXPECT_TRUE(spaces.status.ok()) << spaces.status.message;
  // Binary: bytes after the last element are ignored and counted.
  Result r = ply(make_ply({vertex_element(kHouse), face_element(kHouseFaces)}, Enc::Little) + "padding");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected(kHouse, kHouseTriangles));
  EXPECT_EQ(r.stats.trailing_bytes, 7u);
}

TEST(PlyReaderErrors, BadValuesNameVertexFaceAndCorner) {
  // ASCII, the house with one bad value in turn.
  struct Case {
    std::string from, to, message;
  };
  const std::vector<Case> cases = {
      {"1 3 0\n", "1 abc 0\n", "t.ply:15:3: expected the y coordinate of vertex 4 (a number), found 'abc'"},
      {"1 3 0\n", "1 nan 0\n",
       "t.ply:15:3: expected a finite number for the y coordinate of vertex 4, found 'nan'"},
      {"2 2 0\n", "2 2 -inf\n",
       "t.ply:13:5: expected a finite number for the z coordinate of vertex 2, found '-inf'"},
      {"0 2 0\n", "0 2 1e39\n",
       "t.ply:14:5: expected a finite number for the z coordinate of vertex 3, found '1e39'"},
      {"3 3 2 4\n", "3 3 2 6\n",
       "t.ply:18:7: expected a vertex index in 0..5 for corner 2 of face 1, found '6'"},
      {"3 3 2 4\n", "3 -1 2 4\n",
       "t.ply:18:3: expected a vertex index in 0..5 for corner 0 of face 1, found '-1'"},
      {"3 3 2 4\n", "3 3 2.0 4\n",
       "t.ply:18:5: expected a vertex index for corner 1 of face 1 (an integer), found '2.0'"},
      {"3 3 2 4\n", "-3 3 2 4\n",
       "t.ply:18:1: expected the length of 'vertex_indices' of face 1 (0 or more), found '-3'"},
  };
  for (const Case& c : cases) {
    std::string bytes = kHouseAscii;
    bytes.replace(bytes.find(c.from), c.from.size(), c.to);
    EXPECT_EQ(ply(bytes, "t.ply").status.message, c.message);
  }
  // Binary: byte offsets.
  std::vector<Vec3> nan_house = kHouse;
  nan_house[4].y = std::numeric_limits<float>::quiet_NaN();
  std::string bytes = make_ply({vertex_element(nan_house), face_element(kHouseFaces)}, Enc::Little);
  const size_t data = bytes.find("end_header\n") + 11;
  EXPECT_EQ(ply(bytes).status.message,
            "t.ply: byte " + std::to_string(data + 4 * 12 + 4) +
                ": expected a finite number for the y coordinate of vertex 4, found nan");
  std::string range = make_ply({vertex_element(kHouse), face_element({{0, 1, 2}, {0, 1, 9}})}, Enc::Big);
  const size_t range_data = range.find("end_header\n") + 11;
  EXPECT_EQ(ply(range).status.message,
            "t.ply: byte " + std::to_string(range_data + 6 * 12 + 13 + 1 + 8) +
                ": expected a vertex index in 0..5 for corner 2 of face 1, found 9");
  Elem strips{"tristrips", {{"int", "vertex_indices", "int"}}, {{{0, 1, 2, -1, 3, -7}}}};
  std::string strip_bytes = make_ply({vertex_element(kHouse), strips}, Enc::Little);
  const size_t strip_data = strip_bytes.find("end_header\n") + 11;
  EXPECT_EQ(ply(strip_bytes).status.message,
            "t.ply: byte " + std::to_string(strip_data + 6 * 12 + 4 + 5 * 4) +
                ": expected a vertex index in 0..5 for entry 5 of tristrips list 0 (or -1), found -7");
}

TEST(PlyReaderErrors, DocumentAndStatsUnchangedOnFailure) {
  Document doc = expected({{1, 2, 3}}, {});
  const Document before = doc;
  MeshReadStats stats;
  stats.faces = 42;
  Status s = read_ply("ply\nformat ascii 1.0\n", "x.ply", "mesh", &doc, &stats);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message.rfind("x.ply:", 0), 0u) << s.message;
  EXPECT_DOC(doc, before);
  EXPECT_EQ(stats.faces, 42u);
  // And without stats.
  EXPECT_TRUE(read_ply(kHouseAscii, "x.ply", "mesh", &doc).ok());
}

// ---- OFF -------------------------------------------------------------------------------------

const char* kHouseOff = "OFF\n"
                        "6 3 0\n"
                        "0 0 0\n"
                        "2 0 0\n"
                        "2 2 0\n"
                        "0 2 0\n"
                        "1 3 0\n"
                        "0.1 -2.5e-3 1e10\n"
                        "4 0 1 2 3\n"
                        "3 3 2 4\n"
                        "5 0 1 2 4 3\n";

TEST(OffReader, HouseGivesTheHandCountedDocument) {
  Result r = off(kHouseOff);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected(kHouse, kHouseTriangles));
  EXPECT_EQ(r.stats.faces, 3u);
}

TEST(OffReader, LayoutsOfHeaderCountsAndComments) {
  const std::vector<std::string> files = {
      // Counts on the header line; no edge count; CR LF.
      "OFF 6 3 0\n0 0 0\n2 0 0\n2 2 0\n0 2 0\n1 3 0\n0.1 -2.5e-3 1e10\n4 0 1 2 3\n3 3 2 4\n5 0 1 2 4 3\n",
      "OFF\n6 3\n0 0 0\n2 0 0\n2 2 0\n0 2 0\n1 3 0\n0.1 -2.5e-3 1e10\n4 0 1 2 3\n3 3 2 4\n5 0 1 2 4 3\n",
      "OFF\r\n6 3 0\r\n0 0 0\r\n2 0 0\r\n2 2 0\r\n0 2 0\r\n1 3 0\r\n0.1 -2.5e-3 1e10\r\n4 0 1 2 3\r\n3 3 2 "
      "4\r\n"
      "5 0 1 2 4 3\r\n",
      // Comments and blank lines everywhere, values spread over lines,
      // face colors after the indices, blanks and tabs.
      "# made by hand\n\nOFF # the header\n# counts next\n\n 6\t3 0 # edges unused\n0 0 0\n2 0 0 # a "
      "comment\n"
      "\n2 2\n0\n0 2 0\n# between vertices\n1 3 0\n0.1 -2.5e-3 1e10\n4 0 1 2 3 255 0 0\n3 3 2 4 0.5 0.5 0.5 "
      "1\n"
      "5 0 1 2 4 3 7\n# the end\n\n",
  };
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Result r = off(f);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_DOC(r.doc, expected(kHouse, kHouseTriangles));
  }
}

TEST(OffReader, NormalsColorsAndTextureCoordinates) {
  // NOFF: a normal after each position; COFF: colors of 1, 3 or 4 values
  // (ignored like anything else after the position).
  Result n = off("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  ASSERT_TRUE(n.status.ok()) << n.status.message;
  EXPECT_DOC(n.doc, expected({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {tri(0, 1, 2)}));
  Result c = off("COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 7\n0 1 0 0.5 0.5 0.5\n3 0 1 2\n");
  ASSERT_TRUE(c.status.ok()) << c.status.message;
  EXPECT_DOC(c.doc, n.doc);
  // STOFF: s t after the position; STCNOFF: normal, color, then s t last.
  // Corners (0,1,2), (0,2,3): TVs in order of first use, (0.5,0.5) shared
  // by vertices 0 and 2.
  const Document uv = expected({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {tri(0, 1, 2), tri(0, 2, 3)},
                               {{0.5f, 0.5f}, {1, 0}, {0, 1}}, {{0, 1, 0}, {0, 0, 2}});
  Result st = off("STOFF\n4 2 0\n0 0 0 0.5 0.5\n1 0 0 1 0\n1 1 0 0.5 0.5\n0 1 0 0 1\n3 0 1 2\n3 0 2 3\n");
  ASSERT_TRUE(st.status.ok()) << st.status.message;
  EXPECT_DOC(st.doc, uv);
  Result stcn = off("STCNOFF\n4 2 0\n0 0 0 0 0 1 255 0 0 255 0.5 0.5\n1 0 0 0 0 1 3 1 0\n"
                    "1 1 0 0 0 1 0.1 0.2 0.3 0.5 0.5\n0 1 0 0 0 1 1 2 3 4 0 1\n3 0 1 2\n3 0 2 3\n");
  ASSERT_TRUE(stcn.status.ok()) << stcn.status.message;
  EXPECT_DOC(stcn.doc, uv);
  EXPECT_EQ(off("STCOFF\n1 0\n0 0 0 1.00000\n").status.message,
            "t.off:3:14: expected the texture coordinates (s t) of vertex 0 at the end of its line, found "
            "end of line");
}

TEST(OffReader, ShortFacesAreInvalidAndDegenerateTrianglesDropped) {
  const std::string bytes = "OFF\n4 4 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 1\n0\n4 0 2 2 3\n3 0 1 2\n";
  const std::string first =
      "t.off:7:1: expected 3 or more corners for face 0 (a face has at least 3), found '2'";
  EXPECT_EQ(off(bytes).status.message, first);
  Result r = off(bytes, "t.off", true);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {tri(0, 2, 3), tri(0, 1, 2)}));
  EXPECT_EQ(r.stats.faces, 4u);
  EXPECT_EQ(r.stats.invalid_faces, 2u);
  EXPECT_EQ(r.stats.first_invalid, first);
  EXPECT_EQ(r.stats.degenerate_triangles, 1u);
}

TEST(OffReader, LenientDropsFacesWithIndicesOutOfRange) {
  // Face 0 names vertex 4 of 4 (its later corner 7 is not judged again),
  // face 2 vertex -1.
  const std::string bytes = "OFF\n4 4 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 4 7\n3 0 1 2\n3 -1 0 1\n4 0 1 2 3\n";
  const std::string first = "t.off:7:5: expected a vertex index in 0..3 for corner 1 of face 0, found '4'";
  EXPECT_EQ(off(bytes).status.message, first);
  Result r = off(bytes, "t.off", true);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                             {tri(0, 1, 2), tri(0, 1, 2), tri(0, 2, 3)}));
  EXPECT_EQ(r.stats.faces, 4u);
  EXPECT_EQ(r.stats.invalid_faces, 2u);
  EXPECT_EQ(r.stats.first_invalid, first);
  // Lenient mode is about faces only: a corner that is no integer is still
  // an error.
  EXPECT_EQ(off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 x 2\n", "t.off", true).status.message,
            "t.off:6:5: expected a vertex index for corner 1 of face 0 (an integer), found 'x'");
}

TEST(OffReaderErrors, UnsupportedVariantsAreRefusedClearly) {
  Result binary = off("OFF BINARY\n");
  EXPECT_EQ(binary.status.code, Status::Code::Unsupported);
  EXPECT_EQ(binary.status.message,
            "t.off:1:5: expected ASCII OFF, found 'BINARY' (binary OFF is not supported; "
            "convert the file to ASCII OFF or PLY)");
  Result four = off("4OFF\n1 0 0\n0 0 0 1\n");
  EXPECT_EQ(four.status.code, Status::Code::Unsupported);
  EXPECT_EQ(
      four.status.message,
      "t.off:1:1: expected [ST][C][N]OFF, found '4OFF' (4OFF, homogeneous coordinates, is not supported)");
  Result n = off("nOFF\n2\n1 0 0\n0 0\n");
  EXPECT_EQ(n.status.code, Status::Code::Unsupported);
  EXPECT_EQ(n.status.message,
            "t.off:1:1: expected [ST][C][N]OFF, found 'nOFF' (nOFF, a vertex dimension other "
            "than 3, is not supported)");
  EXPECT_EQ(off("ply\n").status.message, "t.off:1:1: expected an OFF header ([ST][C][N]OFF), found 'ply'");
  EXPECT_EQ(off("").status.message, "t.off:1:1: expected an OFF header ([ST][C][N]OFF), found end of file");
}

TEST(OffReaderErrors, CountsBeyondTheBytesAreRefusedBeforeAllocating) {
  // 42 bytes claiming a million faces: none of them can be there.
  const std::string small = "OFF\n3 1000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  ASSERT_EQ(small.size(), 42u);
  g_largest_allocation = 0;
  // After the counts line, 26 bytes: 9 numbers of the vertices take 18,
  // 8 remain for faces of at least one number (2 bytes) each.
  EXPECT_EQ(off(small).status.message,
            "t.off:2:3: expected a face count the data can hold (at most 4: 1 number each "
            "at least, 2 bytes per number, 8 bytes left), found '1000000'");
  EXPECT_LT(g_largest_allocation, size_t(64 * 1024));
  g_largest_allocation = 0;
  EXPECT_EQ(off("OFF\n5000000000 1 0\n0 0 0\n").status.message,
            "t.off:2:1: expected at most 4294967295 vertices (AAM indices are 32-bit), found '5000000000'");
  EXPECT_EQ(off("STOFF\n2 1 0\n0 0 0 0 0\n").status.message,
            "t.off:2:1: expected a vertex count the data can hold (at most 1: 5 numbers each, 2 bytes per "
            "number at "
            "least, 11 bytes left), found '2'");
  EXPECT_EQ(off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n").status.message,
            "t.off:6:1: expected the corner count of face 0 that the rest of the file can hold (at most 3 "
            "entries in "
            "its 7 bytes), found '1000000000'");
  EXPECT_LT(g_largest_allocation, size_t(64 * 1024));
}

TEST(OffReaderErrors, BadValuesAndTruncationNameTheirLocation) {
  EXPECT_EQ(off("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n").status.message,
            "t.off:4:3: expected a finite number for the y coordinate of vertex 1, found 'nan'");
  // MSVC's NaN: a `#` right after a number is no comment (it was read as -1).
  EXPECT_EQ(off("OFF\n3 1 0\n0 0 0\n1 -1.#IND 0\n0 1 0\n3 0 1 2\n").status.message,
            "t.off:4:3: expected the y coordinate of vertex 1 (a number), found '-1.#IND'");
  EXPECT_EQ(off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n").status.message,
            "t.off:6:7: expected a vertex index in 0..2 for corner 2 of face 0, found '3'");
  // Truncated: the z the file ends before, a face shorter than its count.
  EXPECT_EQ(off("OFF\n3 1 0\n0.000000 0 0\n1.000000 0 0\n0.000000 1\n").status.message,
            "t.off:6:1: expected the z coordinate of vertex 2 (a number), found end of file");
  EXPECT_EQ(
      off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n").status.message,
      "t.off:6:1: expected the corner count of face 0 that the rest of the file can hold (at most 2 entries "
      "in its 5 bytes), found '3'");
  EXPECT_EQ(off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1   \n").status.message,
            "t.off:7:1: expected a vertex index for corner 2 of face 0 (an integer), found end of file");
  EXPECT_EQ(
      off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n").status.message,
      "t.off:7:1: expected the end of the file after face 0 (the header's counts are used up), found '3'");
  EXPECT_EQ(off("OFF\n3 -1 0\n").status.message,
            "t.off:2:3: expected the face count (0 or more), found '-1'");
  EXPECT_EQ(off("OFF\n3 1 0 9\n").status.message,
            "t.off:2:7: expected the end of the counts line (vertices faces [edges]), found '9'");
  EXPECT_EQ(off("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "cloud.off").status.message,
            "cloud.off: no faces: the header says 3 vertices and 0 faces");
}

// ---- never throw, never crash ------------------------------------------------------------------

TEST(PlyOffReaders, EveryPrefixAndByteChangeFailsCleanly) {
  Elem strips{"tristrips", {{"int", "vertex_indices", "int"}}, {{{0, 1, 2, 3, -1, 4, 5, 6}}}};
  const std::vector<std::string> plys = {
      kHouseAscii,
      make_ply({vertex_element(kHouse), face_element(kHouseFaces, "uint", "int")}, Enc::Little),
      make_ply({vertex_element(zigzag()), strips}, Enc::Big),
  };
  const std::vector<std::string> offs = {
      kHouseOff, "STCOFF\n3 1\n0 0 0 1 0 0 0.5 0.5\n1 0 0 2 1 0\n0 1 0 3 0 1\n3 0 1 2\n"};
  size_t inputs = 0;
  auto check = [&](const std::string& bytes, bool is_ply) {
    ++inputs;
    Document doc;
    Status s = is_ply ? read_ply(bytes, "f.x", "mesh", &doc) : read_off(bytes, "f.x", "mesh", &doc);
    if (s.ok()) {
      EXPECT_EQ(check_document(doc), "");
    } else {
      EXPECT_EQ(s.message.rfind("f.x", 0), 0u) << s.message;
      EXPECT_EQ(s.message.find('\n'), std::string::npos) << s.message;
    }
  };
  const char kBytes[] = {'\0', '\xff', '9', '-', ' ', '\n', 'n', '.'};
  for (bool is_ply : {true, false})
    for (const std::string& f : is_ply ? plys : offs)
      for (size_t i = 0; i <= f.size(); ++i) {
        check(f.substr(0, i), is_ply);
        if (i < f.size())
          for (char b : kBytes) {
            std::string changed = f;
            changed[i] = b;
            check(changed, is_ply);
          }
      }
  EXPECT_GT(inputs, 5000u);
}

// ---- the shared corpus --------------------------------------------------------------------------

std::optional<std::string> raw_file(const std::string& relative) {
  auto dir = aam::testing::shared_dir();
  if (!dir) return std::nullopt;
  const std::string path = *dir + "/data/raw/" + relative;
  if (!std::filesystem::is_regular_file(path)) return std::nullopt;
  return path;
}

#define AAM_REQUIRE_RAW(path, relative)                                                                      \
  auto path = raw_file(relative);                                                                            \
  if (!path)                                                                                                 \
  GTEST_SKIP() << "the shared corpus file data/raw/" << relative                                             \
               << " is absent (../shared next to the checkout, or $AAM_SHARED_DIR)"

Result read_path(const std::string& path) {
  std::string error;
  std::optional<std::string> bytes = read_bytes(path, &error);
  EXPECT_TRUE(bytes) << error;
  return ply(bytes ? *bytes : std::string(), path);
}

TEST(PlyCorpus, IgeaTristripsGive268686Triangles) {
  AAM_REQUIRE_RAW(path, "common-3d-test-models/data/igea.ply");
  Result r = read_path(*path);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  // The header: 134345 vertices, one tristrips list.
  EXPECT_EQ(r.doc.vertex_count(), 134345u);
  EXPECT_EQ(r.doc.triangle_count(), 268686u);
  EXPECT_EQ(r.stats.strips, 1u);
  EXPECT_EQ(check_document(r.doc), "");
  for (const Triangle& t : r.doc.objects[0].groups[0].triangles)
    ASSERT_TRUE(t.v[0] != t.v[1] && t.v[1] != t.v[2] && t.v[0] != t.v[2]);
}

TEST(PlyCorpus, ScansGiveTheirHeaderCounts) {
  // Every face of these scans is a triangle, so the triangle count is the
  // header's face count; every vertex is kept.
  struct Scan {
    const char* file;
    size_t vertices, triangles;
  };
  const Scan scans[] = {
      {"draco/testdata/bun_zipper.ply", 35947, 69451},          // ASCII, confidence, intensity
      {"meshlab/sample/Laurana50k.ply", 27861, 49954},          // binary, colors with alpha
      {"meshlab/sample/rangemaps/lato315.ply", 62702, 120995}}; // a camera element, flags, quality
  size_t found = 0;
  for (const Scan& s : scans) {
    SCOPED_TRACE(s.file);
    auto path = raw_file(s.file);
    if (!path) continue;
    ++found;
    Result r = read_path(*path);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_EQ(r.doc.vertex_count(), s.vertices);
    EXPECT_EQ(r.doc.triangle_count(), s.triangles);
    EXPECT_EQ(r.stats.degenerate_triangles, 0u);
    EXPECT_EQ(check_document(r.doc), "");
  }
  if (found == 0)
    GTEST_SKIP() << "the scans of the shared corpus (data/raw under ../shared next to the checkout, or "
                    "$AAM_SHARED_DIR) are absent";
}

} // namespace
} // namespace aam::interop
