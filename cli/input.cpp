// Loading AAM inputs and checking the textures they name (see input.h).
#include "input.h"

#include "exit_codes.h"
#include "text.h"

#include <fmt/format.h>

#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace aam::cli {

LoadedAam load_aam(const std::string& path, bool strict) {
  LoadedAam out;
  out.path = path;
  std::string why;
  std::error_code ec;
  std::optional<std::string> bytes;
  if (fs::is_directory(path, ec))
    why = "is a directory";
  else if (!(bytes = read_bytes(path, &why)))
    why = "cannot read the file: " + why;
  if (!bytes) {
    Diagnostic d;
    d.file = path;
    d.found = why;
    out.diagnostics.push_back(std::move(d));
    out.exit_code = kExitIoError;
    return out;
  }
  ReadOptions options;
  options.file_name = path;
  options.strict = strict;
  ReadResult result = read_memory(*bytes, options);
  out.document = std::move(result.document);
  out.diagnostics = std::move(result.diagnostics);
  out.exit_code = out.document ? kExitOk : kExitInvalidInput;
  return out;
}

std::vector<CheckedTexture> check_textures(const Document& doc, const std::string& path) {
  std::vector<CheckedTexture> out;
  const std::vector<TextureRef> refs = texture_references(doc);
  if (refs.empty()) return out;
  const std::string dir = fs::path(path).parent_path().string();
  for (const TextureRef& ref : refs)
    out.push_back({ref, find_texture(dir, ref.file).has_value()});
  return out;
}

Diagnostic missing_texture_note(const std::string& path, const CheckedTexture& texture) {
  const TextureRef& ref = texture.ref;
  Diagnostic d;
  d.severity = Severity::Note;
  d.file = path;
  d.line = ref.position.line;
  d.column = ref.position.column;
  d.offset = ref.position.offset;
  d.found = fmt::format("texture file '{}' ({} {}) not found next to the file", printable(ref.file), ref.material,
                        ref.layer == 0 ? "Tx" : "TS");
  return d;
}

} // namespace aam::cli
