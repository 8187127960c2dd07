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
Status write_mesh_document(const Document& doc, const std::string& path, Format format, bool binary);

} // namespace aam::cli
