// The OBJ and STL readers of libaamio/interop (obj_reader.h, stl_reader.h,
// and read_mesh_file in aam/mesh_files.h): small files written inline with
// their documents counted by hand; polygons (fans, ear clipping, degenerate
// outlines); every bad index as an error at its line and column, and lenient
// mode counting them; the scene an OBJ keeps (objects, groups, materials from
// MTL libraries, smoothing groups, normals); STL's two encodings told apart
// by size; the hardening promises (special files refused, no allocation by a
// claimed count, every prefix failing cleanly); and, against OpenMesh's
// readers, the documents ordinary files gave before (skipped when the shared
// corpus is absent).

// note: OpenMesh's VectorT leaves its components uninitialized on purpose,
// and g++ 12 flags PropertyT copies of such values (inside <new_allocator.h>,
// hence before every include).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "obj_reader.h"
#include "plain_mesh.h"
#include "stl_reader.h"
#include "test_paths.h"

#include <aam/aamio.h>
#include <aam/mesh_files.h>
#include <aam/openmesh.h>

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>
#include <optional>
#include <string>
#include <vector>

// ---- the largest single allocation ---------------------------------------------

// As in test_ply_off_readers.cpp: a count the file cannot back must be
// refused before anything is sized by it.
static size_t g_largest_allocation = 0;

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

namespace fs = std::filesystem;

// ---- helpers ------------------------------------------------------------------------

struct Result {
  Status status;
  Document doc;
  MeshReadStats stats;
};

using Libraries = std::map<std::string, std::string>;

/// Reads OBJ bytes; material libraries come from `libraries` (name as the
/// `mtllib` line writes it -> bytes).
Result obj(const std::string& bytes, bool lenient = false, const Libraries& libraries = {},
           const std::string& name = "t.obj") {
  Result r;
  MeshReadOptions options;
  options.lenient = lenient;
  MaterialLibraryLoader load = [&](const std::string& lib, std::string* shown, std::string* error) {
    *shown = lib;
    auto it = libraries.find(lib);
    if (it == libraries.end()) {
      *error = "no such file";
      return std::optional<std::string>();
    }
    return std::optional<std::string>(it->second);
  };
  r.status = read_obj(bytes, name, "mesh", &r.doc, &r.stats, options, load);
  return r;
}

Result stl(const std::string& bytes, const std::string& name = "t.stl") {
  Result r;
  r.status = read_stl(bytes, name, "mesh", &r.doc, &r.stats);
  return r;
}

using plain_mesh::expected;
using plain_mesh::tri;

/// The document without what AAM files do not store (normals), as it reads
/// back from AAM text.
Document without_normals(Document d) {
  for (Object& o : d.objects) {
    o.normals.clear();
    for (Group& g : o.groups)
      g.normal_indices.clear();
  }
  return d;
}

/// The promises every document from a reader keeps: check_document passes,
/// and it writes and reads back equal through AAM text.
void expect_sound(const Document& doc) {
  EXPECT_EQ(check_document(doc), "");
  ReadResult back = read_memory(write_string(doc));
  ASSERT_TRUE(back.ok()) << back.error()->format();
  EXPECT_EQ(first_difference(without_normals(doc), *back.document), "");
}

/// Triangles as rows (three indices and the mask), which gtest can compare
/// and print.
std::vector<std::array<uint32_t, 4>> rows(const std::vector<Triangle>& triangles) {
  std::vector<std::array<uint32_t, 4>> out;
  for (const Triangle& t : triangles)
    out.push_back({t.v[0], t.v[1], t.v[2], t.smoothing});
  return out;
}

bool same_bits(float a, float b) {
  return std::memcmp(&a, &b, 4) == 0;
}

// ---- OBJ: the basic statements --------------------------------------------------------

const char* kCube = "v -1 -1 -1\n"
                    "v 1 -1 -1\n"
                    "v 1 1 -1\n"
                    "v -1 1 -1\n"
                    "v -1 -1 1\n"
                    "v 1 -1 1\n"
                    "v 1 1 1\n"
                    "v -1 1 1\n";
const std::vector<Vec3> kCubePositions = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                          {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

TEST(ObjReader, QuadCubeWithFourVtGivesTwelveTrianglesWithTheirCornersUvs) {
  // Six quads, each corner naming vt 1, 2, 3, 4 in turn. Each quad is
  // convex, so it becomes the fan (c0,c1,c2), (c0,c2,c3); the texture
  // vertices are the four vt in order of first use (the first triangle
  // uses vt 1 2 3, the second adds vt 4).
  const std::string file = std::string(kCube) + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                                "f 1/1 4/2 3/3 2/4\n"
                                                "f 5/1 6/2 7/3 8/4\n"
                                                "f 1/1 2/2 6/3 5/4\n"
                                                "f 2/1 3/2 7/3 6/4\n"
                                                "f 3/1 4/2 8/3 7/4\n"
                                                "f 4/1 1/2 5/3 8/4\n";
  Result r = obj(file);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const std::vector<Triangle> triangles = {tri(0, 3, 2), tri(0, 2, 1), tri(4, 5, 6), tri(4, 6, 7),
                                           tri(0, 1, 5), tri(0, 5, 4), tri(1, 2, 6), tri(1, 6, 5),
                                           tri(2, 3, 7), tri(2, 7, 6), tri(3, 0, 4), tri(3, 4, 7)};
  std::vector<TexTriangle> tex;
  for (int face = 0; face < 6; ++face) {
    tex.push_back({0, 1, 2});
    tex.push_back({0, 2, 3});
  }
  EXPECT_DOC(r.doc, expected(kCubePositions, triangles, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, tex));
  EXPECT_EQ(r.doc.triangle_count(), 12u);
  // Spelled out: each corner's UV is the vt its face named.
  const Object& o = r.doc.objects[0];
  const Vec2 vt[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (size_t t = 0; t < 12; ++t) {
    const int named[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (size_t k = 0; k < 3; ++k) {
      const Vec2 uv = o.tex_coords[o.groups[0].tex[0][t][k]];
      EXPECT_EQ(uv.x, vt[named[t % 2][k]].x);
      EXPECT_EQ(uv.y, vt[named[t % 2][k]].y);
    }
  }
  EXPECT_EQ(r.stats.faces, 6u);
  EXPECT_EQ(r.stats.invalid_faces, 0u);
  EXPECT_TRUE(r.stats.warnings.empty());
  expect_sound(r.doc);
}

TEST(ObjReader, NegativeIndicesCountBackFromTheLinesReadSoFar) {
  // The first face is v 1 2 3 with vt 1 2 2; after a fourth v and a third
  // vt, -4 is v 1, -1 is v 4 and vt 3.
  Result r = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\n"
                 "f -3/-2 -2/-1 -1/-1\n"
                 "v 0 1 0\nvt 0 1\n"
                 "f -4/-3 -2/-2 -1/-1\n");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {tri(0, 1, 2), tri(0, 2, 3)},
                             {{0, 0}, {1, 0}, {0, 1}}, {{0, 1, 1}, {0, 1, 2}}));
}

