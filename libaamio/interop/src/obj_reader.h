// Wavefront OBJ (and its MTL material libraries) -> Document, without
// OpenMesh: the scene is kept (objects, groups, materials, smoothing groups,
// UVs, normals), polygons are triangulated (fan when convex, ear clipping
// otherwise), and every index is checked against the lines read so far.
#pragma once

#include "mesh_text.h"

#include <aam/diagnostics.h>
#include <aam/document.h>

#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace aam::interop {

/// Reads the material library an OBJ's `mtllib` names (`name` as written
/// there). Returns its bytes, or nothing with `*error` set (why it cannot be
/// read); `*shown` gets the name messages use for it (its path).
using MaterialLibraryLoader = std::function<std::optional<std::string>(
    const std::string& name, std::string* shown, std::string* error)>;

/// Parses an OBJ file held in memory into a document, as read_mesh_file
/// describes for OBJ (aam/mesh_files.h): objects from `o` (the first, before
/// any `o`, named `object_name`), groups from `g` and `usemtl`, materials
/// from the libraries `load_library` gives, smoothing masks from `s`, UV
/// layer 0 from `vt`, Object::normals from `vn`.
///
/// Invalid faces (fewer than 3 corners, an index that is 0 or beyond the
/// lines read so far, corners of mixed forms) are errors, or with
/// `options.lenient` dropped and counted in `stats` (invalid_faces,
/// first_invalid). Skipped statements, unused vertices, unreadable
/// libraries and unknown materials are counted or warned about in `stats`.
///
/// Returns success, or InvalidInput with one line `FILE:LINE:COL: expected
/// X, found Y` (a malformed statement, an invalid face, a coordinate that is
/// NaN or infinite, naming the vertex by its OBJ index), or `FILE: no faces:
/// ...` (saying what the file had). Never throws: running out of memory
/// gives IoError. `*doc` and `*stats` are left unchanged on failure.
///
/// Must: doc is not null.
/// Can be null: stats; load_library (empty: every `mtllib` is a warning).
/// Cost: one pass over `bytes` and each library; memory for the document,
/// the `v`/`vt`/`vn` values and, until the objects are built, 40 bytes per
/// triangle (no copy of the input, no allocation per line but for names).
Status read_obj(std::string_view bytes, const std::string& file_name, const std::string& object_name,
                Document* doc, MeshReadStats* stats = nullptr, const MeshReadOptions& options = {},
                const MaterialLibraryLoader& load_library = {});

} // namespace aam::interop
