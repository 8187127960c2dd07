// The OpenMesh bridge (openmesh_bridge.cpp): to_openmesh / from_openmesh
// round trips exactly, on hand-built documents (non-manifold ones included)
// and on every real exporter file; the properties hold what the header
// says; BridgeStats counts the duplicates worked out by hand; from_openmesh
// follows edits (deleted elements, new and moved vertices, changed UVs).
#include <aam/aamio.h>
#include <aam/openmesh.h>

#include "test_paths.h"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <string>
#include <vector>

namespace {

using aam::BridgeStats;
using aam::Document;
using aam::Flag;
using aam::Group;
using aam::GroupInfo;
using aam::Material;
using aam::Mesh;
using aam::MeshProperties;
using aam::Object;
using aam::Triangle;
using aam::Vec2;
using aam::Vec3;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::Vec2f;
using OpenMesh::Vec3f;
using OpenMesh::VertexHandle;

// ---- test documents -------------------------------------------------------

Material standard(int32_t id, bool primary, bool secondary) {
  Material m;
  m.id = id;
  m.name = "Material " + std::to_string(id);
  m.class_name = "Standard";
  m.primary.flag = primary ? Flag::Yes : Flag::No;
  if (primary) m.primary.texture.file = "base.png";
  m.secondary.flag = secondary ? Flag::Yes : Flag::No;
  if (secondary) {
    m.secondary.texture.file = "light.png";
    m.secondary.texture.channel = 5;
  }
  return m;
}

Material multi(int32_t id, std::vector<Material> subs) {
  Material m;
  m.id = id;
  m.name = "Multi " + std::to_string(id);
  m.class_name = "Multi";
  m.sub_materials = std::move(subs);
  return m;
}

Document with_materials(std::vector<Material> materials) {
  Document d;
  d.materials = std::move(materials);
  return d;
}

constexpr Vec3 kCubeCorners[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                  {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
// Two outward-facing triangles per side: bottom, top, front, back, left, right.
constexpr std::array<uint32_t, 3> kCubeTriangles[12] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                                                        {0, 1, 5}, {0, 5, 4}, {3, 6, 2}, {3, 7, 6},
                                                        {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};

/// A closed unit cube; triangle f has smoothing mask 1 << (f / 2) (one bit
/// per side). With a UV stream: TV entry j is (j / 8, 0.5), and the corner
/// at vertex v uses entry 7 - v, so TI differs from I.
Object cube(int32_t material_id, int group_id, bool with_uv) {
  Object o;
  o.name = "Cube";
  o.material_id = material_id;
  o.positions.assign(std::begin(kCubeCorners), std::end(kCubeCorners));
  Group g;
  g.id = group_id;
  for (uint32_t f = 0; f < 12; ++f) {
    g.triangles.push_back(Triangle{kCubeTriangles[f], 1u << (f / 2)});
    if (with_uv) {
      const auto& t = kCubeTriangles[f];
      g.tex[0].push_back({7 - t[0], 7 - t[1], 7 - t[2]});
    }
  }
  if (with_uv)
    for (int j = 0; j < 8; ++j)
      o.tex_coords.push_back(Vec2{0.125f * static_cast<float>(j), 0.5f});
  o.groups.push_back(g);
  return o;
}

/// Three triangles on the edge 0-1 (a fan of three "pages"): A = (0,1,2),
/// B = (1,0,3) shares the edge the other way round, C = (0,1,4) repeats A's
/// direction of it, a complex edge. One UV stream, TI = I, TV entry i =
/// (i / 4, 1 - i / 4); no material.
Object fan() {
  Object o;
  o.name = "Fan";
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1, 0}, {0.5f, 0, 1}};
  for (int i = 0; i < 5; ++i)
    o.tex_coords.push_back(Vec2{0.25f * static_cast<float>(i), 1 - 0.25f * static_cast<float>(i)});
  Group g;
  for (std::array<uint32_t, 3> t : {std::array<uint32_t, 3>{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}) {
    g.triangles.push_back(Triangle{t, 1});
    g.tex[0].push_back(t);
  }
  o.groups.push_back(g);
  return o;
}

Object triangles_object(std::vector<Vec3> positions, std::vector<std::array<uint32_t, 3>> triangles) {
  Object o;
  o.name = "Soup";
  o.positions = std::move(positions);
  Group g;
  for (const auto& t : triangles)
    g.triangles.push_back(Triangle{t, 0});
  o.groups.push_back(g);
  return o;
}

// ---- helpers -----------------------------------------------------------------

/// A document holding only `object`, with `context`'s materials and frames,
/// so that aam::first_difference compares one object.
Document alone(const Document& context, const Object& object) {
  Document d;
  d.materials = context.materials;
  d.animation_mode = context.animation_mode;
  d.frame_count = context.frame_count;
  d.frame_labels = context.frame_labels;
  d.objects = {object};
  return d;
}

std::string object_difference(const Document& context, const Object& a, const Object& b) {
  return aam::first_difference(alone(context, a), alone(context, b));
}

Object without_geometry(Object o) {
  o.positions.clear();
  o.frame_positions.clear();
  o.tex_coords.clear();
  o.groups.clear();
  return o;
}

/// to_openmesh then from_openmesh into a copy stripped of its geometry; the
/// copy must equal the original. Returns the conversion's stats.
BridgeStats expect_exact_round_trip(const Document& doc, const Object& o) {
  BridgeStats stats;
  const Mesh mesh = aam::to_openmesh(doc, o, &stats);
  EXPECT_EQ(mesh.n_faces(), o.triangle_count()) << "a triangle was lost";
  EXPECT_EQ(stats.faces, o.triangle_count());
  EXPECT_EQ(mesh.n_vertices(), o.positions.size() + stats.duplicated_vertices);
  Object back = without_geometry(o);
  aam::from_openmesh(mesh, doc, back);
  EXPECT_EQ(object_difference(doc, o, back), "");
  return stats;
}

/// The halfedge of face `face` pointing to its k-th corner (the face's
/// halfedge points to corner 0, the bridge's rule).
HalfedgeHandle corner(const Mesh& m, int face, int k) {
  HalfedgeHandle h = m.halfedge_handle(FaceHandle(face));
  for (int i = 0; i < k; ++i)
    h = m.next_halfedge_handle(h);
  return h;
}

/// The vertex indices of a group's triangles (Triangle has no operator==).
std::vector<std::array<uint32_t, 3>> indices(const Group& g) {
  std::vector<std::array<uint32_t, 3>> v;
  for (const Triangle& t : g.triangles)
    v.push_back(t.v);
  return v;
}

int corner_vertex(const Mesh& m, int face, int k) {
  return m.to_vertex_handle(corner(m, face, k)).idx();
}

void expect_uv(const Vec2f& uv, float u, float v, const std::string& where) {
  EXPECT_EQ(uv[0], u) << where;
  EXPECT_EQ(uv[1], v) << where;
}

// ---- properties -------------------------------------------------------------

TEST(MeshProperties, FindOnAPlainMeshGivesInvalidHandles) {
  Mesh mesh;
  const MeshProperties p = MeshProperties::find(mesh);
  EXPECT_FALSE(p.uv1.is_valid());
  EXPECT_FALSE(p.tv_index[0].is_valid());
  EXPECT_FALSE(p.tv_index[1].is_valid());
  EXPECT_FALSE(p.smoothing.is_valid());
  EXPECT_FALSE(p.group.is_valid());
  EXPECT_FALSE(p.object.is_valid());
  EXPECT_FALSE(p.source_vertex.is_valid());
  EXPECT_TRUE(p.frames.empty());
  EXPECT_FALSE(p.groups.is_valid());
  EXPECT_FALSE(p.tex_coords.is_valid());
}

TEST(MeshProperties, AttachAddsEachPropertyOnceWithItsName) {
  Mesh mesh;
  const MeshProperties a = MeshProperties::attach(mesh, 3);
  const size_t vprops = mesh.n_vprops(), hprops = mesh.n_hprops(), fprops = mesh.n_fprops(),
               mprops = mesh.n_mprops();
  const MeshProperties b = MeshProperties::attach(mesh, 3);
  EXPECT_EQ(mesh.n_vprops(), vprops);
  EXPECT_EQ(mesh.n_hprops(), hprops);
  EXPECT_EQ(mesh.n_fprops(), fprops);
  EXPECT_EQ(mesh.n_mprops(), mprops);
  EXPECT_EQ(a.source_vertex, b.source_vertex);
  ASSERT_EQ(a.frames.size(), 2u) << "frames 1 and 2 of a 3-frame animation";
  EXPECT_EQ(a.frames[1], b.frames[1]);

  OpenMesh::VPropHandleT<Vec3f> frame2;
  EXPECT_TRUE(mesh.get_property_handle(frame2, "aam:frame2"));
  EXPECT_EQ(frame2, a.frames[1]);
  OpenMesh::VPropHandleT<Vec3f> frame3;
  EXPECT_FALSE(mesh.get_property_handle(frame3, "aam:frame3"));
  OpenMesh::HPropHandleT<int32_t> tv1;
  EXPECT_TRUE(mesh.get_property_handle(tv1, "aam:tv1"));
  OpenMesh::MPropHandleT<std::vector<GroupInfo>> groups;
  EXPECT_TRUE(mesh.get_property_handle(groups, "aam:groups"));

  const MeshProperties found = MeshProperties::find(mesh);
  EXPECT_EQ(found.frames.size(), 2u);
  EXPECT_EQ(found.tex_coords, a.tex_coords);
}

// ---- to_openmesh: what the mesh holds ---------------------------------------

TEST(ToOpenMesh, CubeKeepsVerticesFacesAndCornersInOrder) {
  const Document doc = with_materials({standard(0, true, false)});
  const Object o = cube(0, 0, true);
  BridgeStats stats;
  const Mesh mesh = aam::to_openmesh(doc, o, &stats);
  EXPECT_EQ(stats.faces, 12u);
  EXPECT_EQ(stats.refused_faces, 0u) << "a closed, consistently oriented cube is a manifold";
  EXPECT_EQ(stats.duplicated_vertices, 0u);
  ASSERT_EQ(mesh.n_vertices(), 8u);
  ASSERT_EQ(mesh.n_faces(), 12u);

  const MeshProperties p = MeshProperties::find(mesh);
  ASSERT_TRUE(p.source_vertex.is_valid());
  for (int v = 0; v < 8; ++v) {
    EXPECT_EQ(mesh.property(p.source_vertex, VertexHandle(v)), v);
    const Vec3f pt = mesh.point(VertexHandle(v));
    EXPECT_EQ(pt[0], kCubeCorners[v].x);
    EXPECT_EQ(pt[1], kCubeCorners[v].y);
    EXPECT_EQ(pt[2], kCubeCorners[v].z);
  }
  for (int f = 0; f < 12; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = static_cast<int>(kCubeTriangles[f][k]);
      const std::string where = "face " + std::to_string(f) + " corner " + std::to_string(k);
      EXPECT_EQ(corner_vertex(mesh, f, k), v) << where;
      // the corner at vertex v uses TV entry 7 - v = ((7 - v) / 8, 0.5)
      expect_uv(mesh.texcoord2D(corner(mesh, f, k)), 0.125f * static_cast<float>(7 - v), 0.5f, where);
      EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, f, k)), 7 - v) << where;
      EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, f, k)), -1) << where << ": no layer 1";
    }
    EXPECT_EQ(mesh.property(p.smoothing, FaceHandle(f)), 1u << (f / 2));
    EXPECT_EQ(mesh.property(p.group, FaceHandle(f)), 0);
  }
  // Spot checks written out: face 4 is (0,1,5); its corner 2 is vertex 5,
  // whose TV entry is 2 = (0.25, 0.5). Face 11 (1,6,5) has mask 1 << 5.
  EXPECT_EQ(corner_vertex(mesh, 4, 2), 5);
  expect_uv(mesh.texcoord2D(corner(mesh, 4, 2)), 0.25f, 0.5f, "face 4 corner 2");
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 4, 2)), 2);
  EXPECT_EQ(mesh.property(p.smoothing, FaceHandle(11)), 32u);

  const std::vector<GroupInfo>& groups = mesh.property(p.groups);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].id, 0);
  EXPECT_TRUE(groups[0].has_uv[0]);
  EXPECT_FALSE(groups[0].has_uv[1]);
  const std::vector<Vec2f>& tex = mesh.property(p.tex_coords);
  ASSERT_EQ(tex.size(), 8u);
  expect_uv(tex[3], 0.375f, 0.5f, "aam:tex_coords[3]");
  EXPECT_TRUE(p.frames.empty()) << "a one-frame document has no frame property";

  expect_exact_round_trip(doc, o);
}

