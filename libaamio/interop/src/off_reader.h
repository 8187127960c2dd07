// OFF (Object File Format, Geomview / Princeton) -> Document, without
// OpenMesh: ASCII OFF with its optional parts (texture coordinates, colors,
// normals), comments and the usual layouts of the counts. Every count is
// checked against the bytes that follow before anything is allocated for it.
#pragma once

#include "mesh_text.h"

#include <aam/diagnostics.h>
#include <aam/document.h>

#include <string>
#include <string_view>

namespace aam::interop {

/// Parses an ASCII OFF file held in memory into a document with one object
/// named `object_name`, as document_from_openmesh gives it for what OpenMesh
/// reads of an ordinary manifold file: header Mesh, no SmGEnabled, object
/// id 0, parent -1, MatID -1, one group 0, every smoothing mask 0, frame 0.
///
/// - Header: `[ST][C][N]OFF`, after any blank or `#` comment lines; the
///   counts `vertices faces [edges]` follow on the same line or a later one
///   (the edge count is optional and ignored). A `#` starting a token starts
///   a comment, anywhere (one right after a number is part of it: `1.#IND`
///   is no number).
/// - Vertices: `x y z [nx ny nz] [color] [s t]`, one per line; everything
///   after the values the header announces is ignored up to the line end
///   (colors, or data OpenMesh ignores too). With `ST` and `C` the texture
///   coordinates are the last two numbers of the line, after a color of any
///   length.
/// - Faces: `n i0 ... i(n-1) [color]`, triangulated as the fan (i0,i1,i2),
///   (i0,i2,i3), ...; the rest of the line (a color) is ignored. A face with
///   fewer than 3 corners or an index out of range is invalid: an error, or
///   with `options.lenient` dropped and counted in `stats` (its indices
///   still read as integers). Fan triangles with a repeated vertex are
///   dropped (counted in `stats`).
/// - Positions: every vertex in file order, used or not. UV layer 0 with
///   `ST`: one texture vertex per distinct UV (exact bits) in order of first
///   use, one TI per corner.
/// - Anything but white space and comments after the last face is an error
///   (the header's counts are then wrong).
///
/// Returns success; InvalidInput with one line `FILE:LINE:COL: expected X,
/// found Y` (a count the rest of the file cannot hold, a truncated file, an
/// invalid face naming face and corner, both counted from 0 like the file's
/// indices, a NaN or infinite coordinate naming the vertex), or
/// `FILE: no faces: ...`; Unsupported for binary OFF (`OFF BINARY`) and for
/// 4OFF / nOFF (vertex dimensions other than 3). Never throws: running out
/// of memory gives IoError. `*doc` and `*stats` are left unchanged on
/// failure.
///
/// Must: doc is not null.
/// Can be null: stats.
/// Cost: one pass over `bytes`; memory for the document (no copy of the
/// input, no allocation per face), with UVs also a table per vertex and a
/// hash map of the distinct UVs while the texture vertices are built.
Status read_off(std::string_view bytes, const std::string& file_name, const std::string& object_name,
                Document* doc, MeshReadStats* stats = nullptr, const MeshReadOptions& options = {});

} // namespace aam::interop
