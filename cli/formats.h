// File formats aamopt reads and writes, chosen by the file's extension, and
// what each keeps of an AAM document.
#pragma once

#include <aam/document.h>

#include <optional>
#include <string>
#include <vector>

namespace aam::cli {

/// AAM is read and written by libaamio; the others through OpenMesh's IO.
enum class Format { Aam, Obj, Ply, Off, Stl };

/// The format named by the extension of `path` (case-insensitive: `.AAM`
/// is AAM), or nothing for an unknown or missing extension.
std::optional<Format> format_from_path(const std::string& path);

const char* format_name(Format format); ///< "AAM", "OBJ", "PLY", "OFF", "STL"

/// "an .aam, .obj, .ply, .off or .stl extension": for messages.
const char* known_extensions();

/// True when the format has a binary encoding aamopt can write (AAM, PLY, STL).
bool format_has_binary(Format format);

/// What a conversion from an AAM document to `format` drops, naming only
/// what `doc` actually has, e.g. {"2 materials", "smoothing groups"}.
/// Empty for AAM (nothing is lost) and when the document has nothing the
/// format lacks.
std::vector<std::string> conversion_losses(const Document& doc, Format format);

/// The paragraph of `aamopt convert --help` that says, per format, what is
/// kept and what is lost.
const char* formats_help();

} // namespace aam::cli