TEST(ToOpenMesh, IsolatedVerticesStayInPlace) {
  // Vertices 0 and 3 are used by no triangle; they still are mesh vertices 0
  // and 3, and come back.
  const Document doc;
  const Object o = triangles_object({{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {8, 8, 8}, {0, 1, 0}}, {{1, 2, 4}});
  const Mesh mesh = aam::to_openmesh(doc, o);
  ASSERT_EQ(mesh.n_vertices(), 5u);
  EXPECT_EQ(mesh.point(VertexHandle(3))[0], 8.0f);
  EXPECT_TRUE(mesh.is_isolated(VertexHandle(0)));
  expect_exact_round_trip(doc, o);
}

// ---- non-manifold input: nothing is lost, duplicates are counted ----------

TEST(ToOpenMesh, FanOfThreeTrianglesOnOneEdgeDuplicatesTheThird) {
  const Document doc;
  const Object o = fan();
  BridgeStats stats;
  const Mesh mesh = aam::to_openmesh(doc, o, &stats);
  // A goes in; B uses the edge in the other direction, so OpenMesh takes it;
  // C wants the halfedge 0->1 that A already has: refused, three copies.
  EXPECT_EQ(stats.faces, 3u);
  EXPECT_EQ(stats.refused_faces, 1u);
  EXPECT_EQ(stats.duplicated_vertices, 3u);
  ASSERT_EQ(mesh.n_vertices(), 8u);
  ASSERT_EQ(mesh.n_faces(), 3u);

  const MeshProperties p = MeshProperties::find(mesh);
  EXPECT_EQ(corner_vertex(mesh, 1, 0), 1);
  EXPECT_EQ(corner_vertex(mesh, 1, 1), 0);
  EXPECT_EQ(corner_vertex(mesh, 1, 2), 3);
  const int copy_of[3] = {0, 1, 4};
  for (int k = 0; k < 3; ++k) {
    const int v = corner_vertex(mesh, 2, k);
    EXPECT_EQ(v, 5 + k) << "C is made of the copies 5, 6, 7";
    EXPECT_EQ(mesh.property(p.source_vertex, VertexHandle(v)), copy_of[k]);
    EXPECT_EQ(mesh.point(VertexHandle(v)), mesh.point(VertexHandle(copy_of[k])));
  }
  // C's last corner is vertex 4's copy; TI = I, so TV entry 4 = (1, 0).
  expect_uv(mesh.texcoord2D(corner(mesh, 2, 2)), 1.0f, 0.0f, "C corner 2");
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 2, 2)), 4);

  // Boundary halfedges are no corner: UV (0,0), no TV entry.
  size_t boundary = 0;
  for (auto h : mesh.halfedges())
    if (h.is_boundary()) {
      ++boundary;
      expect_uv(mesh.texcoord2D(h), 0, 0, "boundary halfedge " + std::to_string(h.idx()));
      EXPECT_EQ(mesh.property(p.tv_index[0], h), -1);
      EXPECT_EQ(mesh.property(p.tv_index[1], h), -1);
    }
  EXPECT_EQ(boundary, 7u) << "A and B share one edge: 4 outer edges; C has 3";

  const BridgeStats again = expect_exact_round_trip(doc, o);
  EXPECT_EQ(again.refused_faces, 1u);
}

