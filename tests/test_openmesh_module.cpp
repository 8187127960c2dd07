// The OpenMesh IO module (openmesh_module.cpp): OpenMesh::IO::read_mesh and
// write_mesh on .aam files, into an aam::Mesh (with the "aam:*" properties)
// and into a plain OpenMesh mesh; options in and out; errors; silence.
#include <aam/aamio.h>
#include <aam/openmesh.h>

#include "test_paths.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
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
using OpenMesh::IO::Options;
using PlainMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// ---- test documents -------------------------------------------------------

Material standard(int32_t id, bool primary, bool secondary) {
  Material m;
  m.id = id;
  m.name = "Material " + std::to_string(id);
  m.class_name = "Standard";
  m.primary.flag = primary ? Flag::Yes : Flag::No;
  if (primary) m.primary.texture.file = "base.png";
  m.secondary.flag = secondary ? Flag::Yes : Flag::No;
  if (secondary) m.secondary.texture.file = "light.png";
  return m;
}

constexpr Vec3 kCubeCorners[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                  {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
constexpr std::array<uint32_t, 3> kCubeTriangles[12] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                                                        {0, 1, 5}, {0, 5, 4}, {3, 6, 2}, {3, 7, 6},
                                                        {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};

/// A closed cube with both UV layers (material 0: Tx: Y, TS: Y). TV entry j
/// is (j / 8, 0.5); layer 0 uses entry 7 - v at vertex v, layer 1 entry v.
/// Triangle f has smoothing mask 1 << (f / 2).
Object cube() {
  Object o;
  o.id = 0;
  o.name = "Cube";
  o.material_id = 0;
  o.positions.assign(std::begin(kCubeCorners), std::end(kCubeCorners));
  for (int j = 0; j < 8; ++j)
    o.tex_coords.push_back(Vec2{0.125f * static_cast<float>(j), 0.5f});
  Group g;
  g.id = 0;
  for (uint32_t f = 0; f < 12; ++f) {
    const auto& t = kCubeTriangles[f];
    g.triangles.push_back(Triangle{t, 1u << (f / 2)});
    g.tex[0].push_back({7 - t[0], 7 - t[1], 7 - t[2]});
    g.tex[1].push_back(t);
  }
  o.groups.push_back(g);
  return o;
}

/// One triangle with only a lighting map (material 1: Tx: N, TS: Y), mask 6.
Object sail() {
  Object o;
  o.id = 1;
  o.name = "Sail";
  o.material_id = 1;
  o.positions = {{0, 0, 2}, {1, 0, 2}, {0, 1, 2}};
  o.tex_coords = {{0.5f, 0.25f}, {0.75f, 0.25f}, {0.5f, 0.75f}};
  Group g;
  g.id = 1;
  g.triangles = {Triangle{{0, 1, 2}, 6}};
  g.tex[0] = {{2, 1, 0}};
  o.groups.push_back(g);
  return o;
}

Document scene() {
  Document d;
  d.materials = {standard(0, true, true), standard(1, false, true)};
  d.objects = {cube(), sail()};
  return d;
}

/// Three triangles on the edge 0-1: the third is a complex edge.
Document fan() {
  Document d;
  Object o;
  o.name = "Fan";
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1, 0}, {0.5f, 0, 1}};
  Group g;
  g.triangles = {Triangle{{0, 1, 2}, 0}, Triangle{{1, 0, 3}, 0}, Triangle{{0, 1, 4}, 0}};
  o.groups.push_back(g);
  d.objects.push_back(o);
  return d;
}

/// The geometry `write_mesh` gives back for `o`: no material, the module's name.
Object as_written(Object o, int32_t id) {
  Object w;
  w.id = id;
  w.name = "Object" + std::to_string(id);
  w.material_id = -1;
  w.positions = std::move(o.positions);
  w.tex_coords = std::move(o.tex_coords);
  w.groups = std::move(o.groups);
  return w;
}

// ---- helpers -----------------------------------------------------------------

