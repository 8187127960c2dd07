// aamio interop — the mesh file formats aamio reads and writes, chosen by a
// file's extension, and what each keeps of an AAM document.
#pragma once

#include <aam/document.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace aam {

/// AAM is read and written by libaamio itself; the others by
/// aamio::interop (mesh_files.h; glTF: gltf.h). Glb is binary glTF 2.0,
/// Gltf its JSON form (here with the buffer inside, as a data: URI).
enum class Format { Aam, Obj, Ply, Off, Stl, Glb, Gltf };

/// The format named by the extension of `path` (case-insensitive: `.AAM`
/// is AAM), or nothing for an unknown or missing extension.
std::optional<Format> format_from_path(const std::string& path);

const char* format_name(Format format); ///< "AAM", "OBJ", "PLY", "OFF", "STL", "glTF binary", "glTF"
const char* format_key(Format format);  ///< "aam", "obj", "ply", "off", "stl", "glb", "gltf" (JSON reports)

/// The format a file is in, from its first bytes `head` (4 KB are plenty)
/// and its size: AAM (BINARY, an AAM_* header or MATERIALS first), PLY
/// (`ply`), OFF (`[ST][C][N][4][n]OFF`), STL (binary: an 80-byte header and
/// a triangle count that gives the size exactly; else `solid`), glb (the
/// magic `glTF`), glTF JSON (a JSON object, `{`, with an `"asset"` key in
/// its first bytes), OBJ (a
/// first statement such as `v`, `f`, `o`, `mtllib`); comments (`#`) and
/// blank lines before it are skipped. Nothing when it looks like none.
std::optional<Format> sniff_format(std::string_view head, uint64_t file_size);

/// sniff_format of the file at `path` (its first 4 KB and its size); nothing
/// also when it cannot be read (the reader then says why).
std::optional<Format> sniff_file_format(const std::string& path);

/// "an .aam, .obj, .ply, .off, .stl, .glb or .gltf extension (any case)": for messages.
const char* known_extensions();

/// True when the format has a binary encoding that can be written (AAM, PLY, STL).
/// (glTF's two encodings are two formats, by extension: .glb and .gltf.)
bool format_has_binary(Format format);

/// True when the format can store normals (OBJ per corner, PLY and glTF per vertex).
bool format_has_normals(Format format);

/// What writing `doc` as `format` drops, naming only what `doc` actually
/// has, e.g. {"2 materials", "smoothing groups"}. Empty for AAM (nothing is
/// lost) and when the document has nothing the format lacks.
std::vector<std::string> conversion_losses(const Document& doc, Format format);

} // namespace aam
