// Reading an AAM input for a subcommand: bytes, document, diagnostics, and
// the exit code that follows from them; plus whether the texture files the
// materials name exist next to the file.
#pragma once

#include <aam/aamio.h>
#include <aam/mesh_files.h>

#include <optional>
#include <string>
#include <vector>

namespace aam::cli {

struct LoadedAam {
  std::string path;
  Format format = Format::Aam;         ///< what the file is, from its content
  std::string reader;                  ///< which reader read it, for `info`: "aamio AAM reader (text)"
  std::optional<Document> document;    ///< set when the file parsed without errors
  std::vector<Diagnostic> diagnostics; ///< reader warnings, then the error if any
  int exit_code = 0;                   ///< kExitOk, kExitInvalidInput or kExitIoError
  /// glTF input: the images it embeds, named as the document's FN fields
  /// name them (convert writes them beside an AAM OUT).
  std::vector<GltfSideFile> embedded_files;
};

/// Reads and parses an AAM file (either encoding, whatever its extension).
/// An unreadable file gives kExitIoError and one position-less error
/// diagnostic; a parse error kExitInvalidInput. `strict` turns warnings into
/// errors (ReadOptions::strict).
LoadedAam load_aam(const std::string& path, bool strict);

/// What `--lenient` and `--strict` ask of load_input.
struct InputOptions {
  bool strict = false;  ///< AAM: warnings are errors
  bool lenient = false; ///< OBJ, PLY, OFF: invalid faces dropped and counted (a warning), not an error
};

/// Reads any input aamopt understands, by what its first bytes are (AAM,
/// OBJ, PLY, OFF, STL; sniff_file_format), whatever its extension: AAM with
/// libaamio's reader, the others with aamio::interop's (read_mesh_file, one
/// object named after the file's stem for PLY, OFF and STL). A file that is
/// none of them is invalid input (kExitInvalidInput, naming the formats);
/// one that cannot be read kExitIoError. The mesh readers' warnings
/// (lenient drops, material libraries that cannot be read, ...) become
/// warning diagnostics; their errors one error diagnostic.
LoadedAam load_input(const std::string& path, const InputOptions& options);

/// A texture the materials name, and whether it was found.
struct CheckedTexture {
  TextureRef ref;
  bool exists = false; ///< found next to the AAM file (aam::find_texture)
};

/// Every texture reference of the document (aam::texture_references: sub-
/// materials depth-first, primary before secondary), looked up in the
/// directory of `path`.
std::vector<CheckedTexture> check_textures(const Document& doc, const std::string& path);

/// The note for a texture that does not exist: `FILE:LINE:COL: note: ...`
/// at its FN: tag.
Diagnostic missing_texture_note(const std::string& path, const CheckedTexture& texture);

} // namespace aam::cli