HalfedgeHandle corner(const OpenMesh::PolyConnectivity& m, int face, int k) {
  HalfedgeHandle h = m.halfedge_handle(FaceHandle(face));
  for (int i = 0; i < k; ++i)
    h = m.next_halfedge_handle(h);
  return h;
}

void expect_uv(const Vec2f& uv, float u, float v, const std::string& where) {
  EXPECT_EQ(uv[0], u) << where;
  EXPECT_EQ(uv[1], v) << where;
}

class OpenMeshModule : public ::testing::Test {
protected:
  void SetUp() override {
    aam::register_openmesh_module();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("aam-om-" + std::string(info->name()) + "-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string write_document(const Document& doc, const std::string& name,
                             aam::Encoding encoding = aam::Encoding::Text) {
    aam::WriteOptions w;
    w.encoding = encoding;
    const std::string p = path(name);
    const aam::Status s = aam::write_file(doc, p, w);
    EXPECT_TRUE(s.ok()) << s.message;
    return p;
  }

  static Document read_back(const std::string& p) {
    aam::ReadResult r = aam::read_file(p);
    EXPECT_TRUE(r.ok()) << (r.error() ? r.error()->format() : "");
    return r.ok() ? *r.document : Document{};
  }

private:
  fs::path dir_;
};

std::string object_difference(const Object& a, const Object& b) {
  Document da, db;
  da.objects = {a};
  db.objects = {b};
  return aam::first_difference(da, db);
}

// ---- registration ----------------------------------------------------------------

TEST_F(OpenMeshModule, RegistersOnceForTheAamExtension) {
  aam::register_openmesh_module(); // a second call changes nothing
  EXPECT_TRUE(OpenMesh::IO::IOManager().can_read("aam"));
  EXPECT_TRUE(OpenMesh::IO::IOManager().can_write("aam"));
  const std::string& filters = OpenMesh::IO::IOManager().qt_read_filters();
  size_t count = 0;
  for (size_t at = filters.find("*.aam"); at != std::string::npos; at = filters.find("*.aam", at + 1))
    ++count;
  EXPECT_EQ(count, 2u) << "once in \"All files\", once for the module: " << filters;
}

// ---- reading -------------------------------------------------------------------

TEST_F(OpenMeshModule, ReadsAllObjectsIntoAnAamMeshWithProperties) {
  const std::string file = write_document(scene(), "scene.aam");
  Mesh mesh;
  Options options;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, file, options)) << aam::last_openmesh_io_status().message;
  EXPECT_TRUE(aam::last_openmesh_io_status().ok());
  ASSERT_EQ(mesh.n_vertices(), 11u) << "8 cube + 3 sail vertices";
  ASSERT_EQ(mesh.n_faces(), 13u);
  EXPECT_TRUE(options.face_has_texcoord()) << "layer 0 went to the halfedge texcoords";
  EXPECT_FALSE(options.check(Options::Binary));

  const MeshProperties p = MeshProperties::find(mesh);
  ASSERT_TRUE(p.uv1.is_valid());
  // Cube face 4 = (0,1,5), corner 2 at vertex 5: layer 0 entry 2 = (0.25,
  // 0.5), layer 1 entry 5 = (0.625, 0.5).
  EXPECT_EQ(mesh.to_vertex_handle(corner(mesh, 4, 2)).idx(), 5);
  expect_uv(mesh.texcoord2D(corner(mesh, 4, 2)), 0.25f, 0.5f, "cube layer 0");
  expect_uv(mesh.property(p.uv1, corner(mesh, 4, 2)), 0.625f, 0.5f, "cube layer 1");
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 4, 2)), 2);
  EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, 4, 2)), 5);
  EXPECT_EQ(mesh.property(p.smoothing, FaceHandle(4)), 4u);
  // The sail is face 12 on vertices 8, 9, 10; its one stream is layer 1:
  // corner 0 uses its TV 2 = (0.5, 0.75), the scene's TV 8 + 2.
  EXPECT_EQ(mesh.to_vertex_handle(corner(mesh, 12, 0)).idx(), 8);
  expect_uv(mesh.property(p.uv1, corner(mesh, 12, 0)), 0.5f, 0.75f, "sail layer 1");
  EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, 12, 0)), 10);
  EXPECT_EQ(mesh.property(p.tv_index[0], corner(mesh, 12, 0)), -1);
  EXPECT_EQ(mesh.property(p.smoothing, FaceHandle(12)), 6u);
  EXPECT_EQ(mesh.property(p.group, FaceHandle(12)), 1);
  EXPECT_EQ(mesh.property(p.object, FaceHandle(12)), 1);
  EXPECT_EQ(mesh.property(p.object, FaceHandle(11)), 0);
  EXPECT_EQ(mesh.property(p.source_vertex, VertexHandle(8)), 8);
  const std::vector<GroupInfo>& groups = mesh.property(p.groups);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[1].id, 1);
  EXPECT_TRUE(groups[0].has_uv[0] && groups[0].has_uv[1]);
  EXPECT_FALSE(groups[1].has_uv[0]);
  EXPECT_TRUE(groups[1].has_uv[1]);
  EXPECT_EQ(mesh.property(p.tex_coords).size(), 11u);
  EXPECT_TRUE(p.frames.empty());
}

