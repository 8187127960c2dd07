// The OBJ writer: frame 0 of every object as one mesh (see write_mesh_file).
#pragma once

#include <aam/document.h>

#include <string>

namespace aam::interop {

/// The text of an OBJ file: `v` per position (objects end to end), `vt` per
/// distinct UV of layer 0 in order of first use (when the document has that
/// layer), with `normals` a `vn` per distinct normal in order of first use,
/// and `f` per triangle in object, group and triangle order: `f v/vt/vn`,
/// `f v//vn`, `f v/vt` or `f v`. Must: with `normals`, every group with
/// triangles has normal_indices.
std::string obj_text(const Document& doc, bool normals);

} // namespace aam::interop
