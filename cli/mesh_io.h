// OBJ, PLY, OFF and STL through OpenMesh's IO and the aamio bridge.
#pragma once

#include "formats.h"

#include <aam/aamio.h>

#include <string>

namespace aam::cli {

/// Turns off OpenMesh's log, info and error streams: its readers and
/// writers talk on stderr, which would break aamopt's one-line messages.
void silence_openmesh();

/// Reads a mesh file into a document with one object named `object_name`
/// (document_from_openmesh). Polygons are triangulated by OpenMesh; OBJ `vt`
/// and PLY/OFF vertex texture coordinates become UV layer 0.
/// Status: IoError when the file cannot be opened, InvalidInput when
/// OpenMesh's reader rejects it.
Status read_mesh_document(const std::string& path, Format format, const std::string& object_name,
                          Document* doc);

/// Writes frame 0 of every object as one mesh (scene_to_openmesh) through a
/// temporary file renamed into place (write_bytes_atomic). OBJ gets UV layer
/// 0 as `vt` when the document has it; `binary` applies to PLY and STL.
/// Floats are written with 9 significant digits, enough to read back the
/// identical float.
///
/// With `normals` (OBJ and PLY only; ignored for OFF and STL): the render
/// normals, Object::normals where every group has them, else computed by
/// the normals filter with its defaults (smoothing groups, or the 45-degree
/// crease angle without SmGEnabled) on a copy. OBJ gets them per corner:
/// one `vn` per distinct normal and `f v/vt/vn` (or `f v//vn`), positions
/// unchanged. PLY stores normals per vertex only, so the vertices are first
/// split by normal (the split filter without UVs): one PLY vertex per
/// distinct (position, normal), with `nx ny nz`.
Status write_mesh_document(const Document& doc, const std::string& path, Format format, bool binary,
                           bool normals = true);

} // namespace aam::cli
