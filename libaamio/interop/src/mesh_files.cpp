// OBJ, PLY, OFF and STL files <-> documents (see aam/mesh_files.h).

// note: OpenMesh's VectorT default constructor leaves its components
// uninitialized on purpose, and PropertyT::push_back copies such a value when
// read_mesh adds a vertex; GCC 12 flags that copy inside <new_allocator.h>.
// The pragma must precede every include to cover that header's location.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <aam/aamio.h>
#include <aam/gltf.h>
#include <aam/mesh_files.h>
#include <aam/openmesh.h>

#include "obj_reader.h"
#include "obj_writer.h"
#include "off_reader.h"
#include "ply_reader.h"
#include "stl_reader.h"

#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <filesystem>
#include <sstream>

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

/// glTF: the file and, with a drc_directory, one .drc per object there,
/// all written together or none.
Status write_gltf_file(const Document& doc, const std::string& path, Format format,
                       const MeshWriteOptions& write) {
  GltfWriteOptions options = write.gltf;
  options.binary = format == Format::Glb;
  std::string bytes;
  std::vector<GltfSideFile> drc;
  const bool want_drc = !write.drc_directory.empty();
  if (want_drc && options.compression != GltfCompression::Draco)
    return Status::invalid(path + ": .drc files need Draco compression");
  if (Status s = write_gltf(doc, options, &bytes, want_drc ? &drc : nullptr, write.notes); !s.ok())
    return Status{s.code, path + ": " + s.message};
  std::vector<FileToWrite> files{{path, bytes}};
  for (const GltfSideFile& f : drc)
    files.push_back({(std::filesystem::path(write.drc_directory) / f.name).string(), f.bytes});
  return write_files_atomic(files);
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

Status read_mesh_file(const std::string& path, Format format, const std::string& object_name, Document* doc,
                      const MeshReadOptions& options, MeshReadStats* stats) {
  if (format == Format::Aam) return Status::unsupported(path + ": AAM is read by aam::read_file, not here");
  std::string why;
  std::optional<std::string> bytes = read_bytes(path, &why);
  if (!bytes) return Status::io(path + ": cannot read the file: " + why);
  switch (format) {
  case Format::Ply: return interop::read_ply(*bytes, path, object_name, doc, stats, options);
  case Format::Off: return interop::read_off(*bytes, path, object_name, doc, stats, options);
  case Format::Stl: return interop::read_stl(*bytes, path, object_name, doc, stats, options);
  case Format::Obj: {
    // Material libraries are named relative to the OBJ, with the spelling of
    // the machine that wrote it (Windows: any case, backslashes), which is
    // what find_texture matches; read_bytes refuses what is not a file.
    const std::string directory = std::filesystem::path(path).parent_path().string();
    auto load = [&](const std::string& name, std::string* shown, std::string* error) {
      // What find_texture does not find (it only finds regular files) is
      // read as written, so that the error says what is there: nothing, a
      // FIFO, a directory.
      const std::optional<std::string> found = find_texture(directory, name);
      *shown = found ? *found : (std::filesystem::path(directory) / name).string();
      return read_bytes(*shown, error);
    };
    return interop::read_obj(*bytes, path, object_name, doc, stats, options, load);
  }
  case Format::Glb:
  case Format::Gltf: {
    GltfReadOptions read;
    read.path = path;
    return read_gltf(*bytes, read, doc, stats ? &stats->embedded_files : nullptr);
  }
  case Format::Aam: break;
  }
  return Status::unsupported(path + ": not a mesh format read here");
}

Status write_mesh_file(const Document& doc, const std::string& path, Format format,
                       const MeshWriteOptions& write) {
  const bool normals = write.normals && format_has_normals(format);
  if (normals && !has_all_normals(doc))
    return Status::invalid(path + ": writing normals needs them on every triangle (run the normals filter)");
  if (format == Format::Obj) return write_bytes_atomic(path, interop::obj_text(doc, normals));
  if (format == Format::Glb || format == Format::Gltf) return write_gltf_file(doc, path, format, write);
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