TEST(ToOpenMesh, RepeatedFaceIsDuplicatedAndTheReversedOneAccepted) {
  // T1 repeats T0: its halfedges already have a face, refused. T2 is T0
  // reversed: it uses the three boundary halfedges around T0, accepted
  // (a two-sided triangle).
  const Document doc;
  const Object o = triangles_object({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 1, 2}, {2, 1, 0}});
  BridgeStats stats;
  const Mesh mesh = aam::to_openmesh(doc, o, &stats);
  EXPECT_EQ(stats.refused_faces, 1u);
  EXPECT_EQ(stats.duplicated_vertices, 3u);
  ASSERT_EQ(mesh.n_vertices(), 6u);
  EXPECT_EQ(corner_vertex(mesh, 1, 0), 3);
  EXPECT_EQ(corner_vertex(mesh, 2, 0), 2) << "the reversed face uses the original vertices";
  EXPECT_EQ(corner_vertex(mesh, 2, 1), 1);
  expect_exact_round_trip(doc, o);
}

TEST(ToOpenMesh, TriangleWithARepeatedIndexIsKept) {
  const Document doc;
  const Object o = triangles_object({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 0, 1}, {2, 2, 2}});
  BridgeStats stats;
  const Mesh mesh = aam::to_openmesh(doc, o, &stats);
  EXPECT_EQ(stats.faces, 3u);
  EXPECT_EQ(stats.refused_faces, 2u) << "OpenMesh takes no face with a repeated vertex";
  EXPECT_EQ(stats.duplicated_vertices, 6u);
  ASSERT_EQ(mesh.n_vertices(), 9u);
  const MeshProperties p = MeshProperties::find(mesh);
  const int sources[6] = {0, 0, 1, 2, 2, 2};
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(mesh.property(p.source_vertex, VertexHandle(3 + i)), sources[i]) << "copy " << i;
  expect_exact_round_trip(doc, o);
}