TEST_F(OpenMeshModule, ReadsBinaryFilesAndSaysSo) {
  const std::string file = write_document(scene(), "binary.aam", aam::Encoding::Binary);
  Mesh mesh;
  Options options;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, file, options));
  EXPECT_TRUE(options.check(Options::Binary));
  EXPECT_EQ(mesh.n_faces(), 13u);
  expect_uv(mesh.texcoord2D(corner(mesh, 4, 2)), 0.25f, 0.5f, "cube layer 0");
}

TEST_F(OpenMeshModule, PlainTriMeshReadsToo) {
  const std::string file = write_document(scene(), "plain.aam");
  {
    PlainMesh mesh;
    Options options;
    ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, file, options));
    EXPECT_EQ(mesh.n_vertices(), 11u);
    EXPECT_EQ(mesh.n_faces(), 13u);
    EXPECT_FALSE(mesh.has_halfedge_texcoords2D()) << "not asked for, not added";
    EXPECT_FALSE(options.face_has_texcoord());
    // The named properties work on any kernel.
    OpenMesh::FPropHandleT<uint32_t> smoothing;
    ASSERT_TRUE(mesh.get_property_handle(smoothing, "aam:smoothing"));
    EXPECT_EQ(mesh.property(smoothing, FaceHandle(12)), 6u);
    OpenMesh::HPropHandleT<Vec2f> uv1;
    ASSERT_TRUE(mesh.get_property_handle(uv1, "aam:uv1"));
    expect_uv(mesh.property(uv1, corner(mesh, 12, 0)), 0.5f, 0.75f, "sail layer 1");
  }
  {
    PlainMesh mesh;
    Options options(Options::FaceTexCoord);
    ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, file, options));
    ASSERT_TRUE(mesh.has_halfedge_texcoords2D());
    EXPECT_TRUE(options.face_has_texcoord());
    expect_uv(mesh.texcoord2D(corner(mesh, 4, 2)), 0.25f, 0.5f, "cube layer 0");
  }
  {
    PlainMesh mesh;
    mesh.request_vertex_texcoords2D();
    Options options(Options::VertexTexCoord);
    ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, file, options));
    EXPECT_TRUE(options.vertex_has_texcoord());
    EXPECT_FALSE(options.face_has_texcoord());
    // every corner at vertex v has layer-0 entry 7 - v: vertex 5 -> (0.25, 0.5)
    expect_uv(mesh.texcoord2D(VertexHandle(5)), 0.25f, 0.5f, "vertex 5");
  }
}

TEST_F(OpenMeshModule, ReadsFromAStream) {
  const std::string bytes = aam::write_string(scene());
  std::istringstream in(bytes);
  Mesh mesh;
  Options options;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, in, ".aam", options));
  EXPECT_EQ(mesh.n_faces(), 13u);
}

