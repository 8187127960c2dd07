// aamio interop — reading and writing OBJ, PLY, OFF and STL files as AAM
// documents (AAM itself: aamio.h).
//
// Readers give a document with one object named after the caller's choice;
// writers take frame 0 of every object as one mesh. Every output goes through
// a temporary file renamed into place (write_bytes_atomic). Nothing is
// printed: OpenMesh's own log streams are turned off by silence_openmesh(),
// which a program calls once.
#pragma once

#include <aam/diagnostics.h>
#include <aam/document.h>
#include <aam/mesh_formats.h>

#include <string>

namespace aam {

/// Reads a mesh file (OBJ, PLY, OFF or STL; `format` must not be Aam) into
/// a document with one object named `object_name`, no material (MatID -1),
/// one group (id 0), smoothing masks 0 and no SmGEnabled (these formats
/// carry no 3ds Max smoothing groups, so the masks are not significant and
/// the normals filter uses its crease angle). Polygons become triangle fans
/// from their first corner; PLY triangle strips (`tristrips`, -1 restarts)
/// are decoded with alternating winding; OBJ `vt` and PLY/OFF vertex texture
/// coordinates become UV layer 0.
///
/// PLY and OFF are read by aamio's own readers, which check every count
/// against what the file can hold before allocating; OBJ and STL by
/// OpenMesh's. Returns IoError when the file cannot be opened (or is not a
/// regular file), InvalidInput with `FILE:LINE:COL: ...` (or a byte offset
/// for binary data) when it is not valid, or has no faces, or a coordinate
/// is not a finite number.
/// Must: doc is not null.
Status read_mesh_file(const std::string& path, Format format, const std::string& object_name, Document* doc);

/// Turns off OpenMesh's log, info and error streams (process-wide): its
/// readers and writers talk on stderr, which would break a program's
/// one-line messages. A program calls it once, before reading or writing.
void silence_openmesh();

struct MeshWriteOptions {
  /// PLY and STL: binary encoding (ignored for OBJ and OFF).
  bool binary = false;
  /// OBJ and PLY: write the document's normals (Object::normals; ignored for
  /// OFF and STL). Must then: every group with triangles has
  /// normal_indices (the normals filter computes them). OBJ writes them per
  /// corner (one `vn` per distinct normal, `f v/vt/vn`); PLY stores one
  /// normal per vertex, so it must: every corner's normal index equals its
  /// vertex index (the split filter with uv=false makes that so).
  bool normals = false;
};

/// Writes frame 0 of every object as one mesh: positions as stored (no TM
/// applied), triangles in object, group and triangle order; OBJ gets UV
/// layer 0 as `vt` (one per distinct UV) when the document has it. Floats
/// are written with 9 significant digits, enough to read back the identical
/// float. Returns InvalidInput when `options.normals` is asked and the
/// document does not meet its precondition (the message says what to run),
/// IoError when the file cannot be written.
Status write_mesh_file(const Document& doc, const std::string& path, Format format,
                       const MeshWriteOptions& options);

} // namespace aam
