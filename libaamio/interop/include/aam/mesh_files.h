// aamio interop — reading and writing OBJ, PLY, OFF, STL and glTF files as
// AAM documents (AAM itself: aamio.h; glTF's own API: gltf.h).
//
// Readers give a document (OBJ: its objects, groups and materials; the
// others one object named after the caller's choice); writers take frame 0
// of every object as one mesh. Every output goes through a temporary file
// renamed into place (write_bytes_atomic). Nothing is printed: OpenMesh's
// own log streams (its writers talk) are turned off by silence_openmesh(),
// which a program calls once.
#pragma once

#include <aam/diagnostics.h>
#include <aam/document.h>
#include <aam/gltf.h>
#include <aam/mesh_formats.h>

#include <cstddef>
#include <string>
#include <vector>

namespace aam {

/// How read_mesh_file treats faces it cannot use.
struct MeshReadOptions {
  /// false (default): an invalid face is an error, `FILE:LINE:COL: expected
  /// X, found Y`, and nothing is read. true: an invalid face is dropped and
  /// counted in MeshReadStats::invalid_faces, the first one's message kept
  /// in MeshReadStats::first_invalid, and reading goes on; a caller says so
  /// (the CLI prints a warning), so the loss is never silent.
  ///
  /// Invalid faces: a face with fewer than 3 corners; an index that is 0 or
  /// outside its list (OBJ: a `v`, `vt` or `vn` index beyond the lines read
  /// so far, or a negative one reaching before the first; PLY and OFF: a
  /// vertex index outside 0..count-1, and in a PLY `tristrips` list an
  /// entry that is neither a vertex nor -1, which ends the strip there);
  /// OBJ corners of mixed forms in one face (`1/1 2//2`). Everything else
  /// that is malformed (text where a number must be, a truncated file, a
  /// count the file cannot hold, NaN or infinite coordinates) is an error
  /// even in lenient mode: it means the file is broken, not one face.
  bool lenient = false;
};

/// What a reader skipped, dropped or could not use while reading a file it
/// accepted, for callers that want to say so (the readers never print).
struct MeshReadStats {
  /// Face records read (OBJ `f`/`fo`, PLY `face`, OFF faces, STL facets),
  /// invalid ones included.
  size_t faces = 0;
  size_t strips = 0;        ///< PLY `tristrips` lists read
  size_t invalid_faces = 0; ///< lenient mode: invalid faces dropped (see MeshReadOptions::lenient)
  /// Lenient mode: the error the first invalid face would have been
  /// ("FILE:LINE:COL: expected X, found Y", "FILE: byte N: ..." in binary
  /// PLY); empty when there was none.
  std::string first_invalid;
  /// Triangles with a repeated vertex (from polygons, strips, STL facets
  /// whose corners are equal points): dropped.
  size_t degenerate_triangles = 0;
  size_t trailing_bytes = 0;  ///< binary PLY: bytes after the last element, ignored
  size_t lines = 0;           ///< OBJ `l` (polyline) records: skipped
  size_t points = 0;          ///< OBJ `p` (point) records: skipped
  size_t unused_vertices = 0; ///< OBJ `v` lines no face uses: in no object's V_List
  /// glTF: the images the file embeds (a bufferView or a data: URI), under
  /// the file names the document's FN fields now give them, for the caller
  /// to write beside its output.
  std::vector<GltfSideFile> embedded_files;
  /// OBJ lines of other kinds skipped (see read_mesh_file); the first of
  /// each kind is named in `warnings`.
  size_t other_statements = 0;
  /// One line each, "FILE:LINE:COL: ..." where there is a place: material
  /// libraries that cannot be read, materials no library defines, .mtl
  /// values not understood, the first skipped OBJ statement of each kind.
  /// At most kMaxWarnings, then one line saying how many more there were.
  std::vector<std::string> warnings;

