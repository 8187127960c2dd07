// PLY (Stanford polygon file) -> Document, without OpenMesh: ASCII and both
// binary encodings, `face` polygons and `tristrips` (Stanford and Cyberware
// scans such as igea.ply, which OpenMesh cannot read), vertex texture
// coordinates. Every count the header claims is checked against the bytes
// that follow before anything is allocated for it.
#pragma once

#include "mesh_text.h"

#include <aam/diagnostics.h>
#include <aam/document.h>

#include <string>
#include <string_view>

namespace aam::interop {

/// Parses a PLY file held in memory into a document with one object named
/// `object_name`, as document_from_openmesh gives it for what OpenMesh reads
/// of an ordinary manifold file: header Mesh, no SmGEnabled, object id 0,
/// parent -1, MatID -1, one group 0, every smoothing mask 0, frame 0 only.
///
/// - Positions: every `vertex` in file order, used or not (x, y, z of any
///   scalar type; ASCII numbers are read directly as float).
/// - Faces: each `face` (`vertex_indices` or `vertex_index`, a list of an
///   integer type) as the fan (v0,v1,v2), (v0,v2,v3), ... (what OpenMesh's
///   TriMesh does with a polygon). A face with fewer than 3 corners or an
///   index out of range is invalid: an error, or with `options.lenient`
///   dropped and counted in `stats`. Fan triangles with a repeated vertex
///   are dropped (counted in `stats`).
/// - Strips: each list of a `tristrips` element (same property) holds strips
///   separated by -1 (or, for an unsigned entry type, its largest value);
///   triangle i of a strip is (s[i], s[i+1], s[i+2]), with the first two
///   swapped for odd i, and triangles with a repeated vertex are dropped, as
///   MeshLab decodes them. An entry out of range is an error, or with
///   `options.lenient` ends its strip there (counted as an invalid face).
/// - UV layer 0 when the vertices have one of u/s/texture_u/texcoord_u and
///   one of v/t/texture_v/texcoord_v (the first of each): one texture vertex
///   per distinct UV (exact bits) in order of first use, one TI per corner.
/// - Everything else (normals, colors, confidence, other elements, face
///   properties such as per-face `texcoord` lists) is skipped.
/// - Binary data after the last element is ignored (counted in `stats`);
///   anything but white space after the last element of an ASCII file is
///   an error, since it means the header's counts are wrong.
///
/// Returns success, or InvalidInput with one line: `FILE:LINE:COL: expected
/// X, found Y` for the header and ASCII data, `FILE: byte N: expected X,
/// found Y` for binary data, e.g. a count the rest of the file cannot hold,
/// a truncated file, an invalid face (naming face and corner, both counted
/// from 0 like the file's indices), a coordinate that is NaN or
/// infinite (naming the vertex), or no faces (naming the elements found).
/// Never throws: running out of memory gives IoError. `*doc` and `*stats`
/// are left unchanged on failure.
///
/// Must: doc is not null.
/// Can be null: stats.
/// Cost: one pass over `bytes`; memory for the document (no copy of the
/// input, no allocation per face), with UVs also a table per vertex and a
/// hash map of the distinct UVs while the texture vertices are built.
Status read_ply(std::string_view bytes, const std::string& file_name, const std::string& object_name,
                Document* doc, MeshReadStats* stats = nullptr, const MeshReadOptions& options = {});

} // namespace aam::interop
