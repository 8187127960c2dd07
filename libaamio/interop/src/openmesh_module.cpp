// The OpenMesh IO module for .aam files: a reader and a writer that OpenMesh's
// IO manager finds by extension, registered by an explicit call (a global
// registration object would be dropped from static links). Thin adapters:
// libaamio parses and writes, the bridge (openmesh_detail.h) maps.
#include "openmesh_detail.h"

#include <aam/aamio.h>

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/reader/BaseReader.hh>
#include <OpenMesh/Core/IO/writer/BaseWriter.hh>

#include <istream>
#include <iterator>
#include <mutex>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace aam {

namespace {

using OpenMesh::IO::BaseExporter;
using OpenMesh::IO::BaseImporter;
using OpenMesh::IO::Options;

// note: OpenMesh's read/write calls return only a bool; this keeps the reason
// for last_openmesh_io_status() instead of printing it on omerr().
thread_local Status g_last_status;

bool succeed() {
  g_last_status = Status::success();
  return true;
}

bool fail(Status status) {
  g_last_status = std::move(status);
  return false;
}

class AamReader final : public OpenMesh::IO::BaseReader {
public:
  std::string get_description() const override { return "XVR AAM mesh"; }
  std::string get_extensions() const override { return "aam"; }

  bool read(const std::string& filename, BaseImporter& importer, Options& options) override {
    return import(read_file(filename), importer, options);
  }

  bool read(std::istream& in, BaseImporter& importer, Options& options) override {
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) return fail(Status::io("<stream>: the stream could not be read"));
    ReadOptions read_options;
    read_options.file_name = "<stream>";
    return import(read_memory(bytes, read_options), importer, options);
  }

private:
  static bool import(const ReadResult& result, BaseImporter& importer, Options& options) {
    if (!result.ok()) {
      const Diagnostic* error = result.error();
      if (!error) return fail(Status::invalid("the AAM input could not be read"));
      // read_file reports an unreadable file at line 0
      return fail(error->line == 0 ? Status::io(error->format()) : Status::invalid(error->format()));
    }
    const Document& doc = *result.document;
    const Options requested = options;
    const OpenMesh::BaseKernel* kernel = importer.kernel();
    const bool has_face_uv = kernel && kernel->_get_hprop("h:texcoords2D");
    const bool has_vertex_uv = kernel && kernel->_get_vprop("v:texcoords2D");

    detail::ImportSettings settings;
    // An aam::Mesh has halfedge texcoords by its traits: fill them without
    // being asked, as its other properties are filled.
    settings.face_texcoords = has_face_uv || requested.face_has_texcoord();
    settings.vertex_texcoords = requested.vertex_has_texcoord() && (has_vertex_uv || !kernel);
    if (requested.face_has_texcoord() && !has_face_uv) importer.request_face_texcoords2D();

    std::vector<const Object*> objects;
    for (const Object& o : doc.objects)
      objects.push_back(&o);
    const detail::ImportResult imported = detail::import_objects(doc, objects, importer, settings, nullptr);

    Options found;
    if (imported.face_texcoords) found += Options::FaceTexCoord;
    if (imported.vertex_texcoords) found += Options::VertexTexCoord;
    if (doc.encoding == Encoding::Binary) found += Options::Binary;
    options = found;
    return succeed();
  }
};

/// The document a mesh makes: one object per "aam:object" value when the
/// mesh carries the "aam:*" properties, else one plain object.
Document document_from_exporter(BaseExporter& exporter, const Options& options) {
  Document doc;
  doc.header = Header::Mesh;
  const OpenMesh::BaseKernel* kernel = exporter.kernel();
  const bool face_uv = kernel && kernel->_get_hprop("h:texcoords2D");
  const bool with_properties = kernel && detail::find_properties(*kernel).groups.is_valid();

  auto add_object = [&](int32_t id, const detail::ExportSettings& settings) {
    Object object;
    object.id = id;
    object.name = "Object" + std::to_string(id);
    object.material_id = -1;
    detail::export_object(exporter, settings, doc, object);
    doc.objects.push_back(std::move(object));
  };

  detail::ExportSettings settings;
  if (with_properties) {
    settings.default_uv0 = face_uv;
    const std::vector<int32_t> objects = detail::object_values(exporter);
    if (objects.size() <= 1) {
      add_object(0, settings); // the whole mesh, isolated vertices and unused TV entries included
    } else {
      for (int32_t k : objects) {
        settings.object = k;
        add_object(k, settings);
      }
    }
  } else {
    const bool from_halfedges = options.face_has_texcoord() && face_uv;
    const bool from_vertices = options.vertex_has_texcoord() && exporter.has_vertex_texcoords();
    settings.default_uv0 = from_halfedges || from_vertices;
    settings.uv0_from_vertices = !from_halfedges && from_vertices;
    add_object(0, settings);
  }
  return doc;
}

WriteOptions write_options(const Options& options) {
  WriteOptions w;
  w.encoding = options.check(Options::Binary) ? Encoding::Binary : Encoding::Text;
  return w;
}

class AamWriter final : public OpenMesh::IO::BaseWriter {
public:
  std::string get_description() const override { return "XVR AAM mesh"; }
  std::string get_extensions() const override { return "aam"; }

  // note: the precision argument is ignored: AAM floats are written as the
  // shortest text that reads back to the same float, so nothing is lost.
  bool write(const std::string& filename, BaseExporter& exporter, Options options,
             std::streamsize /*precision*/) const override {
    const Status status =
        write_file(document_from_exporter(exporter, options), filename, write_options(options));
    return status.ok() ? succeed() : fail(status);
  }

  bool write(std::ostream& out, BaseExporter& exporter, Options options,
             std::streamsize /*precision*/) const override {
    const std::string bytes = write_string(document_from_exporter(exporter, options), write_options(options));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return out ? succeed() : fail(Status::io("<stream>: the stream could not be written"));
  }
};

} // namespace

void register_openmesh_module() {
  static std::once_flag once;
  std::call_once(once, [] {
    static AamReader reader;
    static AamWriter writer;
    OpenMesh::IO::IOManager().register_module(&reader);
    OpenMesh::IO::IOManager().register_module(&writer);
  });
}

Status last_openmesh_io_status() {
  return g_last_status;
}

} // namespace aam