  static constexpr size_t kMaxWarnings = 32;
};

/// Reads a mesh file (OBJ, PLY, OFF or STL; `format` must not be Aam) into
/// a document, with aamio's own readers: the file is read whole with
/// read_bytes (a FIFO, a device or a directory is refused at once, for an
/// OBJ's material libraries too), every count is checked against what the
/// rest of the file can hold before anything is allocated for it, and a
/// short file is an error with its location.
///
/// PLY, OFF and STL give one object named `object_name`, no material (MatID
/// -1), one group (id 0), smoothing masks 0 and no SmGEnabled (these formats
/// carry no 3ds Max smoothing groups, so the masks are not significant and
/// the normals filter uses its crease angle). PLY polygons become triangle
/// fans from their first corner; PLY triangle strips (`tristrips`, -1
/// restarts) are decoded with alternating winding; PLY/OFF vertex texture
/// coordinates become UV layer 0. Every PLY/OFF vertex is kept, used or not.
///
/// STL, binary or ASCII: a file whose size is 84 + 50 x the count at byte 80
/// is binary, even when its header starts with "solid" (as some exporters
/// write); otherwise a file starting with "solid" is ASCII (`solid NAME`,
/// `facet normal nx ny nz`, `outer loop`, three `vertex x y z`, `endloop`,
/// `endfacet`, ..., `endsolid`; several solids go into the one object;
/// keywords in any case), and anything else is an error naming both sizes.
/// Corners are merged into vertices by exact value in order of first
/// appearance, 0.0 and -0.0 being one value, as OpenMesh's STL reader merged
/// them (it also merged coordinates closer than FLT_MIN, i.e. denormals with
/// zero, losing them; here a denormal is its own value); facets whose
/// corners merge into fewer than 3 vertices are dropped (counted in stats).
/// Facet normals are ignored (AAM has none; the normals filter computes
/// them), and may be NaN.
///
/// OBJ keeps the scene:
/// - `v x y z [w] [r g b]`, `vt u [v [w]]` (v = 0 when absent), `vn x y
///   z`; the extras (w, colors) are ignored. Comments (`#` starting a
///   token), a trailing `\` continuing a line, CR LF and tabs are read.
/// - `f`/`fo` with corners `v`, `v/vt`, `v//vn` or `v/vt/vn`, all of one
///   form within a face. Indices count from 1; a negative one counts back
///   from the last line of its kind read so far (-1 = the last). A
///   reference to a line not yet read (a forward reference) is out of
///   range, as in most OBJ readers.
/// - Polygons: a convex one (in the plane of its Newell normal) becomes the
///   fan (c0,c1,c2), (c0,c2,c3), ... from its first corner, as OpenMesh and
///   the PLY/OFF readers do; a concave one is ear-clipped in that plane
///   (deterministic; each triangle keeps the winding of the polygon), and a
///   degenerate or self-intersecting one, where ear clipping finds no ear,
///   gets the fan for what is left. Each triangle corner keeps its UV and
///   normal. Triangles with a repeated vertex are dropped (counted).
/// - `o NAME` starts a new object named NAME (the rest of the line); faces
///   before any `o` go to an object named `object_name` (the file's stem,
///   for the CLI), as does an `o` without a name. Objects get ids 0, 1, ...
///   in file order, parent -1; an object without triangles is not kept.
///   Positions are global in OBJ; each object's V_List holds the vertices
///   its faces use, in file order (so a single-object file keeps the order
///   of its `v` lines), and `v` lines no face uses are dropped (counted in
///   stats.unused_vertices).
/// - UVs: an object any of whose faces has `vt` gets a TV_List of its
///   distinct UVs (exact bits) in order of first use and one TI stream per
///   triangle; the corners of its faces without `vt` get UV (0, 0).
/// - Normals: when every face of an object has `vn`, its Object::normals
///   (the `vn` it uses, in order of first use) and Group::normal_indices
///   are set (AAM files do not store them; exports use them); else none.
/// - `g` and `usemtl` start a new group; consecutive faces of an object
///   with one material and one `g` form one group.
/// - `s N` gives the following faces the smoothing mask 1 << ((N - 1) % 32)
///   (`s on` is `s 1`), `s 0` and `s off` mask 0 (also the mask of faces
///   before any `s`). A file with any `s` line gets SmGEnabled; one
///   without has masks 0 and no SmGEnabled, as the other formats.
/// - `mtllib FILE...` (relative to the OBJ's directory, matched as
///   find_texture matches names; the whole rest of the line when it names
///   a file, else each name on it; each read once, at most 64) and `usemtl
///   NAME` give materials, Class Standard: `newmtl` -> Name, `Kd` -> Di,
///   `Ka` -> Am, `Ks` -> Sp (`Kx r` alone is gray), `d` -> Tr = 1 - d, `Tr`
///   -> Tr (the last of the two wins), `Ns` -> Sh = Ns / 1000 clamped to
///   0..1 (MTL's exponent range 0..1000 onto AAM's 0..1, which is what
///   Blender's exporters write for both; 3ds Max's OBJ exporter writes its
///   0..100 glossiness as Ns, which thus comes out 10x lower than its AAM
///   exporter would write it), `map_Kd [options] FILE` -> Tx Y with FN FILE
///   as written (options such as `-s u v w` skipped), else Tx N; TS N. What
///   a material does not set gets OpenGL's defaults: Am 0.2, Di 0.8, Sp 0,
///   Tr 0, Sh 0. A library that cannot be read, a value not understood and
///   a `usemtl` naming no defined material are warnings (stats), never
///   errors; the first definition of a name wins.
/// - An object whose faces use one material has MatID = that material,
///   group ids = MatID (as exporters write single materials). One whose
///   faces use several gets a Class Multi material (named "Multi: " and
///   the sub-materials' names) whose sub-materials are those materials in
///   order of first use, and group ids selecting them; its faces without a
///   material (before any `usemtl`, or naming an unknown one) use a
///   sub-material "default" with the defaults above. An object with no
///   material at all has MatID -1 and group ids 0. Only materials some
///   object uses are kept, in order of first use; objects with the same
///   sub-materials share one Multi material.
/// - `l` and `p` are skipped and counted; free-form geometry (`vp`,
///   `cstype`, `curv`, `surf`, ...), display attributes (`lod`, `bevel`,
///   `usemap`, ...) and unknown keywords are skipped and counted in
///   stats.other_statements, each kind's first one named in warnings.
///
/// The document passes check_document and writes and reads back equal
/// through AAM. For an OBJ with only v, vt and f (and a PLY, OFF or STL),
/// it equals what the OpenMesh readers gave through document_from_openmesh
/// for manifold input whose vertices are all used.
///
/// Returns IoError when the file (not a material library) cannot be read or
/// is not a regular file, or memory runs out; Unsupported for binary OFF,
/// 4OFF and nOFF (and for Format::Aam); InvalidInput with `FILE:LINE:COL: expected X, found Y`
/// (`FILE: byte N: ...` for binary data) when it is not valid, has no faces,
/// or a coordinate is not a finite number. `*doc` and `*stats` are left
/// unchanged on failure.
/// Must: doc is not null.
/// Can be null: stats.
/// Cost: the file in memory, one pass over it, memory for the document
/// and, for OBJ, its triangles' corners until the objects are built.
Status read_mesh_file(const std::string& path, Format format, const std::string& object_name, Document* doc,
                      const MeshReadOptions& options = {}, MeshReadStats* stats = nullptr);

/// Turns off OpenMesh's log, info and error streams (process-wide): its
/// writers (and its readers, which read_mesh_file no longer uses) talk on
/// stderr, which would break a program's one-line messages. A program
/// calls it once, before reading or writing.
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
  /// glTF (.glb, .gltf): compression, quantization bits, fallback,
  /// generator version (`binary` follows the format); see gltf.h.
  GltfWriteOptions gltf;
  /// glTF with Draco: also one .drc per object in this directory (written
  /// with the output, all or none); empty: none.
  std::string drc_directory;
  /// glTF: what the writer left out (textures it could not embed), one line
  /// each, added here when not null.
  std::vector<std::string>* notes = nullptr;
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