TEST(ToOpenMesh, AgreesWithOpenMeshOnRandomTriangleSoups) {
  // The bridge predicts OpenMesh's refusals instead of provoking them (which
  // would print). Here OpenMesh itself decides on a second mesh, built the
  // same way, and the counts must agree triangle soup by triangle soup.
  const Document doc;
  std::mt19937 random(20261213);
  std::uniform_int_distribution<uint32_t> pick(0, 6);
  size_t total_refused = 0;
  for (int soup = 0; soup < 200; ++soup) {
    std::vector<Vec3> positions;
    for (int i = 0; i < 7; ++i)
      positions.push_back(
          Vec3{static_cast<float>(i), static_cast<float>(i * i % 5), static_cast<float>(soup)});
    std::vector<std::array<uint32_t, 3>> tris;
    for (int t = 0; t < 14; ++t)
      tris.push_back({pick(random), pick(random), pick(random)});
    const Object o = triangles_object(positions, tris);

    Mesh reference;
    std::vector<VertexHandle> vh;
    for (const Vec3& v : positions)
      vh.push_back(reference.add_vertex(Vec3f(v.x, v.y, v.z)));
    size_t refused = 0;
    const bool was_enabled = ::omerr().is_enabled();
    ::omerr().disable();
    for (const auto& t : tris) {
      FaceHandle f;
      if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) f = reference.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
      if (!f.is_valid()) {
        ++refused;
        reference.add_face(reference.add_vertex(Vec3f(0, 0, 0)), reference.add_vertex(Vec3f(1, 0, 0)),
                           reference.add_vertex(Vec3f(0, 1, 0)));
      }
    }
    if (was_enabled) ::omerr().enable();

    ::testing::internal::CaptureStderr();
    const BridgeStats stats = expect_exact_round_trip(doc, o);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "OpenMesh logged a refused face";
    EXPECT_EQ(stats.refused_faces, refused) << "soup " << soup;
    EXPECT_EQ(stats.duplicated_vertices, 3 * refused);
    total_refused += refused;
  }
  EXPECT_GT(total_refused, 200u) << "the soups should exercise refusals";
}

// ---- UV layers ----------------------------------------------------------------

/// A quad (0,1,2),(0,2,3) with both layers: layer 0 has a seam at vertex 2
/// (T0 uses TV 2, T1 TV 4), layer 1 one at vertex 0 (T0 uses TV 5, T1 TV 9);
/// T1's corner at vertex 3 uses TV 0 in layer 1, shared with layer 0; TV 10
/// is used by nobody.
Object two_layer_quad(int32_t material_id) {
  Object o;
  o.name = "Quad";
  o.material_id = material_id;
  o.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  o.tex_coords = {{0, 0},       {1, 0},    {1, 1},         {0, 1},           {0.75f, 0.75f},  {0.5f, 0},
                  {0.5f, 0.5f}, {0, 0.5f}, {0.25f, 0.25f}, {0.125f, 0.125f}, {0.875f, 0.875f}};
  Group g;
  g.id = material_id;
  g.triangles = {Triangle{{0, 1, 2}, 1}, Triangle{{0, 2, 3}, 1}};
  g.tex[0] = {{0, 1, 2}, {0, 4, 3}};
  g.tex[1] = {{5, 6, 7}, {9, 7, 0}};
  o.groups.push_back(g);
  return o;
}

TEST(ToOpenMesh, TwoUvLayersWithDifferentSeams) {
  const Document doc = with_materials({standard(0, true, true)});
  const Object o = two_layer_quad(0);
  const Mesh mesh = aam::to_openmesh(doc, o);
  const MeshProperties p = MeshProperties::find(mesh);
  ASSERT_EQ(mesh.n_vertices(), 4u) << "seams split corners, not vertices";
  // T0 at vertex 2: layer 0 TV 2 (1,1); T1 at vertex 2: TV 4 (0.75,0.75).
  expect_uv(mesh.texcoord2D(corner(mesh, 0, 2)), 1, 1, "T0 v2 layer 0");
  expect_uv(mesh.texcoord2D(corner(mesh, 1, 1)), 0.75f, 0.75f, "T1 v2 layer 0");
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 1, 1)), 4);
  // Layer 1 at vertex 0: T0 TV 5 (0.5,0), T1 TV 9 (0.125,0.125).
  expect_uv(mesh.property(p.uv1, corner(mesh, 0, 0)), 0.5f, 0, "T0 v0 layer 1");
  expect_uv(mesh.property(p.uv1, corner(mesh, 1, 0)), 0.125f, 0.125f, "T1 v0 layer 1");
  EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, 1, 0)), 9);
  // Vertex 2 has no seam in layer 1: TV 7 on both sides.
  EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, 0, 2)), 7);
  EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, 1, 1)), 7);
  // T1 at vertex 3: layer 0 TV 3, layer 1 TV 0.
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 1, 2)), 3);
  EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, 1, 2)), 0);
  const std::vector<GroupInfo>& groups = mesh.property(p.groups);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_TRUE(groups[0].has_uv[0]);
  EXPECT_TRUE(groups[0].has_uv[1]);
  EXPECT_EQ(mesh.property(p.tex_coords).size(), 11u) << "the TV_List as read, unused entry 10 too";
  expect_exact_round_trip(doc, o);
}

