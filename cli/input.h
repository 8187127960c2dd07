// Reading an AAM input for a subcommand: bytes, document, diagnostics, and
// the exit code that follows from them; plus the texture files the
// materials name and whether they exist next to the file.
#pragma once

#include <aam/aamio.h>

#include <optional>
#include <string>
#include <vector>

namespace aam::cli {

struct LoadedAam {
  std::string path;
  std::string bytes;                   ///< the file as read (empty on an I/O failure)
  std::optional<Document> document;    ///< set when the file parsed without errors
  std::vector<Diagnostic> diagnostics; ///< reader warnings, then the error if any
  int exit_code = 0;                   ///< kExitOk, kExitInvalidInput or kExitIoError
};

/// Reads and parses an AAM file (either encoding, whatever its extension).
/// An unreadable file gives kExitIoError and one position-less error
/// diagnostic; a parse error kExitInvalidInput. `strict` turns warnings into
/// errors (ReadOptions::strict).
LoadedAam load_aam(const std::string& path, bool strict);

/// A texture file named by a material (`FN:` of a `Tx:` or `TS:` block).
struct TextureRef {
  std::string file;     ///< as written after FN:
  std::string material; ///< "Mat# 0", "Mat# 0 Sub 2", ...
  int layer = 0;        ///< 0 = primary (Tx), 1 = secondary (TS)
  bool exists = false;  ///< found next to the AAM file (see find_texture)
  uint32_t line = 0;    ///< position of the FN: tag in the file, 0 when unknown
  uint32_t column = 0;
};

/// Every texture reference of the document's materials (sub-materials
/// depth-first, primary before secondary), with its existence checked in the
/// directory of `path` and its `FN:` line located in `bytes`.
std::vector<TextureRef> texture_references(const Document& doc, const std::string& bytes,
                                           const std::string& path);

/// The note for a texture that does not exist: `FILE:LINE:COL: note: ...`.
Diagnostic missing_texture_note(const std::string& path, const TextureRef& ref);

/// Whether a texture named `name` exists relative to `dir`. XVR runs on
/// Windows, so names compare without case (`TEXTURE.BMP` finds
/// `texture.bmp`) and backslashes separate directories; a name with a
/// directory part that does not resolve is also looked for as its bare file
/// name next to the AAM file.
bool find_texture(const std::string& dir, const std::string& name);

} // namespace aam::cli