TEST_F(OpenMeshModule, ReadingIntoAFilledMeshAppendsAScene) {
  // read_mesh(..., _clear = false): the second file's objects, groups, TV
  // entries and vertex links come after the first one's.
  Document sail_only = scene();
  sail_only.objects = {sail()};
  Mesh mesh;
  Options options;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, write_document(fan(), "fan.aam"), options));
  ASSERT_EQ(mesh.n_vertices(), 8u);
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, write_document(sail_only, "sail.aam"), options, false));
  ASSERT_EQ(mesh.n_faces(), 4u);
  const MeshProperties p = MeshProperties::find(mesh);
  EXPECT_EQ(mesh.property(p.object, FaceHandle(3)), 1);
  EXPECT_EQ(mesh.property(p.group, FaceHandle(3)), 1);
  EXPECT_EQ(mesh.property(p.source_vertex, VertexHandle(8)), 8);
  EXPECT_EQ(mesh.property(p.tv_index[1], corner(mesh, 3, 0)), 2) << "the fan has no TV entry before it";
  ASSERT_EQ(mesh.property(p.groups).size(), 2u);

  ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, path("both.aam")));
  const Document back = read_back(path("both.aam"));
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(object_difference(back.objects[0], as_written(fan().objects[0], 0)), "");
  EXPECT_EQ(object_difference(back.objects[1], as_written(sail(), 1)), "");
}

TEST_F(OpenMeshModule, NonManifoldInputKeepsEveryTriangleAndPrintsNothing) {
  const std::string file = write_document(fan(), "fan.aam");
  ::testing::internal::CaptureStderr();
  Mesh mesh;
  const bool read = OpenMesh::IO::read_mesh(mesh, file);
  PlainMesh plain;
  const bool read_plain = OpenMesh::IO::read_mesh(plain, file);
  const bool written = OpenMesh::IO::write_mesh(mesh, path("fan-out.aam"));
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  ASSERT_TRUE(read && read_plain && written);
  EXPECT_EQ(mesh.n_faces(), 3u);
  EXPECT_EQ(mesh.n_vertices(), 8u) << "the third triangle on fresh copies";
  EXPECT_EQ(plain.n_faces(), 3u);
  EXPECT_EQ(plain.n_vertices(), 8u);
  const MeshProperties p = MeshProperties::find(mesh);
  EXPECT_EQ(mesh.property(p.source_vertex, VertexHandle(7)), 4);
  // and the copies merge again on the way out
  const Document back = read_back(path("fan-out.aam"));
  ASSERT_EQ(back.objects.size(), 1u);
  EXPECT_EQ(object_difference(back.objects[0], as_written(fan().objects[0], 0)), "");
}

TEST_F(OpenMeshModule, ReadErrorsNameTheFileAndLine) {
  const std::string bad = path("bad.aam");
  std::ofstream(bad) << "MATERIALS\nMatCount: x\n";
  Mesh mesh;
  EXPECT_FALSE(OpenMesh::IO::read_mesh(mesh, bad));
  const aam::Status status = aam::last_openmesh_io_status();
  EXPECT_EQ(status.code, aam::Status::Code::InvalidInput);
  EXPECT_NE(status.message.find("bad.aam:2:"), std::string::npos) << status.message;

  EXPECT_FALSE(OpenMesh::IO::read_mesh(mesh, path("missing.aam")));
  EXPECT_EQ(aam::last_openmesh_io_status().code, aam::Status::Code::IoError);

  // success clears it
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, write_document(fan(), "good.aam")));
  EXPECT_TRUE(aam::last_openmesh_io_status().ok());
}

// ---- writing -------------------------------------------------------------------

