// OpenMesh-format reading and writing (see mesh_io.h).

// note: OpenMesh's VectorT default constructor leaves its components
// uninitialized on purpose, and PropertyT::push_back copies such a value when
// read_mesh adds a vertex; GCC 12 flags that copy inside <new_allocator.h>.
// The pragma must precede every include to cover that header's location.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "mesh_io.h"

#include <aam/openmesh.h>

#include <OpenMesh/Core/System/omstream.hh>

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <sstream>
#include <unistd.h>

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

Status write_mesh_document(const Document& doc, const std::string& path, Format format, bool binary) {
  Mesh mesh = scene_to_openmesh(doc);
  // note: OpenMesh's OBJ writer writes a `vt` for the texcoords of every
  // halfedge, boundary ones included, which no face sets (their value is
  // uninitialized memory). Give them the UV of their opposite corner, so the
  // `vt` lines are exactly the distinct UVs the triangles use.
  for (auto h : mesh.halfedges())
    if (mesh.is_boundary(h)) mesh.set_texcoord2D(h, mesh.texcoord2D(mesh.opposite_halfedge_handle(h)));
  OpenMesh::IO::Options options = OpenMesh::IO::Options::Default;
  if (format == Format::Obj && document_has_layer0(doc)) options += OpenMesh::IO::Options::FaceTexCoord;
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