TEST(ToOpenMesh, EqualTvValuesKeepTheirOwnIndices) {
  // Exporters repeat UV values in TV_List; a corner keeps the entry it named,
  // not the first one with its value.
  const Document doc;
  Object o = triangles_object({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 1}});
  o.tex_coords = {{0, 0}, {1, 0}, {0, 1}, {0, 0}, {1, 0}};
  o.groups[0].tex[0] = {{3, 4, 2}, {0, 2, 1}};
  const Mesh mesh = aam::to_openmesh(doc, o);
  const MeshProperties p = MeshProperties::find(mesh);
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 0, 0)), 3);
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 1, 0)), 0);
  expect_exact_round_trip(doc, o);
}

TEST(ToOpenMesh, LightingMapOnlyStreamIsLayerOne) {
  // Tx: N, TS: Y: the one TI: stream addresses the lighting map (AAM.md).
  const Document doc = with_materials({standard(0, false, true)});
  const Object o = cube(0, 0, true);
  const Mesh mesh = aam::to_openmesh(doc, o);
  const MeshProperties p = MeshProperties::find(mesh);
  // face 4 = (0,1,5): corner 2 is vertex 5, TV entry 2 = (0.25, 0.5)
  expect_uv(mesh.property(p.uv1, corner(mesh, 4, 2)), 0.25f, 0.5f, "layer 1");
  EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, 4, 2)), 2);
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 4, 2)), -1) << "no layer 0";
  expect_uv(mesh.texcoord2D(corner(mesh, 4, 2)), 0, 0, "layer 0 left empty");
  const std::vector<GroupInfo>& groups = mesh.property(p.groups);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_FALSE(groups[0].has_uv[0]);
  EXPECT_TRUE(groups[0].has_uv[1]);

  // Back to one stream (tex[0]), not to a missing layer 0.
  expect_exact_round_trip(doc, o);
  Object back = without_geometry(o);
  aam::from_openmesh(mesh, doc, back);
  ASSERT_EQ(back.groups.size(), 1u);
  EXPECT_EQ(back.groups[0].tex_stream_count(), 1);

  // The same object with Tx: Y puts the stream in layer 0.
  const Document primary = with_materials({standard(0, true, false)});
  const Mesh mesh0 = aam::to_openmesh(primary, o);
  const MeshProperties p0 = MeshProperties::find(mesh0);
  EXPECT_EQ(mesh0.property(p0.tv_index[0], corner(mesh0, 4, 2)), 2);
  EXPECT_EQ(mesh0.property(p0.tv_index[1], corner(mesh0, 4, 2)), -1);
}

TEST(ToOpenMesh, MultiMaterialGroupsMapLayersPerSubMaterial) {
  // Sub 0: Tx only; sub 1: TS only; sub 2: both. Group 4 wraps to sub 1
  // (4 mod 3); group 5 is empty and must survive.
  const Document doc = with_materials(
      {multi(0, {standard(0, true, false), standard(1, false, true), standard(2, true, true)})});
  Object o;
  o.name = "Strip";
  o.material_id = 0;
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}, {1, 2, 0}};
  for (int i = 0; i < 6; ++i)
    o.tex_coords.push_back(Vec2{0.0625f * static_cast<float>(i), 0.5f});
  auto group = [](int32_t id, std::array<uint32_t, 3> t, int streams) {
    Group g;
    g.id = id;
    g.triangles = {Triangle{t, static_cast<uint32_t>(id)}};
    if (streams >= 1) g.tex[0] = {t};
    if (streams >= 2) g.tex[1] = {{t[2], t[0], t[1]}};
    return g;
  };
  o.groups = {group(0, {0, 1, 2}, 1), group(1, {1, 3, 2}, 1), group(2, {2, 3, 4}, 2), group(4, {3, 5, 4}, 1)};
  Group empty;
  empty.id = 5;
  o.groups.push_back(empty);

  const Mesh mesh = aam::to_openmesh(doc, o);
  const MeshProperties p = MeshProperties::find(mesh);
  const std::vector<GroupInfo>& groups = mesh.property(p.groups);
  ASSERT_EQ(groups.size(), 5u);
  const int32_t ids[5] = {0, 1, 2, 4, 5};
  const bool uv0[5] = {true, false, true, false, false};
  const bool uv1[5] = {false, true, true, true, false};
  for (int g = 0; g < 5; ++g) {
    EXPECT_EQ(groups[g].id, ids[g]) << g;
    EXPECT_EQ(groups[g].has_uv[0], uv0[g]) << g;
    EXPECT_EQ(groups[g].has_uv[1], uv1[g]) << g;
  }
  for (int f = 0; f < 4; ++f)
    EXPECT_EQ(mesh.property(p.group, FaceHandle(f)), f) << "the index into aam:groups, not the id";
  // group 4 (face 3 = (3,5,4)) is layer 1: corner 1 is vertex 5, TV 5
  EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, 3, 1)), 5);
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 3, 1)), -1);
  // group 2 (face 2 = (2,3,4)): layer 1 is the rotated stream (4,2,3)
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 2, 0)), 2);
  EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, 2, 0)), 4);
  expect_exact_round_trip(doc, o);
}

// ---- Full animation ------------------------------------------------------------

Document full_document(int frames) {
  Document d;
  d.header = aam::Header::MeshMultiframe;
  d.animation_mode = aam::AnimationMode::Full;
  d.frame_count = frames;
  d.frame_labels.clear();
  for (int k = 0; k < frames; ++k)
    d.frame_labels.push_back(k);
  return d;
}