TEST_F(OpenMeshModule, WritesAnAamMeshBackToTheSameGeometry) {
  const Document doc = scene();
  const Mesh mesh = aam::to_openmesh(doc, doc.objects[0]);
  ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, path("cube.aam"))) << aam::last_openmesh_io_status().message;
  const Document back = read_back(path("cube.aam"));
  EXPECT_TRUE(back.materials.empty());
  EXPECT_EQ(back.encoding, aam::Encoding::Text);
  ASSERT_EQ(back.objects.size(), 1u);
  // Two streams without a material are layers 0 and 1, as with material 0.
  EXPECT_EQ(object_difference(back.objects[0], as_written(cube(), 0)), "");
}

TEST_F(OpenMeshModule, WritesOneObjectPerSceneObject) {
  Mesh mesh;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, write_document(scene(), "scene.aam")));
  ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, path("scene-out.aam")));
  const Document back = read_back(path("scene-out.aam"));
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(object_difference(back.objects[0], as_written(cube(), 0)), "");
  // The sail's TV entries 8..10 of the scene are its own 0..2 again; its one
  // stream is still the lighting map's indices.
  EXPECT_EQ(object_difference(back.objects[1], as_written(sail(), 1)), "");
}

TEST_F(OpenMeshModule, BinaryOptionWritesTheBinaryEncoding) {
  const Document doc = scene();
  const Mesh mesh = aam::to_openmesh(doc, doc.objects[0]);
  ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, path("cube.aam"), Options::Binary));
  std::ifstream in(path("cube.aam"), std::ios::binary);
  std::string head(7, '\0');
  in.read(&head[0], 7);
  EXPECT_EQ(head, "BINARY\n");
  const Document back = read_back(path("cube.aam"));
  EXPECT_EQ(back.encoding, aam::Encoding::Binary);
  ASSERT_EQ(back.objects.size(), 1u);
  EXPECT_EQ(object_difference(back.objects[0], as_written(cube(), 0)), "");
}

TEST_F(OpenMeshModule, WritesToAStream) {
  const Document doc = scene();
  const Mesh mesh = aam::to_openmesh(doc, doc.objects[1]);
  std::ostringstream out;
  ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, out, ".aam"));
  const aam::ReadResult r = aam::read_memory(out.str());
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.document->objects.size(), 1u);
  EXPECT_EQ(object_difference(r.document->objects[0], as_written(sail(), 0)), "");
}

/// A plain quad (0,0,0) (1,0,0) (1,1,0) (0,1,0) as faces (a,b,c), (a,c,d),
/// with UV = (x, y) of the corner's vertex.
PlainMesh plain_quad(bool halfedge_uv, bool vertex_uv) {
  PlainMesh mesh;
  if (halfedge_uv) mesh.request_halfedge_texcoords2D();
  if (vertex_uv) mesh.request_vertex_texcoords2D();
  const VertexHandle a = mesh.add_vertex(PlainMesh::Point(0, 0, 0)),
                     b = mesh.add_vertex(PlainMesh::Point(1, 0, 0)),
                     c = mesh.add_vertex(PlainMesh::Point(1, 1, 0)),
                     d = mesh.add_vertex(PlainMesh::Point(0, 1, 0));
  mesh.add_face(a, b, c);
  mesh.add_face(a, c, d);
  for (auto v : mesh.vertices())
    if (vertex_uv) mesh.set_texcoord2D(v, Vec2f(mesh.point(v)[0], mesh.point(v)[1]));
  for (auto h : mesh.halfedges())
    if (halfedge_uv && !h.is_boundary())
      mesh.set_texcoord2D(h, Vec2f(mesh.point(h.to())[0], mesh.point(h.to())[1]));
  return mesh;
}

