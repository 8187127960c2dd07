// OBJ, PLY, OFF and STL files <-> documents (see aam/mesh_files.h).

// note: OpenMesh's VectorT default constructor leaves its components
// uninitialized on purpose, and PropertyT::push_back copies such a value when
// read_mesh adds a vertex; GCC 12 flags that copy inside <new_allocator.h>.
// The pragma must precede every include to cover that header's location.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <aam/aamio.h>
#include <aam/mesh_files.h>
#include <aam/openmesh.h>

#include "obj_writer.h"
#include "off_reader.h"
#include "ply_reader.h"

#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <sstream>
#include <unistd.h>

namespace aam {

namespace {

bool has_all_normals(const Document& doc) {
  for (const Object& o : doc.objects)
    for (const Group& g : o.groups)
      if (!g.triangles.empty() && g.normal_indices.size() != g.triangles.size()) return false;
  return true;
}

/// The first object and group whose normals are not one per vertex, or "".
std::string not_per_vertex(const Document& doc) {
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    const Object& o = doc.objects[i];
    for (const Group& g : o.groups)
      for (size_t t = 0; t < g.triangles.size(); ++t)
        for (size_t k = 0; k < 3; ++k)
          if (g.normal_indices[t][k] != g.triangles[t].v[k] || g.triangles[t].v[k] >= o.normals.size())
            return "object " + std::to_string(i) + " ('" + o.name + "'), group " + std::to_string(g.id) +
                   ", triangle " + std::to_string(t);
  }
  return {};
}

std::string extension_of(Format format) {
  return std::string(".") + format_key(format);
}

} // namespace

void silence_openmesh() {
  omlog().disable();
  omout().disable();
  omerr().disable();
}

Status read_mesh_file(const std::string& path, Format format, const std::string& object_name, Document* doc) {
  if (format == Format::Ply || format == Format::Off) {
    std::string why;
    std::optional<std::string> bytes = read_bytes(path, &why);
    if (!bytes) return Status::io(path + ": cannot read the file: " + why);
    return format == Format::Ply ? interop::read_ply(*bytes, path, object_name, doc)
                                 : interop::read_off(*bytes, path, object_name, doc);
  }
  // OpenMesh says only "false": find out first whether the file is readable
  // and a regular file (non-blocking, so a FIFO does not hang the open), so
  // that a missing file is an I/O failure, not an invalid mesh, and a device
  // or a directory never reaches a reader.
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return Status::io(path + ": cannot read the file: " + std::strerror(errno));
  const Status regular = check_regular_input(path, fd);
  ::close(fd);
  if (!regular.ok()) return regular;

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
  // reader, which leaves the request as it was: trust OBJ for corner UVs.
  const bool corner_uv = format == Format::Obj && options.face_has_texcoord();
  mesh.release_vertex_texcoords2D();
  // The mesh type always has halfedge texcoords; without any in the file they
  // hold nothing meaningful (uninitialized, for some readers), so drop them
  // and the document gets no UV layer.
  if (!corner_uv) mesh.release_halfedge_texcoords2D();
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
        return Status::invalid(path + ": vertex " + std::to_string(i + 1) +
                               " has a coordinate that is not a finite number");
    }
    for (size_t i = 0; i < o.tex_coords.size(); ++i)
      if (!std::isfinite(o.tex_coords[i].x) || !std::isfinite(o.tex_coords[i].y))
        return Status::invalid(path + ": a texture coordinate is not a finite number (vt " +
                               std::to_string(i + 1) + " after merging)");
  }
  return Status::success();
}

Status write_mesh_file(const Document& doc, const std::string& path, Format format,
                       const MeshWriteOptions& write) {
  const bool normals = write.normals && format_has_normals(format);
  if (normals && !has_all_normals(doc))
    return Status::invalid(path + ": writing normals needs them on every triangle (run the normals filter)");
  if (format == Format::Obj) return write_bytes_atomic(path, interop::obj_text(doc, normals));
  if (normals)
    if (std::string where = not_per_vertex(doc); !where.empty())
      return Status::invalid(path + ": PLY stores one normal per vertex, but " + where +
                             " has a corner whose normal is not its vertex's (split by normal first: the "
                             "split filter with uv=false)");

  Mesh mesh = scene_to_openmesh(doc);
  OpenMesh::IO::Options options = OpenMesh::IO::Options::Default;
  if (normals) {
    // Vertex i of an object has normal i; mesh vertices link to their
    // V_List index ("aam:vertex", objects end to end).
    mesh.request_vertex_normals();
    const MeshProperties p = MeshProperties::find(mesh);
    std::vector<size_t> first; // first V_List index of each object
    size_t total = 0;
    for (const Object& o : doc.objects) {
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
        const Object& o = doc.objects[i];
        const size_t local = static_cast<size_t>(link) - first[i];
        if (local < o.normals.size())
          n = OpenMesh::Vec3f(o.normals[local].x, o.normals[local].y, o.normals[local].z);
      }
      mesh.set_normal(vh, n);
    }
    options += OpenMesh::IO::Options::VertexNormal;
  }
  if (write.binary && format_has_binary(format)) options += OpenMesh::IO::Options::Binary;

  // note: the writers go to a stream, not to a file name: OpenMesh's writers
  // switch a file stream to fixed notation (9 decimals lose bits of
  // coordinates below 0.01), while on a stream they keep the general format,
  // and 9 significant digits give back every float exactly. The bytes then
  // take the same atomic path as AAM output.
  std::ostringstream out(std::ios::out | std::ios::binary);
  if (!OpenMesh::IO::write_mesh(mesh, out, extension_of(format), options, 9) || !out)
    return Status::io(path + ": OpenMesh's " + format_name(format) + " writer failed");
  return write_bytes_atomic(path, out.str());
}

} // namespace aam