TEST(ObjReader, ExtrasCommentsContinuationsTabsAndCrLf) {
  // v with w and with a color, vt with w and without v, comments at line
  // starts and after values, a face continued over two lines, tabs, CR LF,
  // a UTF-8 byte order mark, blank lines.
  const std::string file = "\xEF\xBB\xBF# made by hand\r\n"
                           "v 0 0 0 1.0\r\n"
                           "v\t1 0 0 0.5 0.25 0.125   # red-ish\r\n"
                           "v 1 1 \\\r\n  0\r\n"
                           "\r\n"
                           "vt 0.5 0.25 0\r\n"
                           "vt 0.75\r\n"
                           "f 1/1 2/2 \\\r\n 3/1 # the only face\r\n";
  Result r = obj(file);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {tri(0, 1, 2)}, {{0.5f, 0.25f}, {0.75f, 0}},
                             {{0, 1, 0}}));
  // A `#` right after a number is no comment: MSVC's NaN is refused.
  EXPECT_EQ(obj("v 0 0 -1.#IND\n").status.message,
            "t.obj:1:7: expected the z coordinate of vertex 1 (a number), found '-1.#IND'");
}

TEST(ObjReader, FacesWithoutUvsInAnObjectWithUvsGetZero) {
  // Face 2 has no vt: its corners get UV (0, 0), a texture vertex of its
  // own (first used after vt 1 2 3).
  Result r = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0.5 0.5\nvt 1 0\nvt 1 1\n"
                 "f 1/1 2/2 3/3\nf 1 3 4\n");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {tri(0, 1, 2), tri(0, 2, 3)},
                             {{0.5f, 0.5f}, {1, 0}, {1, 1}, {0, 0}}, {{0, 1, 2}, {3, 3, 3}}));
}

TEST(ObjReader, NormalsAreKeptWhenEveryFaceHasThem) {
  // vn 2 and 1 in order of first use; a face that repeats a normal shares it.
  Result r = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 0.6 0.8\n"
                 "f 1//2 2//1 3//1\nf 1/ /1 3//2 4//2\n");
  // (`1/ /1` is no corner.)
  EXPECT_EQ(r.status.message, "t.obj:8:3: expected a face corner (v, v/vt, v//vn or v/vt/vn, with integer "
                              "indices), found '1/'");
  r = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 0.6 0.8\n"
          "f 1//2 2//1 3//1\nf 1//1 3//2 4//2\n");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Object& o = r.doc.objects[0];
  ASSERT_EQ(o.normals.size(), 2u);
  EXPECT_EQ(o.normals[0].y, 0.6f);
  EXPECT_EQ(o.normals[1].z, 1.0f);
  using N = std::array<uint32_t, 3>;
  EXPECT_EQ(o.groups[0].normal_indices, (std::vector<N>{{0, 1, 1}, {1, 0, 0}}));
  expect_sound(r.doc);
  // One face without vn: no normals for the object.
  Result some = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1 3 4\n");
  ASSERT_TRUE(some.status.ok()) << some.status.message;
  EXPECT_TRUE(some.doc.objects[0].normals.empty());
  EXPECT_TRUE(some.doc.objects[0].groups[0].normal_indices.empty());
  // A NaN normal (written for degenerate faces by some exporters) is read,
  // and the object using it gets no normals, with a warning.
  Result nan = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nvn nan nan nan\nf 1//1 2//1 3//1\n");
  ASSERT_TRUE(nan.status.ok()) << nan.status.message;
  EXPECT_TRUE(nan.doc.objects[0].normals.empty());
  ASSERT_EQ(nan.stats.warnings.size(), 1u);
  EXPECT_EQ(nan.stats.warnings[0], "t.obj: object 'mesh' uses normal 1, which is not finite: the object gets "
                                   "no normals (the normals filter computes them)");
  expect_sound(nan.doc);
}

TEST(ObjReader, LinesPointsAndOtherStatementsAreSkippedAndCounted) {
  Result r = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 2 2\nl 1 2 3\np 1\np 2\n"
                 "vp 0.5\ncstype bezier\nlod 3\nfrobnicate 7\nvp 0.25\n"
                 "f 1 2 3\n");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {tri(0, 1, 2)}));
  EXPECT_EQ(r.stats.lines, 1u);
  EXPECT_EQ(r.stats.points, 2u);
  EXPECT_EQ(r.stats.other_statements, 5u);
  EXPECT_EQ(r.stats.unused_vertices, 1u); // v 4: dropped, no face uses it
  EXPECT_EQ(
      r.stats.warnings,
      (std::vector<std::string>{
          "t.obj:8:1: 'vp' statements skipped (free-form geometry is not read)",
          "t.obj:9:1: 'cstype' statements skipped (free-form geometry is not read)",
          "t.obj:10:1: 'lod' statements skipped (a display or rendering attribute AAM has no place for)",
          "t.obj:11:1: 'frobnicate' statements skipped (not an OBJ statement this reader knows)"}));
  // Lines and points alone are no faces.
  EXPECT_EQ(obj("v 0 0 0\nv 1 0 0\nl 1 2\n", false, {}, "lines.obj").status.message,
            "lines.obj: no faces: 2 'v' lines and 0 faces (1 'l' lines skipped)");
}

// ---- OBJ: bad faces -------------------------------------------------------------------------

const char* kThree = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n"; // the face is line 5