/// Frame 1 lifts every vertex by 1 in z, frame 2 doubles it.
void add_frames(Object& o) {
  std::vector<Vec3> lifted, doubled;
  for (const Vec3& v : o.positions) {
    lifted.push_back(Vec3{v.x, v.y, v.z + 1});
    doubled.push_back(Vec3{2 * v.x, 2 * v.y, 2 * v.z});
  }
  o.frame_positions = {lifted, doubled};
}

TEST(ToOpenMesh, FullAnimationFramesBecomeVertexProperties) {
  const Document doc = full_document(3);
  Object o = cube(-1, 0, false);
  add_frames(o);
  const Mesh mesh = aam::to_openmesh(doc, o);
  const MeshProperties p = MeshProperties::find(mesh);
  ASSERT_EQ(p.frames.size(), 2u) << "aam:frame1 and aam:frame2";
  // vertex 6 = (1,1,1): frame 1 (1,1,2), frame 2 (2,2,2)
  EXPECT_EQ(mesh.property(p.frames[0], VertexHandle(6)), Vec3f(1, 1, 2));
  EXPECT_EQ(mesh.property(p.frames[1], VertexHandle(6)), Vec3f(2, 2, 2));
  expect_exact_round_trip(doc, o);

  // Duplicated vertices carry their original's frames.
  Object f = fan();
  add_frames(f);
  BridgeStats stats;
  const Mesh fan_mesh = aam::to_openmesh(doc, f, &stats);
  ASSERT_EQ(stats.duplicated_vertices, 3u);
  const MeshProperties q = MeshProperties::find(fan_mesh);
  // vertex 7 copies vertex 4 = (0.5,0,1): frame 1 (0.5,0,2), frame 2 (1,0,2)
  EXPECT_EQ(fan_mesh.property(q.frames[0], VertexHandle(7)), Vec3f(0.5f, 0, 2));
  EXPECT_EQ(fan_mesh.property(q.frames[1], VertexHandle(7)), Vec3f(1, 0, 2));
  expect_exact_round_trip(doc, f);
}

TEST(FromOpenMesh, FramesFollowTheDocumentsAnimationMode) {
  // A mesh without frame properties going into a Full document holds still
  // in every frame; a mesh with frames going into a one-frame document
  // leaves them out (the document could not hold them).
  const Document full = full_document(3);
  const Document still;
  const Object plain = cube(-1, 0, false);
  const Mesh no_frames = aam::to_openmesh(still, plain);
  Object into_full = without_geometry(plain);
  aam::from_openmesh(no_frames, full, into_full);
  ASSERT_EQ(into_full.frame_positions.size(), 2u);
  EXPECT_EQ(into_full.frame_positions[1].size(), 8u);
  EXPECT_EQ(into_full.frame_positions[1][6].x, 1.0f);
  EXPECT_EQ(into_full.frame_positions[1][6].z, 1.0f);

  Object animated = cube(-1, 0, false);
  add_frames(animated);
  const Mesh with_frames = aam::to_openmesh(full, animated);
  Object into_still = without_geometry(animated);
  aam::from_openmesh(with_frames, still, into_still);
  EXPECT_TRUE(into_still.frame_positions.empty());
  EXPECT_EQ(aam::check_document(alone(still, into_still)), "");
}

TEST(FromOpenMesh, VertexColorsFollowTheirVertices) {
  const Document doc;
  Object o = cube(-1, 0, false);
  o.colors = std::vector<aam::Color>{};
  for (int i = 0; i < 8; ++i)
    o.colors->push_back(aam::Color{0.125f * static_cast<float>(i), 0, 1});
  Mesh mesh = aam::to_openmesh(doc, o);
  mesh.delete_vertex(VertexHandle(6), false);
  const MeshProperties p = MeshProperties::find(mesh);
  mesh.property(p.source_vertex, mesh.add_vertex(Vec3f(4, 4, 4))) = -1;
  Object back = o;
  aam::from_openmesh(mesh, doc, back);
  ASSERT_EQ(back.positions.size(), 8u) << "7 kept + 1 new";
  ASSERT_TRUE(back.colors.has_value());
  ASSERT_EQ(back.colors->size(), 8u);
  EXPECT_EQ((*back.colors)[5].r, 0.625f) << "vertex 5 keeps its color";
  EXPECT_EQ((*back.colors)[6].r, 0.875f) << "old vertex 7, now 6, brings its color";
  EXPECT_EQ((*back.colors)[7].r, 0.0f) << "a new vertex without a link is black";
  EXPECT_EQ((*back.colors)[7].b, 0.0f);
}

TEST(FromOpenMesh, ClearsNormalsSinceTheGroupsAreRebuilt) {
  // The mesh carries no normals, so normals from before would index corners
  // that no longer exist; from_openmesh drops them (the normals filter
  // computes them again).
  const Document doc;
  Object o = cube(-1, 0, false);
  o.normals = {aam::Vec3{0, 0, 1}};
  for (Group& g : o.groups)
    g.normal_indices.assign(g.triangles.size(), {0, 0, 0});
  Mesh mesh = aam::to_openmesh(doc, o);
  Object back = o;
  aam::from_openmesh(mesh, doc, back);
  EXPECT_TRUE(back.normals.empty());
  for (const Group& g : back.groups)
    EXPECT_TRUE(g.normal_indices.empty());
  Document check;
  check.objects.push_back(back);
  EXPECT_EQ(aam::check_document(check), "");
}

// ---- real files -------------------------------------------------------------

TEST(RealFiles, EveryObjectRoundTripsExactly) {
  AAM_REQUIRE_REAL_FILES();
  size_t objects = 0;
  for (const std::string& path : aam::testing::real_files()) {
    SCOPED_TRACE(path);
    aam::ReadResult r = aam::read_file(path);
    ASSERT_TRUE(r.ok()) << r.error()->format();
    for (const Object& o : r.document->objects) {
      SCOPED_TRACE(o.name);
      ::testing::internal::CaptureStderr();
      expect_exact_round_trip(*r.document, o);
      EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
      ++objects;
    }
  }
  EXPECT_GT(objects, 0u);
}

