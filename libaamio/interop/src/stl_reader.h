// STL (stereolithography) -> Document, without OpenMesh: binary and ASCII,
// told apart by the binary size rule first, so that a binary file whose
// header starts with "solid" is still read as binary.
#pragma once

#include "mesh_text.h"

#include <aam/diagnostics.h>
#include <aam/document.h>

#include <string>
#include <string_view>

namespace aam::interop {

/// Parses an STL file held in memory into a document with one object named
/// `object_name`, as document_from_openmesh gives it for what OpenMesh's STL
/// reader reads: header Mesh, no SmGEnabled, object id 0, parent -1, MatID
/// -1, one group 0, every smoothing mask 0, no UVs.
///
/// - Binary when the size is exactly 84 + 50 x the little-endian count at
///   byte 80 (whatever the header says); ASCII when it is not and the file
///   starts with `solid`; anything else is an error naming both readings.
/// - ASCII: `solid [name]`, facets `facet normal nx ny nz` / `outer loop` /
///   `vertex x y z` x 3 / `endloop` / `endfacet`, `endsolid [name]`; more
///   solids may follow (all go into the one object). Keywords in any case,
///   any white space between tokens.
/// - Positions: the corners merged by exact value (0.0 and -0.0 are one
///   value, as in OpenMesh's reader), in order of first appearance; a
///   facet whose corners merge into fewer than 3 vertices is dropped
///   (counted in stats.degenerate_triangles). Facet normals are read but
///   ignored (and may be NaN); the 2 attribute bytes of binary facets too.
///
/// `options` has nothing to apply to (STL has no indices, so no invalid
/// faces). Returns success, or InvalidInput with one line: `FILE: byte N:
/// expected X, found Y` for binary data, `FILE:LINE:COL: expected X, found
/// Y` for ASCII (with a note when a binary reading was ruled out by the
/// size), e.g. a coordinate that is NaN or infinite (naming facet and
/// vertex, both from 0), a truncated file, or `FILE: no faces: ...`. Never
/// throws: running out of memory gives IoError. `*doc` and `*stats` are left
/// unchanged on failure.
///
/// Must: doc is not null.
/// Can be null: stats.
/// Cost: one pass over `bytes`; memory for the document and a hash map of
/// the distinct positions.
Status read_stl(std::string_view bytes, const std::string& file_name, const std::string& object_name,
                Document* doc, MeshReadStats* stats = nullptr, const MeshReadOptions& options = {});

} // namespace aam::interop