TEST(ObjReaderErrors, EveryBadIndexIsAnErrorAtItsLineAndColumn) {
  struct Case {
    std::string face, message;
  };
  const std::vector<Case> cases = {
      {"f 1 2 0", "t.obj:5:7: expected a v index in 1..3 or -3..-1 (the 3 'v' lines so far), found '0'"},
      {"f 1 2 4", "t.obj:5:7: expected a v index in 1..3 or -3..-1 (the 3 'v' lines so far), found '4'"},
      {"f -4 1 2", "t.obj:5:3: expected a v index in 1..3 or -3..-1 (the 3 'v' lines so far), found '-4'"},
      {"f 1 2 99999999999999999999",
       "t.obj:5:7: expected a face corner (v, v/vt, v//vn or v/vt/vn, with integer indices), found "
       "'99999999999999999999'"},
      // A vt index beyond the list: named as such, not "not a finite number".
      {"f 1/1 2/2 3/1",
       "t.obj:5:9: expected a vt index in 1..1 or -1..-1 (the 1 'vt' lines so far), found '2'"},
      {"f 1/0 2/1 3/1",
       "t.obj:5:5: expected a vt index in 1..1 or -1..-1 (the 1 'vt' lines so far), found '0'"},
      {"f 1//1 2//1 3//1",
       "t.obj:5:6: expected a vn index, but no 'vn' line comes before this face, found '1'"},
      {"f 1 2", "t.obj:5:6: expected 3 or more corners for the face (it has 2), found end of line"},
      {"f", "t.obj:5:2: expected 3 or more corners for the face (it has 0), found end of line"},
      {"f 1/1 2//1 3",
       "t.obj:5:7: expected a corner of the form v/vt, as the face's first ('1/1'), found '2//1'"},
      {"f 1 2/1 3", "t.obj:5:5: expected a corner of the form v, as the face's first ('1'), found '2/1'"},
      {"f 1 2 x",
       "t.obj:5:7: expected a face corner (v, v/vt, v//vn or v/vt/vn, with integer indices), found "
       "'x'"},
      {"f 1 2 3/",
       "t.obj:5:7: expected a face corner (v, v/vt, v//vn or v/vt/vn, with integer indices), found "
       "'3/'"},
      {"f 1 2 3/1/1/1",
       "t.obj:5:7: expected a face corner (v, v/vt, v//vn or v/vt/vn, with integer indices), "
       "found '3/1/1/1'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.face);
    Result r = obj(kThree + c.face + "\n");
    EXPECT_EQ(r.status.code, Status::Code::InvalidInput);
    EXPECT_EQ(r.status.message, c.message);
  }
  // Forward references: the v line comes after the face.
  EXPECT_EQ(obj("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n").status.message,
            "t.obj:3:7: expected a v index in 1..2 or -2..-1 (the 2 'v' lines so far), found '3'");
  EXPECT_EQ(obj("f 1 2 3\n").status.message,
            "t.obj:1:3: expected a v index, but no 'v' line comes before this face, found '1'");
}

TEST(ObjReaderErrors, BadValuesNameTheirVertex) {
  EXPECT_EQ(obj("v 0 0 0\nv 1 nan 0\n").status.message,
            "t.obj:2:5: expected a finite number for the y coordinate of vertex 2, found 'nan'");
  EXPECT_EQ(obj("v 0 0 inf\n").status.message,
            "t.obj:1:7: expected a finite number for the z coordinate of vertex 1, found 'inf'");
  EXPECT_EQ(obj("v 0 0\n").status.message,
            "t.obj:1:6: expected the z coordinate of vertex 1 (a number), found end of line");
  EXPECT_EQ(obj("v 0 0 0 1 2 3 4 5\n").status.message,
            "t.obj:1:17: expected the end of the 'v' line, found '5'");
  EXPECT_EQ(obj("vt 0.5 nan\n").status.message,
            "t.obj:1:8: expected a finite number for the v of texture coordinate 1, found 'nan'");
  EXPECT_EQ(obj("vn 0 0\n").status.message,
            "t.obj:1:7: expected the z of normal 1 (a number), found end of line");
  EXPECT_EQ(obj("s -1\n").status.message,
            "t.obj:1:3: expected a smoothing group (an integer 0 or more, or 'off'), found '-1'");
  EXPECT_TRUE(obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 # a comment\n").status.ok());
}

TEST(ObjReader, LenientModeDropsInvalidFacesAndCountsThem) {
  // Faces 2 (index 0), 3 (two corners), 4 (mixed forms) and 6 (vt beyond)
  // are invalid; 1 and 5 stay.
  const std::string file = std::string(kThree) + "f 1 2 3\n"        // line 5
                                                 "f 1 0 3\n"        // 6
                                                 "f 1 2\n"          // 7
                                                 "f 1/1 2 3\n"      // 8
                                                 "f 3 2 1\n"        // 9
                                                 "f 1/1 2/1 3/7\n"; // 10
  const Status strict = obj(file).status;
  EXPECT_EQ(strict.message,
            "t.obj:6:5: expected a v index in 1..3 or -3..-1 (the 3 'v' lines so far), found '0'");
  Result r = obj(file, true);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {tri(0, 1, 2), tri(2, 1, 0)}));
  EXPECT_EQ(r.stats.faces, 6u);
  EXPECT_EQ(r.stats.invalid_faces, 4u);
  EXPECT_EQ(r.stats.first_invalid, strict.message);
  // Malformed text is an error even so: it is not one bad face.
  EXPECT_EQ(
      obj(std::string(kThree) + "f 1 2 3\nf 1 two 3\n", true).status.message,
      "t.obj:6:5: expected a face corner (v, v/vt, v//vn or v/vt/vn, with integer indices), found 'two'");
  // Every face invalid: no faces, saying why.
  EXPECT_EQ(obj(std::string(kThree) + "f 1 2\nf 4 5 6\n", true).status.message,
            "t.obj: no faces: 3 'v' lines and 2 faces (2 invalid faces dropped)");
}

// ---- OBJ: polygons --------------------------------------------------------------------------

/// An OBJ of one polygon through `points`, in order.
std::string polygon_obj(const std::vector<Vec3>& points) {
  std::string s;
  char buf[128];
  for (const Vec3& p : points) {
    std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", p.x, p.y, p.z);
    s += buf;
  }
  s += "f";
  for (size_t i = 0; i < points.size(); ++i)
    s += " " + std::to_string(i + 1);
  return s + "\n";
}

double signed_area_xy(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * ((double(b.x) - a.x) * (double(c.y) - a.y) - (double(b.y) - a.y) * (double(c.x) - a.x));
}

bool inside_polygon_xy(const std::vector<Vec3>& poly, double x, double y) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double xi = poly[i].x, yi = poly[i].y, xj = poly[j].x, yj = poly[j].y;
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

bool inside_triangle_xy(const Vec3& a, const Vec3& b, const Vec3& c, double x, double y) {
  const Vec3 p{float(x), float(y), 0};
  const double d1 = signed_area_xy(a, b, p), d2 = signed_area_xy(b, c, p), d3 = signed_area_xy(c, a, p);
  return (d1 > 0 && d2 > 0 && d3 > 0) || (d1 < 0 && d2 < 0 && d3 < 0);
}

/// The triangles of a counter-clockwise polygon in the z = 0 plane tile it:
/// n - 2 of them, none inverted, their areas summing to the polygon's, and
/// every sample point strictly inside the polygon in exactly one of them
/// (points outside in none).
void expect_tiles(const std::vector<Vec3>& poly, const Document& doc) {
  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  const std::vector<Triangle>& tris = o.groups[0].triangles;
  ASSERT_EQ(tris.size(), poly.size() - 2);
  double area = 0, polygon_area = 0;
  for (size_t i = 0; i < poly.size(); ++i)
    polygon_area += signed_area_xy(Vec3{0, 0, 0}, poly[i], poly[(i + 1) % poly.size()]);
  for (const Triangle& t : tris) {
    const double a = signed_area_xy(o.positions[t.v[0]], o.positions[t.v[1]], o.positions[t.v[2]]);
    EXPECT_GT(a, 0) << "an inverted or empty triangle";
    area += a;
  }
  EXPECT_NEAR(area, polygon_area, 1e-9 * std::fabs(polygon_area));
  float lo_x = poly[0].x, hi_x = lo_x, lo_y = poly[0].y, hi_y = lo_y;
  for (const Vec3& p : poly) {
    lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  }
  // Irrational-looking offsets keep samples off the edges.
  for (double x = lo_x + 0.00371; x < hi_x; x += (hi_x - lo_x) / 61.3)
    for (double y = lo_y + 0.00529; y < hi_y; y += (hi_y - lo_y) / 57.7) {
      int covering = 0;
      for (const Triangle& t : tris)
        covering += inside_triangle_xy(o.positions[t.v[0]], o.positions[t.v[1]], o.positions[t.v[2]], x, y);
      ASSERT_EQ(covering, inside_polygon_xy(poly, x, y) ? 1 : 0) << "at " << x << ", " << y;
    }
}

TEST(ObjPolygons, ConvexPolygonsBecomeTheFanFromTheirFirstCorner) {
  // A convex hexagon, and a quad whose third corner lies on the line of its
  // neighbors (collinear corners still count as convex).
  Result hex = obj(polygon_obj({{0, 0, 0}, {2, 0, 0}, {3, 1, 0}, {2, 2, 0}, {0, 2, 0}, {-1, 1, 0}}));
  ASSERT_TRUE(hex.status.ok()) << hex.status.message;
  EXPECT_EQ(rows(hex.doc.objects[0].groups[0].triangles),
            rows({tri(0, 1, 2), tri(0, 2, 3), tri(0, 3, 4), tri(0, 4, 5)}));
  Result straight = obj(polygon_obj({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}));
  ASSERT_TRUE(straight.status.ok()) << straight.status.message;
  EXPECT_EQ(rows(straight.doc.objects[0].groups[0].triangles), rows({tri(0, 1, 2), tri(0, 2, 3)}));
  // (0,1,2) is a zero-area triangle with three distinct vertices: kept, as
  // OpenMesh keeps it.
}