// ---- from_openmesh after edits --------------------------------------------------

TEST(FromOpenMesh, SkipsDeletedElementsWithoutGarbageCollection) {
  const Document doc = with_materials({standard(0, true, false)});
  const Object o = cube(0, 0, true);
  Mesh mesh = aam::to_openmesh(doc, o);
  // Deleting vertex 6 deletes the six triangles around it (top, back and
  // right sides); the rest keep their order, vertex 7 becomes 6.
  mesh.delete_vertex(VertexHandle(6), false);
  Object back = without_geometry(o);
  aam::from_openmesh(mesh, doc, back);

  ASSERT_EQ(back.positions.size(), 7u);
  EXPECT_EQ(back.positions[6].x, 0.0f); // old vertex 7 = (0,1,1)
  EXPECT_EQ(back.positions[6].y, 1.0f);
  EXPECT_EQ(back.positions[6].z, 1.0f);
  ASSERT_EQ(back.groups.size(), 1u);
  const Group& g = back.groups[0];
  const std::array<uint32_t, 3> expected[6] = {{0, 2, 1}, {0, 3, 2}, {0, 1, 5},
                                               {0, 5, 4}, {0, 4, 6}, {0, 6, 3}};
  const uint32_t masks[6] = {1, 1, 4, 4, 16, 16}; // old faces 0, 1, 4, 5, 8, 9
  // TI = 7 - old vertex: (0,4,7) -> (7,3,0), (0,7,3) -> (7,0,4), ...
  const std::array<uint32_t, 3> tex[6] = {{7, 5, 6}, {7, 4, 5}, {7, 6, 2}, {7, 2, 3}, {7, 3, 0}, {7, 0, 4}};
  ASSERT_EQ(g.triangles.size(), 6u);
  ASSERT_EQ(g.tex[0].size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(g.triangles[i].v, expected[i]) << i;
    EXPECT_EQ(g.triangles[i].smoothing, masks[i]) << i;
    EXPECT_EQ(g.tex[0][i], tex[i]) << i;
  }
  EXPECT_EQ(back.tex_coords.size(), 8u) << "the TV list starts from aam:tex_coords";
}

TEST(FromOpenMesh, NewVerticesAreAppendedAndStaleLinksDoNotMerge) {
  const Document doc;
  const Object o = cube(-1, 0, false);
  Mesh mesh = aam::to_openmesh(doc, o);
  const MeshProperties p = MeshProperties::find(mesh);
  const VertexHandle added = mesh.add_vertex(Vec3f(5, 5, 5));
  mesh.property(p.source_vertex, added) = -1;
  const VertexHandle stale = mesh.add_vertex(Vec3f(6, 6, 6));
  mesh.property(p.source_vertex, stale) = 0; // says "vertex 0" but is elsewhere
  const VertexHandle twin = mesh.add_vertex(Vec3f(1, 1, 1));
  mesh.property(p.source_vertex, twin) = 6; // really a copy of vertex 6

  Object back = without_geometry(o);
  aam::from_openmesh(mesh, doc, back);
  ASSERT_EQ(back.positions.size(), 10u) << "8 + the new vertex + the stale one; the twin merges";
  EXPECT_EQ(back.positions[8].x, 5.0f);
  EXPECT_EQ(back.positions[9].x, 6.0f);
  EXPECT_EQ(back.positions[0].x, 0.0f) << "vertex 0 did not move";
  EXPECT_EQ(indices(back.groups[0]), indices(o.groups[0]));
}

TEST(FromOpenMesh, MovedDuplicateBecomesANewVertex) {
  const Document doc;
  const Object o = fan();
  Mesh mesh = aam::to_openmesh(doc, o);
  // Vertex 7 is the copy of vertex 4 made for triangle C = (0,1,4).
  mesh.set_point(VertexHandle(7), Vec3f(0.5f, 0, 3));
  Object back = without_geometry(o);
  aam::from_openmesh(mesh, doc, back);
  ASSERT_EQ(back.positions.size(), 6u);
  EXPECT_EQ(back.positions[5].z, 3.0f);
  EXPECT_EQ(back.positions[4].z, 1.0f) << "the original stays where it was";
  const std::array<uint32_t, 3> c{0, 1, 5};
  EXPECT_EQ(back.groups[0].triangles[2].v, c) << "copies of 0 and 1 still merge";
}

TEST(FromOpenMesh, ChangedUvsGetNewEntriesAndUnchangedOnesKeepTheirs) {
  const Document doc = with_materials({standard(0, true, true)});
  const Object o = two_layer_quad(0);
  Mesh mesh = aam::to_openmesh(doc, o);
  const MeshProperties p = MeshProperties::find(mesh);
  // T0 corner 1 (vertex 1, TV 1 = (1,0)) moves to (0.3,0.3), its index kept
  // as a filter that forgot to reset it would: the value no longer matches.
  mesh.set_texcoord2D(corner(mesh, 0, 1), Vec2f(0.3f, 0.3f));
  // T1 corner 2 (vertex 3, layer 0 TV 3) moves to the same new value.
  mesh.set_texcoord2D(corner(mesh, 1, 2), Vec2f(0.3f, 0.3f));
  mesh.property(p.tv_index[0], corner(mesh, 1, 2)) = -1;
  // T1 corner 0 layer 1 loses its index but keeps its value (0.125,0.125),
  // which TV 9 holds: it reuses entry 9.
  mesh.property(p.tv_index[1], corner(mesh, 1, 0)) = -1;

  Object back = without_geometry(o);
  aam::from_openmesh(mesh, doc, back);
  ASSERT_EQ(back.tex_coords.size(), 12u) << "11 entries as read + one for (0.3,0.3)";
  EXPECT_EQ(back.tex_coords[11].x, 0.3f);
  EXPECT_EQ(back.tex_coords[11].y, 0.3f);
  EXPECT_EQ(back.tex_coords[1].x, 1.0f) << "entry 1 survives unused";
  EXPECT_EQ(back.tex_coords[10].x, 0.875f) << "the unused entry survives";
  ASSERT_EQ(back.groups.size(), 1u);
  const Group& g = back.groups[0];
  const std::array<uint32_t, 3> t0_layer0{0, 11, 2}, t1_layer0{0, 4, 11}, t1_layer1{9, 7, 0};
  EXPECT_EQ(g.tex[0][0], t0_layer0);
  EXPECT_EQ(g.tex[0][1], t1_layer0);
  EXPECT_EQ(g.tex[1][1], t1_layer1);
}

