// Internal to aamio_openmesh: both directions of the bridge written once,
// over OpenMesh's BaseImporter / BaseExporter, so that the bridge functions
// (through ImporterT / ExporterT<aam::Mesh>) and the IO module (any mesh type
// OpenMesh's read_mesh / write_mesh is given) share every rule: duplication
// of refused faces, UV layer mapping, merging of duplicates, TV reuse.
#pragma once

#include <aam/openmesh.h>

#include <cstdint>
#include <vector>

namespace aam::detail {

/// The "aam:*" properties on any OpenMesh kernel. attach adds the missing
/// ones (`frame_count - 1` frame properties); find leaves absent ones invalid.
MeshProperties attach_properties(OpenMesh::BaseKernel& kernel, size_t frame_count);
MeshProperties find_properties(const OpenMesh::BaseKernel& kernel);

struct ImportSettings {
  bool frames = false;           ///< add "aam:frame<k>" (to_openmesh: one object)
  bool properties = true;        ///< fill the "aam:*" properties (when the importer has a kernel)
  bool face_texcoords = true;    ///< layer 0 to the halfedge texcoords
  bool vertex_texcoords = false; ///< layer 0 to the vertex texcoords too (last corner wins)
};

struct ImportResult {
  bool face_texcoords = false;   ///< some corner got a layer-0 UV through the importer
  bool vertex_texcoords = false; ///< some vertex got one
};

/// Appends `objects` (in order) to the importer's mesh: vertices, then the
/// triangles group by group, with fresh vertex copies for the faces OpenMesh
/// would refuse (counted in `stats`, which can be null).
ImportResult import_objects(const Document& doc, const std::vector<const Object*>& objects,
                            OpenMesh::IO::BaseImporter& importer, const ImportSettings& settings,
                            BridgeStats* stats);

struct ExportSettings {
  /// Only the faces whose "aam:object" is this value, the vertices they use
  /// and the TV entries they use; -1 = every live face and vertex and the
  /// whole "aam:tex_coords" (from_openmesh).
  int32_t object = -1;
  bool default_uv0 = false;       ///< without "aam:groups": the one group has layer 0
  bool uv0_from_vertices = false; ///< layer 0 from the vertex texcoords, not the halfedges
};

/// Replaces the geometry of `object` with the exporter's mesh (see
/// from_openmesh in openmesh.h; `doc` supplies materials and frame count).
void export_object(OpenMesh::IO::BaseExporter& exporter, const ExportSettings& settings, const Document& doc,
                   Object& object);

/// The distinct "aam:object" values of the live faces, ascending; empty when
/// the mesh has no such property.
std::vector<int32_t> object_values(OpenMesh::IO::BaseExporter& exporter);

} // namespace aam::detail