TEST(ObjPolygons, ConcavePolygonsAreEarClipped) {
  // An L (concave at corner 3), where the fan from corner 0 would cover
  // the notch; a comb with three teeth; both counter-clockwise.
  const std::vector<Vec3> ell = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  const std::vector<Vec3> comb = [] {
    std::vector<Vec3> p = {{0, 0, 0}, {5, 0, 0}};
    for (int tooth = 2; tooth >= 0; --tooth) {
      const float x = float(tooth) * 2 + 1;
      p.push_back({x, 3, 0});
      p.push_back({x - 0.5f, 3, 0});
      p.push_back({x - 0.5f, 1, 0});
      if (tooth > 0) p.push_back({x - 1.5f, 1, 0});
    }
    p.push_back({0, 1, 0});
    return p;
  }();
  for (const std::vector<Vec3>* poly : {&ell, &comb}) {
    SCOPED_TRACE(poly->size());
    Result r = obj(polygon_obj(*poly));
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    expect_tiles(*poly, r.doc);
    expect_sound(r.doc);
  }
  // The same L turned clockwise: every triangle is clockwise too.
  std::vector<Vec3> backwards(ell.rbegin(), ell.rend());
  Result cw = obj(polygon_obj(backwards));
  ASSERT_TRUE(cw.status.ok()) << cw.status.message;
  for (const Triangle& t : cw.doc.objects[0].groups[0].triangles)
    EXPECT_LT(signed_area_xy(cw.doc.objects[0].positions[t.v[0]], cw.doc.objects[0].positions[t.v[1]],
                             cw.doc.objects[0].positions[t.v[2]]),
              0);
}

TEST(ObjPolygons, ConcavePolygonsInAnyPlaneKeepTheirWinding) {
  // The L rotated out of the z = 0 plane: every triangle's normal points
  // along the polygon's (Newell) normal, and the areas add up to 3.
  const std::vector<Vec3> ell = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  const double c = std::cos(0.7), s = std::sin(0.7);
  std::vector<Vec3> tilted;
  for (const Vec3& p : ell) // about x by 0.7, then about z by 0.7
    tilted.push_back({float(c * p.x - s * (c * p.y)), float(s * p.x + c * (c * p.y)), float(s * p.y + 5)});
  Result r = obj(polygon_obj(tilted));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Object& o = r.doc.objects[0];
  ASSERT_EQ(o.groups[0].triangles.size(), 4u);
  const double normal[3] = {s * s, -c * s, c}; // the rotated +z
  double area = 0;
  for (const Triangle& t : o.groups[0].triangles) {
    const Vec3 &a = o.positions[t.v[0]], &b = o.positions[t.v[1]], &d = o.positions[t.v[2]];
    const double u[3] = {double(b.x) - a.x, double(b.y) - a.y, double(b.z) - a.z};
    const double v[3] = {double(d.x) - a.x, double(d.y) - a.y, double(d.z) - a.z};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double along = (n[0] * normal[0] + n[1] * normal[1] + n[2] * normal[2]) / 2;
    EXPECT_GT(along, 0);
    area += along;
  }
  EXPECT_NEAR(area, 3.0, 1e-5);
}

TEST(ObjPolygons, DegenerateAndSelfIntersectingPolygonsDoNotCrashOrLoop) {
  struct Case {
    const char* name;
    std::vector<Vec3> points;
  };
  const std::vector<Case> cases = {
      {"collinear", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}}},
      {"one point", {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}},
      {"bowtie", {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}},
      {"pentagram",
       {{0, 1, 0},
        {0.5878f, -0.809f, 0},
        {-0.9511f, 0.309f, 0},
        {0.9511f, 0.309f, 0},
        {-0.5878f, -0.809f, 0}}},
      {"spike back", {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {1, 1, 0}}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Result r = obj(polygon_obj(c.points));
    if (r.status.ok()) {
      // n - 2 triangles, minus those with a repeated vertex (none here: all
      // indices differ), each from the polygon's corners.
      EXPECT_EQ(r.doc.triangle_count(), c.points.size() - 2);
      expect_sound(r.doc);
    }
  }
  // A polygon of 20001 corners, concave at every other one (a saw): done
  // quickly, with n - 2 triangles (ear clipping or, past its work bound, the
  // fan of what is left).
  std::vector<Vec3> saw;
  for (int i = 0; i <= 10000; ++i)
    saw.push_back({float(i), (i % 2) ? 1.0f : 0.5f, 0});
  for (int i = 10000; i >= 1; --i)
    saw.push_back({float(i) - 0.5f, -1.0f - float(i % 3), 0});
  const auto start = std::chrono::steady_clock::now();
  Result r = obj(polygon_obj(saw));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.doc.triangle_count(), saw.size() - 2);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(ObjPolygons, TrianglesWithARepeatedVertexAreDroppedAndCounted) {
  // 1 2 2 3 is the triangle 1 2 3 (its fan's first triangle repeats 2), as
  // OpenMesh reads it; 1 2 1 is nothing.
  Result r = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 2 3\nf 1 2 1\n");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_DOC(r.doc, expected({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {tri(0, 1, 2)}));
  EXPECT_EQ(r.stats.degenerate_triangles, 2u);
}

// ---- OBJ: the scene ---------------------------------------------------------------------------

const char* kLibrary = "# two materials and a third\n"                             // 1
                       "newmtl red\n"                                              // 2
                       "Ka 0.1 0.2 0.3\n"                                          // 3
                       "Kd 1 0 0\n"                                                // 4
                       "Ks 0.5\n"                                                  // 5
                       "Ns 500\n"                                                  // 6
                       "d 0.25\n"                                                  // 7
                       "illum 2\n"                                                 // 8
                       "map_Kd -s 1 1 1 -o 0.5 0.5 -clamp on maps\\red wood.png\n" // 9
                       "\n"                                                        // 10
                       "newmtl blue\n"                                             // 11
                       "Kd 0 0 1\n"                                                // 12
                       "Tr 0.375\n"                                                // 13
                       "Ns 2000\n"                                                 // 14
                       "newmtl green\n"                                            // 15
                       "Kd 0 1 0\n";                                               // 16

const char* kScene = "mtllib m.mtl\n" // 1
                     "v 0 0 0\n"      // 2  v1
                     "v 1 0 0\n"      // 3  v2
                     "v 1 1 0\n"      // 4  v3
                     "v 0 1 0\n"      // 5  v4
                     "v 9 9 9\n"      // 6  v5, unused
                     "v 0 0 1\n"      // 7  v6
                     "v 1 0 1\n"      // 8  v7
                     "v 1 1 1\n"      // 9  v8
                     "usemtl red\n"   // 10
                     "f 1 2 3\n"      // 11 object "mesh" (the stem): red
                     "s 1\n"          // 12
                     "f 1 3 4\n"      // 13 red, mask 1
                     "o second\n"     // 14
                     "usemtl blue\n"  // 15
                     "s 2\n"          // 16
                     "f 6 7 8\n"      // 17 blue, mask 2
                     "usemtl red\n"   // 18
                     "s 33\n"         // 19
                     "f 6 8 2\n"      // 20 red, mask 1 << 0 (33 - 1 = 32, mod 32 = 0)
                     "g part\n"       // 21
                     "s off\n"        // 22
                     "f 7 8 3\n"      // 23 red again, a new group, mask 0
                     "usemtl\n"       // 24
                     "f 2 7 3\n"      // 25 no material: sub-material "default"
                     "o third\n"      // 26
                     "usemtl blue\n"  // 27
                     "f 6 7 4\n";     // 28 blue only