TEST(FromOpenMesh, MeshWithoutPropertiesGivesOneGroupAndDeduplicatedUvs) {
  // Built by hand, as an importer would: no "aam:*" property at all.
  Mesh mesh;
  const VertexHandle a = mesh.add_vertex(Vec3f(0, 0, 0)), b = mesh.add_vertex(Vec3f(1, 0, 0)),
                     c = mesh.add_vertex(Vec3f(1, 1, 0)), d = mesh.add_vertex(Vec3f(0, 1, 0));
  mesh.add_face(a, b, c);
  mesh.add_face(a, c, d);
  for (auto h : mesh.halfedges())
    if (!h.is_boundary()) {
      const Vec3f pt = mesh.point(h.to());
      mesh.set_texcoord2D(h, Vec2f(pt[0], pt[1]));
    }
  const Document doc = aam::document_from_openmesh(mesh, "Imported");
  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.name, "Imported");
  EXPECT_EQ(o.material_id, -1);
  EXPECT_TRUE(doc.materials.empty());
  ASSERT_EQ(o.positions.size(), 4u);
  ASSERT_EQ(o.groups.size(), 1u);
  EXPECT_EQ(o.groups[0].id, 0);
  const std::array<uint32_t, 3> t0{0, 1, 2}, t1{0, 2, 3};
  EXPECT_EQ(o.groups[0].triangles[0].v, t0);
  EXPECT_EQ(o.groups[0].triangles[1].v, t1);
  EXPECT_EQ(o.groups[0].triangles[1].smoothing, 0u);
  // one UV per vertex here: four entries in order of first use, TI = I
  ASSERT_EQ(o.tex_coords.size(), 4u);
  ASSERT_EQ(o.groups[0].tex_stream_count(), 1);
  EXPECT_EQ(o.groups[0].tex[0][1], t1);
  EXPECT_EQ(o.tex_coords[2].x, 1.0f);
  EXPECT_EQ(o.tex_coords[2].y, 1.0f);
  EXPECT_EQ(aam::check_document(doc), "");

  mesh.release_halfedge_texcoords2D();
  const Document no_uv = aam::document_from_openmesh(mesh, "Imported");
  EXPECT_EQ(no_uv.objects[0].groups[0].tex_stream_count(), 0);
  EXPECT_TRUE(no_uv.objects[0].tex_coords.empty());
}

// ---- scenes -------------------------------------------------------------------

TEST(SceneToOpenMesh, ObjectsFollowEachOtherWithOffsets) {
  Document doc = with_materials({standard(0, true, false)});
  doc.objects = {cube(0, 0, true), fan()};
  BridgeStats stats;
  const Mesh mesh = aam::scene_to_openmesh(doc, &stats);
  EXPECT_EQ(stats.faces, 15u);
  EXPECT_EQ(stats.refused_faces, 1u) << "the fan's third triangle";
  ASSERT_EQ(mesh.n_vertices(), 8u + 5u + 3u);
  ASSERT_EQ(mesh.n_faces(), 15u);
  const MeshProperties p = MeshProperties::find(mesh);
  EXPECT_TRUE(p.frames.empty());
  for (int f = 0; f < 15; ++f)
    EXPECT_EQ(mesh.property(p.object, FaceHandle(f)), f < 12 ? 0 : 1) << f;
  EXPECT_EQ(mesh.property(p.source_vertex, VertexHandle(8)), 8) << "the fan's vertex 0 follows the cube's 8";
  EXPECT_EQ(mesh.property(p.source_vertex, VertexHandle(15)), 12) << "the copy of the fan's vertex 4";
  const std::vector<GroupInfo>& groups = mesh.property(p.groups);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(mesh.property(p.group, FaceHandle(12)), 1);
  EXPECT_EQ(mesh.property(p.tex_coords).size(), 13u);
  // fan triangle B = (1,0,3), TI = I: its corner 2 uses the fan's TV 3 = 8 + 3
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 13, 2)), 11);

  // One object back, the fan's indices after the cube's.
  const Document merged = aam::document_from_openmesh(mesh, "Scene");
  ASSERT_EQ(merged.objects.size(), 1u);
  const Object& o = merged.objects[0];
  EXPECT_EQ(o.positions.size(), 13u) << "the fan's copies merge again";
  EXPECT_EQ(o.tex_coords.size(), 13u);
  ASSERT_EQ(o.groups.size(), 2u);
  const std::array<uint32_t, 3> c{8, 9, 12};
  EXPECT_EQ(o.groups[1].triangles[2].v, c);
  EXPECT_EQ(o.groups[1].tex[0][2], c);
  EXPECT_EQ(indices(o.groups[0]), indices(doc.objects[0].groups[0]));
  EXPECT_EQ(aam::check_document(merged), "");
}

} // namespace
