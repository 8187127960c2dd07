// OpenMesh-format reading and writing (see mesh_io.h).

// note: OpenMesh's VectorT default constructor leaves its components
// uninitialized on purpose, and PropertyT::push_back copies such a value when
// read_mesh adds a vertex; GCC 12 flags that copy inside <new_allocator.h>.
// The pragma must precede every include to cover that header's location.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "mesh_io.h"

#include "normals.h"
#include "split.h"

#include <aam/openmesh.h>

#include <OpenMesh/Core/System/omstream.hh>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <iterator>
#include <sstream>
#include <unistd.h>
#include <unordered_map>

namespace aam::cli {

void silence_openmesh() {
  omlog().disable();
  omout().disable();
  omerr().disable();
}

namespace {

bool document_has_layer0(const Document& doc) {
  for (const Object& o : doc.objects) {
    const Material* m = find_material(doc, o.material_id);
    for (const Group& g : o.groups) {
      const Material* gm = m && m->is_multi() ? group_material(doc, o, g) : m;
      int streams = g.tex_stream_count();
      for (int s = 0; s < streams; ++s)
        if (texture_layer_of_stream(gm, streams, s) == 0) return true;
    }
  }
  return false;
}

/// The TI stream of `g` that holds layer 0, or -1.
int layer0_stream(const Document& doc, const Object& o, const Group& g) {
  const Material* m = group_material(doc, o, g);
  const int streams = g.tex_stream_count();
  for (int s = 0; s < streams; ++s)
    if (texture_layer_of_stream(m, streams, s) == 0) return s;
  return -1;
}

bool has_all_normals(const Document& doc) {
  for (const Object& o : doc.objects)
    for (const Group& g : o.groups)
      if (!g.triangles.empty() && g.normal_indices.size() != g.triangles.size()) return false;
  return true;
}

/// `doc` with render normals: a copy, computed by the normals filter unless
/// every group already has them.
Status with_normals(const Document& doc, Document* out) {
  *out = doc;
  if (has_all_normals(*out)) return Status::success();
  return filters::normals(*out, filters::kNormalsDefaults);
}

/// The bits of a float compared as a number (-0.0 as 0.0).
uint32_t value_bits(float f) {
  f += 0.0f;
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

struct Key3 {
  uint32_t a, b, c;
  bool operator==(const Key3& o) const { return a == o.a && b == o.b && c == o.c; }
};
struct Key3Hash {
  size_t operator()(const Key3& k) const {
    uint64_t h = (uint64_t(k.a) << 32 | k.b) * 0x9E3779B97F4A7C15ull ^ k.c * 0xC2B2AE3D27D4EB4Full;
    return static_cast<size_t>(h ^ (h >> 31));
  }
};

/// OBJ with per-corner normals, written here rather than by OpenMesh.
/// note: OpenMesh 9.0's exporter interface (BaseExporter) offers a normal
/// per vertex and per face, none per halfedge, and its OBJ writer writes one
/// `vn` per vertex, indexed like the vertex (and refuses FaceNormal). Per
/// corner normals through it would need every vertex split by normal first,
/// turning a flat-shaded cube's 8 `v` into 24 `v` and 24 `vn`, where OBJ
/// indexes normals per corner natively (8 `v`, 6 `vn`). The layout follows
/// OpenMesh's writer: a header comment, 9 significant digits, `vt` one per
/// distinct UV of layer 0 (here in order of first use), faces in object,
/// group and triangle order; `v` are the objects' positions in order.
std::string obj_with_normals(const Document& doc) {
  const bool uv = document_has_layer0(doc);
  size_t vertices = 0;
  for (const Object& o : doc.objects)
    vertices += o.positions.size();
  std::string head = fmt::format("# {} vertices, {} faces\n", vertices, doc.triangle_count());
  std::string vt, vn, f;
  auto vt_out = std::back_inserter(vt);
  auto vn_out = std::back_inserter(vn);
  auto f_out = std::back_inserter(f);
  auto v_out = std::back_inserter(head);
  std::unordered_map<uint64_t, size_t> uv_index;
  std::unordered_map<Key3, size_t, Key3Hash> normal_index;
  size_t base = 0;
  for (const Object& o : doc.objects) {
    for (const Vec3& p : o.positions)
      fmt::format_to(v_out, "v {:.9g} {:.9g} {:.9g}\n", p.x, p.y, p.z);
    for (const Group& g : o.groups) {
      const int s0 = uv ? layer0_stream(doc, o, g) : -1;
      for (size_t t = 0; t < g.triangles.size(); ++t) {
        f += 'f';
        for (size_t k = 0; k < 3; ++k) {
          const Vec3& n = o.normals[g.normal_indices[t][k]];
          auto [ni, new_normal] = normal_index.try_emplace(
              Key3{value_bits(n.x), value_bits(n.y), value_bits(n.z)}, normal_index.size() + 1);
          if (new_normal) fmt::format_to(vn_out, "vn {:.9g} {:.9g} {:.9g}\n", n.x, n.y, n.z);
          const size_t v = base + g.triangles[t].v[k] + 1;
          if (uv) {
            const Vec2 c = s0 >= 0 ? o.tex_coords[g.tex[static_cast<size_t>(s0)][t][k]] : Vec2{0, 0};
            auto [ti, new_uv] =
                uv_index.try_emplace(uint64_t(value_bits(c.x)) << 32 | value_bits(c.y), uv_index.size() + 1);
            if (new_uv) fmt::format_to(vt_out, "vt {:.9g} {:.9g}\n", c.x, c.y);
            fmt::format_to(f_out, " {}/{}/{}", v, ti->second, ni->second);
          } else {
            fmt::format_to(f_out, " {}//{}", v, ni->second);
          }
        }
        f += '\n';
      }
    }
    base += o.positions.size();
  }
  head.reserve(head.size() + vt.size() + vn.size() + f.size());
  return head + vt + vn + f;
}

} // namespace

Status read_mesh_document(const std::string& path, Format format, const std::string& object_name,
                          Document* doc) {
  // OpenMesh says only "false": find out first whether the file is readable,
  // so that a missing file is an I/O failure, not an invalid mesh.
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status::io(path + ": cannot read the file: " + std::strerror(errno));
  ::close(fd);

  Mesh mesh;
  mesh.request_vertex_texcoords2D();
  OpenMesh::IO::Options options = OpenMesh::IO::Options::FaceTexCoord | OpenMesh::IO::Options::VertexTexCoord;
  if (!OpenMesh::IO::read_mesh(mesh, path, options))
    return Status::invalid(path + ": not a valid " + format_name(format) +
                           " file (OpenMesh's reader rejected it)");
  if (mesh.n_faces() == 0)
    return Status::invalid(path + ": no faces (an empty file, or not " + std::string(format_name(format)) +
                           ")");

  // note: readers report in `options` what the file had, except the STL
  // reader, which leaves the request as it was: trust OBJ for corner UVs and
  // PLY/OFF for vertex UVs only.
  bool corner_uv = format == Format::Obj && options.face_has_texcoord();
  bool vertex_uv = (format == Format::Ply || format == Format::Off) && options.vertex_has_texcoord();
  if (vertex_uv)
    for (auto h : mesh.halfedges())
      mesh.set_texcoord2D(h, mesh.texcoord2D(mesh.to_vertex_handle(h)));
  mesh.release_vertex_texcoords2D();
  // The mesh type always has halfedge texcoords; without any in the file they
  // hold nothing meaningful (uninitialized, for some readers), so drop them
  // and the document gets no UV layer.
  if (!corner_uv && !vertex_uv) mesh.release_halfedge_texcoords2D();
  *doc = document_from_openmesh(mesh, object_name);
  // note: OBJ, PLY, OFF and STL carry no 3ds Max smoothing groups (OpenMesh
  // ignores OBJ's `s`), so every mask is 0, which with SmGEnabled would mean
  // "every face flat" to normals and "every edge a hard edge" to simplify.
  // Without SmGEnabled the masks are not significant (AAM.md) and normals
  // use the crease angle instead.
  doc->smoothing_groups_enabled = false;
  // OpenMesh's readers accept "nan" and "inf"; AAM does not.
  for (const Object& o : doc->objects) {
    for (size_t i = 0; i < o.positions.size(); ++i) {
      const Vec3& p = o.positions[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        return Status::invalid(
            fmt::format("{}: vertex {} has a coordinate that is not a finite number", path, i + 1));
    }
    for (size_t i = 0; i < o.tex_coords.size(); ++i)
      if (!std::isfinite(o.tex_coords[i].x) || !std::isfinite(o.tex_coords[i].y))
        return Status::invalid(fmt::format(
            "{}: a texture coordinate is not a finite number (vt {} after merging)", path, i + 1));
  }
  return Status::success();
}

Status write_mesh_document(const Document& doc, const std::string& path, Format format, bool binary,
                           bool normals) {
  normals = normals && (format == Format::Obj || format == Format::Ply);
  Document lit; // doc with normals, when they are written
  if (normals) {
    if (Status s = with_normals(doc, &lit); !s.ok()) return s;
    if (format == Format::Obj) return write_bytes_atomic(path, obj_with_normals(lit));
    // PLY: one vertex per (position, normal). The copy's skin weights are
    // not exported, so split need not keep them (it skips SKIN: Y objects).
    for (Object& o : lit.objects)
      o.skin = Skin{};
    filters::SplitOptions by_normal;
    by_normal.uv = false;
    if (Status s = filters::split(lit, by_normal); !s.ok()) return s;
  }
  const Document& source = normals ? lit : doc;
  Mesh mesh = scene_to_openmesh(source);
  // note: OpenMesh's OBJ writer writes a `vt` for the texcoords of every
  // halfedge, boundary ones included, which no face sets (their value is
  // uninitialized memory). Give them the UV of their opposite corner, so the
  // `vt` lines are exactly the distinct UVs the triangles use.
  for (auto h : mesh.halfedges())
    if (mesh.is_boundary(h)) mesh.set_texcoord2D(h, mesh.texcoord2D(mesh.opposite_halfedge_handle(h)));
  OpenMesh::IO::Options options = OpenMesh::IO::Options::Default;
  if (format == Format::Obj && document_has_layer0(doc)) options += OpenMesh::IO::Options::FaceTexCoord;
  if (normals) {
    // After the split, vertex i of an object has normal i; mesh vertices
    // link to their V_List index ("aam:vertex", objects end to end).
    mesh.request_vertex_normals();
    const MeshProperties p = MeshProperties::find(mesh);
    std::vector<size_t> first; // first V_List index of each object
    size_t total = 0;
    for (const Object& o : source.objects) {
      first.push_back(total);
      total += o.positions.size();
    }
    for (auto vh : mesh.vertices()) {
      const int32_t link = p.source_vertex.is_valid() ? mesh.property(p.source_vertex, vh) : -1;
      OpenMesh::Vec3f n(0, 0, 0); // a vertex no triangle uses has none
      if (link >= 0 && static_cast<size_t>(link) < total) {
        const size_t i =
            static_cast<size_t>(std::upper_bound(first.begin(), first.end(), size_t(link)) - first.begin()) -
            1;
        const Object& o = source.objects[i];
        const size_t local = static_cast<size_t>(link) - first[i];
        if (local < o.normals.size())
          n = OpenMesh::Vec3f(o.normals[local].x, o.normals[local].y, o.normals[local].z);
      }
      mesh.set_normal(vh, n);
    }
    options += OpenMesh::IO::Options::VertexNormal;
  }
  if (binary && format_has_binary(format)) options += OpenMesh::IO::Options::Binary;

  // note: the writers go to a stream, not to a file name: OpenMesh's OBJ
  // writer switches a file stream to fixed notation (9 decimals lose bits of
  // coordinates below 0.01), while on a stream it keeps the general format,
  // and 9 significant digits give back every float exactly. The bytes then
  // take the same atomic path as AAM output.
  std::ostringstream out(std::ios::out | std::ios::binary);
  const char* ext = format == Format::Obj   ? ".obj"
                    : format == Format::Ply ? ".ply"
                    : format == Format::Off ? ".off"
                                            : ".stl";
  if (!OpenMesh::IO::write_mesh(mesh, out, ext, options, 9) || !out)
    return Status::io(path + ": OpenMesh's " + format_name(format) + " writer failed");
  return write_bytes_atomic(path, out.str());
}

} // namespace aam::cli