Material standard(const std::string& name, Color am, Color di, Color sp, float tr, float sh) {
  Material m;
  m.name = name;
  m.class_name = "Standard";
  m.ambient = am;
  m.diffuse = di;
  m.specular = sp;
  m.transparency = tr;
  m.shininess = sh;
  m.primary.flag = Flag::No;
  m.secondary.flag = Flag::No;
  return m;
}

TEST(ObjScene, ObjectsGroupsMaterialsAndSmoothingGroups) {
  Result r = obj(kScene, false, {{"m.mtl", kLibrary}});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_TRUE(r.stats.warnings.empty()) << r.stats.warnings[0];
  EXPECT_EQ(r.stats.unused_vertices, 1u);
  const Document& d = r.doc;
  EXPECT_TRUE(d.smoothing_groups_enabled); // the file has `s` lines

  // Materials, in order of first use: red (by "mesh"), the Multi of
  // "second" (blue, red, default), blue (by "third").
  Material red = standard("red", {0.1f, 0.2f, 0.3f}, {1, 0, 0}, {0.5f, 0.5f, 0.5f}, 0.75f, 0.5f);
  red.primary.flag = Flag::Yes;
  red.primary.texture.file = "maps\\red wood.png";
  // Ka unset: 0.2; Ks unset: 0; Ns 2000 / 1000 clamped to 1.
  Material blue = standard("blue", {0.2f, 0.2f, 0.2f}, {0, 0, 1}, {0, 0, 0}, 0.375f, 1.0f);
  Material fallback = standard("default", {0.2f, 0.2f, 0.2f}, {0.8f, 0.8f, 0.8f}, {0, 0, 0}, 0, 0);
  Document want;
  want.smoothing_groups_enabled = true;
  red.id = 0;
  want.materials.push_back(red);
  Material multi;
  multi.id = 1;
  multi.name = "Multi: blue, red, default";
  multi.class_name = "Multi";
  multi.sub_materials.emplace();
  for (Material sub : {blue, red, fallback}) {
    sub.id = static_cast<int32_t>(multi.sub_materials->size());
    multi.sub_materials->push_back(sub);
  }
  want.materials.push_back(multi);
  blue.id = 2;
  want.materials.push_back(blue);

  auto object = [](int32_t id, const char* name, int32_t material, std::vector<Vec3> positions) {
    Object o;
    o.id = id;
    o.name = name;
    o.parent = -1;
    o.material_id = material;
    o.positions = std::move(positions);
    return o;
  };
  auto group = [](int32_t id, std::vector<Triangle> triangles) {
    Group g;
    g.id = id;
    g.triangles = std::move(triangles);
    return g;
  };
  // "mesh": v1..v4; one group (an `s` does not start one), id = MatID 0.
  Object mesh = object(0, "mesh", 0, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  mesh.groups.push_back(group(0, {tri(0, 1, 2, 0), tri(0, 2, 3, 1)}));
  // "second": v2 v3 v6 v7 v8 in file order (local 0..4); groups blue (sub
  // 0), red (1), red after `g` (1), no material (2).
  Object second = object(1, "second", 1, {{1, 0, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}});
  second.groups.push_back(group(0, {tri(2, 3, 4, 2)}));
  second.groups.push_back(group(1, {tri(2, 4, 0, 1)}));
  second.groups.push_back(group(1, {tri(3, 4, 1, 0)}));
  second.groups.push_back(group(2, {tri(0, 3, 1, 0)}));
  // "third": v4 v6 v7; blue alone: MatID 2, group id 2; mask 0 (`s off`
  // still holds).
  Object third = object(2, "third", 2, {{0, 1, 0}, {0, 0, 1}, {1, 0, 1}});
  third.groups.push_back(group(2, {tri(1, 2, 0, 0)}));
  want.objects = {mesh, second, third};
  EXPECT_DOC(d, want);
  expect_sound(d);
}

TEST(ObjScene, SmoothingMasksAndSmGEnabled) {
  // s N -> 1 << ((N - 1) % 32); s 0 and s off -> 0; s on -> 1.
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::vector<std::pair<std::string, uint32_t>> cases = {
      {"1", 1u},        {"2", 2u}, {"5", 16u},  {"32", 1u << 31}, {"33", 1u},
      {"64", 1u << 31}, {"0", 0u}, {"off", 0u}, {"on", 1u}};
  for (const auto& [arg, mask] : cases) {
    SCOPED_TRACE(arg);
    Result r = obj(v + "s " + arg + "\nf 1 2 3\n");
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_TRUE(r.doc.smoothing_groups_enabled);
    EXPECT_EQ(r.doc.objects[0].groups[0].triangles[0].smoothing, mask);
  }
  // Faces before the first `s` have mask 0; without any `s`, no SmGEnabled.
  Result before = obj(v + "f 1 2 3\ns 4\nf 3 2 1\n");
  ASSERT_TRUE(before.status.ok());
  EXPECT_EQ(rows(before.doc.objects[0].groups[0].triangles), rows({tri(0, 1, 2, 0), tri(2, 1, 0, 8)}));
  Result none = obj(v + "f 1 2 3\n");
  ASSERT_TRUE(none.status.ok());
  EXPECT_FALSE(none.doc.smoothing_groups_enabled);
}

TEST(ObjScene, ObjectNamesAndObjectsWithoutFaces) {
  // Names are the rest of the line (inner blanks kept, a comment dropped);
  // an `o` without a name takes the stem; objects without triangles (only
  // a line, or nothing) are not kept.
  Result r = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                 "o empty\n"
                 "o lines only\nl 1 2\n"
                 "o  my  chair  # the chair\nf 1 2 3\n"
                 "o\nf 3 2 1\n");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_EQ(r.doc.objects.size(), 2u);
  EXPECT_EQ(r.doc.objects[0].name, "my  chair");
  EXPECT_EQ(r.doc.objects[0].id, 0);
  EXPECT_EQ(r.doc.objects[1].name, "mesh");
  EXPECT_EQ(r.doc.objects[1].id, 1);
  expect_sound(r.doc);
}

TEST(ObjScene, ObjectsKeepOnlyTheVerticesTheyUseInFileOrder) {
  // Vertices shared by two objects are copied into each; faces that name
  // them out of order still get them in file order.
  Result r = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 5 5 5\n"
                 "o a\nf 4 2 1\n"
                 "o b\nf 2 4 3\n");
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Object &a = r.doc.objects[0], &b = r.doc.objects[1];
  EXPECT_EQ(a.positions.size(), 3u); // v1 v2 v4
  EXPECT_EQ(a.positions[2].x, 1.0f);
  EXPECT_EQ(rows(a.groups[0].triangles), rows({tri(2, 1, 0)}));
  EXPECT_EQ(b.positions.size(), 3u); // v2 v3 v4
  EXPECT_EQ(rows(b.groups[0].triangles), rows({tri(0, 2, 1)}));
  EXPECT_EQ(r.stats.unused_vertices, 1u);
}