TEST_F(OpenMeshModule, PlainMeshWritesOneObjectAndUvsOnlyWhenAsked) {
  const std::array<uint32_t, 3> t0{0, 1, 2}, t1{0, 2, 3};
  {
    ASSERT_TRUE(OpenMesh::IO::write_mesh(plain_quad(true, false), path("uv.aam"), Options::FaceTexCoord));
    const Document back = read_back(path("uv.aam"));
    ASSERT_EQ(back.objects.size(), 1u);
    const Object& o = back.objects[0];
    EXPECT_EQ(o.name, "Object0");
    EXPECT_EQ(o.material_id, -1);
    ASSERT_EQ(o.groups.size(), 1u);
    EXPECT_EQ(o.groups[0].id, 0);
    ASSERT_EQ(o.groups[0].triangles.size(), 2u);
    EXPECT_EQ(o.groups[0].triangles[1].v, t1);
    EXPECT_EQ(o.groups[0].triangles[1].smoothing, 0u);
    ASSERT_EQ(o.groups[0].tex_stream_count(), 1);
    EXPECT_EQ(o.groups[0].tex[0][0], t0) << "one UV per vertex here: TI = I";
    EXPECT_EQ(o.groups[0].tex[0][1], t1);
    ASSERT_EQ(o.tex_coords.size(), 4u);
    EXPECT_EQ(o.tex_coords[3].x, 0.0f);
    EXPECT_EQ(o.tex_coords[3].y, 1.0f);
  }
  {
    ASSERT_TRUE(OpenMesh::IO::write_mesh(plain_quad(true, false), path("no-uv.aam")));
    const Document back = read_back(path("no-uv.aam"));
    ASSERT_EQ(back.objects.size(), 1u);
    EXPECT_EQ(back.objects[0].groups[0].tex_stream_count(), 0) << "Options::Default asks for no UVs";
    EXPECT_TRUE(back.objects[0].tex_coords.empty());
    EXPECT_EQ(back.objects[0].positions.size(), 4u);
  }
  {
    ASSERT_TRUE(OpenMesh::IO::write_mesh(plain_quad(false, true), path("vuv.aam"), Options::VertexTexCoord));
    const Document back = read_back(path("vuv.aam"));
    const Object& o = back.objects[0];
    ASSERT_EQ(o.groups[0].tex_stream_count(), 1);
    EXPECT_EQ(o.groups[0].tex[0][1], t1);
    ASSERT_EQ(o.tex_coords.size(), 4u);
    EXPECT_EQ(o.tex_coords[2].x, 1.0f);
    EXPECT_EQ(o.tex_coords[2].y, 1.0f);
  }
}

TEST_F(OpenMeshModule, WriteErrorsAreReported) {
  const Document doc = fan();
  const Mesh mesh = aam::to_openmesh(doc, doc.objects[0]);
  EXPECT_FALSE(OpenMesh::IO::write_mesh(mesh, path("no-such-dir/x.aam")));
  EXPECT_FALSE(aam::last_openmesh_io_status().ok());
  EXPECT_NE(aam::last_openmesh_io_status().message.find("no-such-dir"), std::string::npos)
      << aam::last_openmesh_io_status().message;
}

// ---- real files ----------------------------------------------------------------

TEST_F(OpenMeshModule, RealFilesReadAndWriteBack) {
  AAM_REQUIRE_REAL_FILES();
  for (const std::string& file : aam::testing::real_files()) {
    SCOPED_TRACE(file);
    const Document doc = read_back(file);
    aam::BridgeStats stats;
    aam::scene_to_openmesh(doc, &stats); // for the duplicate count
    Mesh mesh;
    ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, file)) << aam::last_openmesh_io_status().message;
    EXPECT_EQ(mesh.n_faces(), doc.triangle_count());
    EXPECT_EQ(mesh.n_vertices(), doc.vertex_count() + stats.duplicated_vertices);

    ASSERT_TRUE(OpenMesh::IO::write_mesh(mesh, path("out.aam"))) << aam::last_openmesh_io_status().message;
    const Document back = read_back(path("out.aam"));
    ASSERT_EQ(back.objects.size(), doc.objects.size());
    for (size_t i = 0; i < doc.objects.size(); ++i) {
      EXPECT_EQ(back.objects[i].triangle_count(), doc.objects[i].triangle_count()) << i;
      if (doc.objects.size() == 1) { // the whole mesh: every vertex and TV entry comes back
        EXPECT_EQ(object_difference(back.objects[0], as_written(doc.objects[0], 0)), "");
      }
    }
  }
}

} // namespace