TEST(ObjScene, MissingLibrariesAndUnknownMaterialsAreWarnings) {
  const std::string file = "mtllib gone.mtl\n"
                           "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                           "usemtl red\n"
                           "f 1 2 3\n";
  Result r = obj(file);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.doc.objects[0].material_id, -1); // no material
  EXPECT_TRUE(r.doc.materials.empty());
  EXPECT_EQ(r.stats.warnings,
            (std::vector<std::string>{
                "t.obj:1:8: the material library 'gone.mtl' cannot be read (no such file); its materials are "
                "unknown",
                "t.obj:5:8: material 'red' is in no material library read: its faces get no material"}));
  // Several libraries on one line (one missing); a name with a space that is
  // one file; values the library gets wrong are warnings too.
  Result several = obj("mtllib a.mtl nope.mtl\nmtllib with space.mtl\n"
                       "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\nusemtl y\nf 3 2 1\n",
                       false,
                       {{"a.mtl", "newmtl x\nKd 0.5\nKs abc\nKa spectral f.rfl\nmap_Kd -clamp on\n"},
                        {"with space.mtl", "Kd 1 1 1\nnewmtl y\nnewmtl x\nKd 1 1 1\n"}});
  ASSERT_TRUE(several.status.ok()) << several.status.message;
  EXPECT_EQ(several.stats.warnings,
            (std::vector<std::string>{
                "a.mtl:3:4: expected a finite number for 'Ks' of material 'x', found 'abc'; ignored",
                "a.mtl:4:4: 'Ka' spectral of material 'x' is not supported (only r g b): ignored",
                "a.mtl:5:1: 'map_Kd' of material 'x' names no file: ignored",
                "t.obj:1:8: the material library 'nope.mtl' cannot be read (no such file); its materials are "
                "unknown",
                "with space.mtl:1:1: 'Kd' before any 'newmtl': ignored",
                "with space.mtl:3:1: material 'x' is defined again: the first definition is kept"}));
  ASSERT_EQ(several.doc.materials.size(), 1u); // one object, two materials: a Multi
  const std::vector<Material>& subs = *several.doc.materials[0].sub_materials;
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(*subs[0].name, "x");
  EXPECT_EQ(subs[0].diffuse->g, 0.5f); // "Kd 0.5" is a gray
  EXPECT_EQ(subs[0].specular->r, 0.0f);
  EXPECT_EQ(*subs[1].name, "y");
  expect_sound(several.doc);
}

TEST(ObjScene, EveryGAndUsemtlStartsAGroup) {
  // The same material twice still gives two groups; `g` too; `s` and `o`
  // aside, nothing else does.
  Result r = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\nf 3 2 1\nusemtl a\nf 1 2 3\ng x\ns 1\nf 3 2 "
                 "1\ng x\ng y\nf 1 2 3\n",
                 false, {{"m.mtl", "newmtl a\n"}});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Object& o = r.doc.objects[0];
  ASSERT_EQ(o.groups.size(), 4u); // empty groups (g x, g y without faces) are not kept
  EXPECT_EQ(o.groups[0].triangles.size(), 2u);
  EXPECT_EQ(o.groups[1].triangles.size(), 1u);
  EXPECT_EQ(o.groups[2].triangles.size(), 1u);
  EXPECT_EQ(o.groups[3].triangles.size(), 1u);
  EXPECT_EQ(o.material_id, -1); // no `mtllib`: 'a' is unknown
}

TEST(ObjScene, EachLibraryIsReadOnceAndAtMost64) {
  // 100 lines naming one library read it once; 70 distinct names read the
  // first 64 and say so once.
  std::string file;
  for (int i = 0; i < 100; ++i)
    file += "mtllib same.mtl\n";
  Libraries libraries = {{"same.mtl", "newmtl a\n"}};
  for (int i = 0; i < 70; ++i) {
    file += "mtllib l" + std::to_string(i) + ".mtl\n";
    libraries["l" + std::to_string(i) + ".mtl"] = "newmtl m" + std::to_string(i) + "\n";
  }
  file += "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m62\nf 1 2 3\n";
  size_t loads = 0;
  MaterialLibraryLoader load = [&](const std::string& lib, std::string* shown, std::string*) {
    ++loads;
    *shown = lib;
    return std::optional<std::string>(libraries.at(lib));
  };
  Document doc;
  MeshReadStats stats;
  ASSERT_TRUE(read_obj(file, "t.obj", "mesh", &doc, &stats, {}, load).ok());
  EXPECT_EQ(loads, 64u); // same.mtl and l0..l62
  EXPECT_EQ(stats.warnings,
            (std::vector<std::string>{"t.obj:164:8: more than 64 material libraries: this one "
                                      "and those after it are not read"}));
  ASSERT_EQ(doc.materials.size(), 1u);
  EXPECT_EQ(*doc.materials[0].name, "m62");
}

/// A directory under the system's temporary directory, removed at the end.
struct TempDir {
  fs::path path;
  TempDir() {
    char name[] = "/tmp/aam_obj_XXXXXX";
    path = ::mkdtemp(name);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path / name, std::ios::binary) << bytes;
  }
};

TEST(ObjFiles, LibrariesRelativeToTheObjInAnyCase) {
  TempDir dir;
  fs::create_directory(dir.path / "Mats");
  dir.write("scene.obj", "mtllib mats\\M.MTL\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  dir.write("Mats/m.mtl", "newmtl red\nKd 1 0 0\n");
  Document doc;
  MeshReadStats stats;
  Status s = read_mesh_file((dir.path / "scene.obj").string(), Format::Obj, "scene", &doc, {}, &stats);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(stats.warnings.empty()) << stats.warnings[0];
  ASSERT_EQ(doc.materials.size(), 1u);
  EXPECT_EQ(*doc.materials[0].name, "red");
  EXPECT_EQ(doc.objects[0].name, "scene");
  EXPECT_EQ(doc.objects[0].material_id, 0);
}

TEST(ObjFiles, ALibraryThatIsAFifoIsRefusedAtOnce) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir.path / "pipe.mtl").c_str(), 0600), 0);
  dir.write("scene.obj", "mtllib pipe.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  Document doc;
  MeshReadStats stats;
  const auto start = std::chrono::steady_clock::now();
  Status s = read_mesh_file((dir.path / "scene.obj").string(), Format::Obj, "scene", &doc, {}, &stats);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  ASSERT_TRUE(s.ok()) << s.message; // a library is never an error
  ASSERT_EQ(stats.warnings.size(), 1u);
  EXPECT_EQ(stats.warnings[0], (dir.path / "scene.obj").string() + ":1:8: the material library '" +
                                   (dir.path / "pipe.mtl").string() +
                                   "' cannot be read (it is a FIFO (named pipe), not a regular file); its "
                                   "materials are unknown");
}

TEST(ObjFiles, AnObjThatIsADeviceOrAFifoIsRefusedAtOnce) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir.path / "pipe.obj").c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", dir.path / "zero.stl");
  for (const char* name : {"pipe.obj", "zero.stl"}) {
    SCOPED_TRACE(name);
    Document doc;
    const auto start = std::chrono::steady_clock::now();
    const std::string path = (dir.path / name).string();
    Status s = read_mesh_file(path, *format_from_path(path), "x", &doc);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
    EXPECT_EQ(s.code, Status::Code::IoError);
    EXPECT_EQ(s.message.rfind(path + ": cannot read the file: it is a ", 0), 0u) << s.message;
  }
}

// ---- STL ----------------------------------------------------------------------------------------

struct Facet {
  Vec3 normal;
  Vec3 corners[3];
};

std::string binary_stl(const std::vector<Facet>& facets, const std::string& header = "binary by the test",
                       std::optional<uint32_t> count = std::nullopt) {
  std::string out = header;
  out.resize(80, ' ');
  const uint32_t n = count ? *count : static_cast<uint32_t>(facets.size());
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const Facet& f : facets) {
    out.append(reinterpret_cast<const char*>(&f.normal), 12);
    for (const Vec3& c : f.corners)
      out.append(reinterpret_cast<const char*>(&c), 12);
    out.append("\0\0", 2);
  }
  return out;
}

// Two triangles of a square, the second starting at -0.0 (the same point
// as the first corner), and a third whose corners are two equal points.
const std::vector<Facet> kSquare = {{{0, 0, 1}, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}},
                                    {{0, 0, 1}, {{-0.0f, 0, 0}, {1, 1, 0}, {0, 1, 0}}},
                                    {{0, 0, 1}, {{0, 1, 0}, {0, 1, 0}, {1, 0, 0}}}};

const char* kSquareAscii = "solid square\n"               // 1
                           "  facet normal 0 0 1\n"       // 2
                           "    outer loop\n"             // 3
                           "      vertex 0 0 0\n"         // 4
                           "      vertex 1 0 0\n"         // 5
                           "      vertex 1 1 0\n"         // 6
                           "    endloop\n"                // 7
                           "  endfacet\n"                 // 8
                           "  FACET NORMAL nan nan nan\n" // 9: normals may be NaN
                           "    OUTER LOOP\n"             // 10
                           "      VERTEX -0 0 0\n"        // 11
                           "      VERTEX 1 1 0\n"         // 12
                           "      VERTEX 0 1 0\n"         // 13
                           "    ENDLOOP\n"                // 14
                           "  ENDFACET\n"                 // 15
                           "endsolid square\n"            // 16
                           "solid second\n"               // 17
                           "facet normal 0 0 1 outer loop vertex 0 1 0 vertex 0 1 0 vertex 1 0 0 endloop "
                           "endfacet\n"
                           "endsolid\n";

TEST(StlReader, BinaryAndAsciiGiveTheSameMergedDocument) {
  // Corners merge by value, -0.0 with 0.0 (as OpenMesh merged them); the
  // third facet has two equal corners: dropped and counted.
  const Document want = expected({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {tri(0, 1, 2), tri(0, 2, 3)});
  for (const std::string& bytes : {binary_stl(kSquare), std::string(kSquareAscii)}) {
    Result r = stl(bytes);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_DOC(r.doc, want);
    EXPECT_TRUE(same_bits(r.doc.objects[0].positions[0].x, 0.0f)); // the first seen value
    EXPECT_EQ(r.stats.faces, 3u);
    EXPECT_EQ(r.stats.degenerate_triangles, 1u);
    expect_sound(r.doc);
  }
}

TEST(StlReader, ABinaryHeaderStartingWithSolidIsStillBinary) {
  // The size rule decides first: 84 + 50 x 3 bytes with a count of 3.
  Result r = stl(binary_stl(kSquare, "solid exported by a CAD program"));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.doc.triangle_count(), 2u);
  // Cut by one byte, it is no binary STL, so it is read as ASCII: its first
  // line (the solid's name) runs to the end, as no float byte here is a line
  // end, and the message says why it was read as ASCII.
  std::string cut = binary_stl(kSquare, "solid exported by a CAD program");
  cut.pop_back();
  EXPECT_EQ(
      stl(cut).status.message,
      "t.stl:1:234: expected 'facet' or 'endsolid', found end of file (read as ASCII STL: it starts with "
      "'solid', and its 233 bytes are not the 84 + 50 x 3 = 234 of a binary STL with the count at byte "
      "80)");
}

TEST(StlReaderErrors, ABinaryCountMustMatchTheSize) {
  g_largest_allocation = 0;
  EXPECT_EQ(
      stl(binary_stl(kSquare, "binary", 1000000000u)).status.message,
      "t.stl: byte 80: expected a triangle count that matches the file size (234 bytes hold 3 triangles of "
      "50 bytes after the 84-byte header), found 1000000000 (not an ASCII STL either: no 'solid')");
  EXPECT_LT(g_largest_allocation, size_t(64 * 1024));
  std::string extra = binary_stl(kSquare) + "xyz";
  EXPECT_EQ(
      stl(extra).status.message,
      "t.stl: byte 80: expected a triangle count that matches the file size (237 bytes hold 3 triangles of "
      "50 bytes after the 84-byte header and 3 bytes more), found 3 (not an ASCII STL either: no 'solid')");
  EXPECT_EQ(stl("tiny").status.message, "t.stl: expected an STL file (a binary one has at least 84 bytes, an "
                                        "ASCII one starts with 'solid'), found 4 bytes");
  EXPECT_EQ(stl(binary_stl({})).status.message, "t.stl: no faces: 0 facets");
}

TEST(StlReaderErrors, NanAndTruncationNameTheFacet) {
  std::vector<Facet> nan = kSquare;
  nan[1].corners[2].y = std::nanf("");
  EXPECT_EQ(stl(binary_stl(nan)).status.message,
            "t.stl: byte " + std::to_string(84 + 50 + 12 + 24 + 4) +
                ": expected a finite number for the y coordinate of vertex 2 of facet 1, found nan");
  std::string ascii = kSquareAscii;
  ascii.replace(ascii.find("VERTEX 1 1 0"), 12, "VERTEX 1 nan 0");
  EXPECT_EQ(stl(ascii).status.message,
            "t.stl:12:16: expected a finite number for the y coordinate of vertex 1 of facet 1, found 'nan'");
  const std::string text = kSquareAscii;
  EXPECT_EQ(stl(text.substr(0, text.find("    endloop"))).status.message,
            "t.stl:7:1: expected 'endloop' after the 3 vertices of facet 0, found end of file");
  EXPECT_EQ(stl(text.substr(0, text.find("endsolid square"))).status.message,
            "t.stl:16:1: expected 'facet' or 'endsolid', found end of file");
  EXPECT_EQ(
      stl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n").status.message,
      "t.stl:6:1: expected 'vertex' for corner 2 of facet 0, found 'endloop'");
  EXPECT_EQ(stl("solid x\nendsolid x\n").status.message, "t.stl: no faces: 0 facets");
}

// ---- never throw, never crash ------------------------------------------------------------------

TEST(ObjStlReaders, EveryPrefixAndByteChangeFailsCleanly) {
  const std::string scene = std::string(kScene) + "vt 0 0\nvt 1 0\nvn 0 0 1\nf 1/1/1 2/2/1 3/1/1 4/2/1\n"
                                                  "f 1 2 \\\n 3 4 5\nl 1 2\n";
  const std::vector<std::string> objs = {
      scene, polygon_obj({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}})};
  const std::vector<std::string> stls = {kSquareAscii, binary_stl(kSquare, "solid x")};
  size_t inputs = 0;
  auto check = [&](const std::string& bytes, bool is_obj, bool lenient) {
    ++inputs;
    Document doc;
    MeshReadStats stats;
    MeshReadOptions options;
    options.lenient = lenient;
    const Libraries libraries = {{"m.mtl", kLibrary}};
    Status s;
    if (is_obj) {
      MaterialLibraryLoader load = [&](const std::string& lib, std::string* shown, std::string* error) {
        *shown = lib;
        auto it = libraries.find(lib);
        if (it == libraries.end()) {
          *error = "no such file";
          return std::optional<std::string>();
        }
        return std::optional<std::string>(it->second);
      };
      s = read_obj(bytes, "f.x", "mesh", &doc, &stats, options, load);
    } else {
      s = read_stl(bytes, "f.x", "mesh", &doc, &stats, options);
    }
    if (s.ok()) {
      EXPECT_EQ(check_document(doc), "");
    } else {
      EXPECT_EQ(s.code, Status::Code::InvalidInput) << s.message;
      EXPECT_EQ(s.message.rfind("f.x", 0), 0u) << s.message;
      EXPECT_EQ(s.message.find('\n'), std::string::npos) << s.message;
    }
  };
  const char kBytes[] = {'\0', '\xff', '9', '-', ' ', '\n', '\\', '/', '#'};
  for (bool is_obj : {true, false})
    for (const std::string& f : is_obj ? objs : stls)
      for (size_t i = 0; i <= f.size(); ++i) {
        check(f.substr(0, i), is_obj, i % 2 == 0);
        if (i < f.size())
          for (char b : kBytes) {
            std::string changed = f;
            changed[i] = b;
            check(changed, is_obj, i % 2 == 1);
          }
      }
  EXPECT_GT(inputs, 5000u);
}

// ---- against OpenMesh: what the files gave before ----------------------------------------------

/// What read_mesh_file gave through OpenMesh's readers before (the code
/// these readers replace): the document of document_from_openmesh.
std::optional<Document> through_openmesh(const std::string& path, Format format) {
  Mesh mesh;
  mesh.request_vertex_texcoords2D();
  OpenMesh::IO::Options options = OpenMesh::IO::Options::FaceTexCoord | OpenMesh::IO::Options::VertexTexCoord;
  if (!OpenMesh::IO::read_mesh(mesh, path, options)) return std::nullopt;
  const bool corner_uv = format == Format::Obj && options.face_has_texcoord();
  mesh.release_vertex_texcoords2D();
  if (!corner_uv) mesh.release_halfedge_texcoords2D();
  Document doc = document_from_openmesh(mesh, "mesh");
  doc.smoothing_groups_enabled = false;
  return doc;
}

/// A manifold grid of `n` x `n` quads with a UV per vertex, as OBJ (v, vt,
/// f only): triangles (`quads` false) or quads, which OpenMesh reads
/// without UVs only (its polygons lose their corner UVs).
std::string grid_obj(int n, bool quads, bool uv) {
  std::string s;
  char buf[128];
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) {
      std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", x * 0.37, y * 0.41, std::sin(x * 0.3) * 0.2);
      s += buf;
      if (uv) {
        std::snprintf(buf, sizeof buf, "vt %.9g %.9g\n", double(x) / n, double(y % 3) / 2);
        s += buf;
      }
    }
  auto corner = [&](int x, int y) {
    const std::string i = std::to_string(y * (n + 1) + x + 1);
    return uv ? i + "/" + i : i;
  };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::string a = corner(x, y), b = corner(x + 1, y), c = corner(x + 1, y + 1),
                        d = corner(x, y + 1);
      s += quads ? "f " + a + " " + b + " " + c + " " + d + "\n"
                 : "f " + a + " " + b + " " + c + "\nf " + a + " " + c + " " + d + "\n";
    }
  return s;
}

TEST(OpenMeshCompatibility, PlainObjAndStlFilesGiveWhatOpenMeshGave) {
  silence_openmesh(); // its STL writer talks
  TempDir dir;
  dir.write("tris_uv.obj", grid_obj(12, false, true));
  dir.write("tris.obj", grid_obj(12, false, false));
  dir.write("quads.obj", grid_obj(12, true, false));
  // STL as OpenMesh's writer writes it, both encodings.
  Result grid = obj(grid_obj(12, true, false));
  ASSERT_TRUE(grid.status.ok()) << grid.status.message;
  MeshWriteOptions binary;
  binary.binary = true;
  ASSERT_TRUE(write_mesh_file(grid.doc, (dir.path / "grid_b.stl").string(), Format::Stl, binary).ok());
  ASSERT_TRUE(write_mesh_file(grid.doc, (dir.path / "grid_a.stl").string(), Format::Stl, {}).ok());
  for (const char* name : {"tris_uv.obj", "tris.obj", "quads.obj", "grid_b.stl", "grid_a.stl"}) {
    SCOPED_TRACE(name);
    const std::string path = (dir.path / name).string();
    const Format format = *format_from_path(path);
    std::optional<Document> before = through_openmesh(path, format);
    ASSERT_TRUE(before);
    Document now;
    ASSERT_TRUE(read_mesh_file(path, format, "mesh", &now).ok());
    EXPECT_DOC(now, *before);
  }
}

std::optional<std::string> raw_file(const std::string& relative) {
  auto dir = aam::testing::shared_dir();
  if (!dir) return std::nullopt;
  const std::string path = *dir + "/data/raw/" + relative;
  if (!fs::is_regular_file(path)) return std::nullopt;
  return path;
}

TEST(OpenMeshCompatibility, CorpusObjsGiveWhatOpenMeshGave) {
  // Ordinary scans and models, every `v` used: the same document (normals
  // aside: OpenMesh's path did not read them).
  size_t found = 0;
  for (const char* file : {"common-3d-test-models/data/spot.obj", "common-3d-test-models/data/fandisk.obj",
                           "common-3d-test-models/data/ogre.obj", "lightmapper/example/gazebo.obj"}) {
    SCOPED_TRACE(file);
    auto path = raw_file(file);
    if (!path) continue;
    ++found;
    std::optional<Document> before = through_openmesh(*path, Format::Obj);
    ASSERT_TRUE(before);
    Document now;
    MeshReadStats stats;
    ASSERT_TRUE(read_mesh_file(*path, Format::Obj, "mesh", &now, {}, &stats).ok());
    EXPECT_EQ(stats.unused_vertices, 0u);
    EXPECT_DOC(without_normals(now), *before);
  }
  if (found == 0)
    GTEST_SKIP() << "the OBJ files of the shared corpus (data/raw under ../shared next to the checkout, or "
                    "$AAM_SHARED_DIR) are absent";
}

TEST(ObjCorpus, BeastHas64618TrianglesWithUvs) {
  auto path = raw_file("common-3d-test-models/data/beast.obj");
  if (!path)
    GTEST_SKIP()
        << "the shared corpus file data/raw/common-3d-test-models/data/beast.obj is absent (../shared "
           "next to the checkout, or $AAM_SHARED_DIR)";
  Document doc;
  MeshReadStats stats;
  Status s = read_mesh_file(*path, Format::Obj, "beast", &doc, {}, &stats);
  ASSERT_TRUE(s.ok()) << s.message; // OpenMesh's path refused it (its quads lost their UVs)
  // MeshLab's count: 32364 faces (quads and triangles) give 64618 triangles.
  EXPECT_EQ(stats.faces, 32364u);
  EXPECT_EQ(doc.triangle_count(), 64618u);
  EXPECT_EQ(doc.vertex_count(), 32311u);
  EXPECT_EQ(stats.degenerate_triangles, 0u);
  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.groups[0].tex_stream_count(), 1);
  EXPECT_GT(o.tex_coords.size(), 30000u);
  expect_sound(doc);
}

} // namespace
} // namespace aam::interop
