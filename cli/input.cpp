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
  out.reader = "aamio AAM reader";
  return out;
}

namespace {

/// A mesh reader's message ("FILE:LINE:COL: expected X, found Y", "FILE:
/// byte N: ...", "FILE: ...") as a diagnostic of `severity`, its position
/// taken apart so that it prints as every other diagnostic does.
Diagnostic diagnostic(Severity severity, const std::string& path, const std::string& message) {
  Diagnostic d;
  d.severity = severity;
  d.file = path;
  std::string_view rest = message;
  if (rest.compare(0, path.size() + 1, path + ":") == 0) {
    rest.remove_prefix(path.size() + 1);
    // LINE:COL:
    uint32_t numbers[2] = {0, 0};
    size_t at = 0;
    int found = 0;
    for (; found < 2; ++found) {
      size_t digits = 0;
      uint64_t v = 0;
      while (at + digits < rest.size() && rest[at + digits] >= '0' && rest[at + digits] <= '9' && digits < 9)
        v = v * 10 + uint64_t(rest[at + digits++] - '0');
      if (digits == 0 || at + digits >= rest.size() || rest[at + digits] != ':') break;
      numbers[found] = static_cast<uint32_t>(v);
      at += digits + 1;
    }
    if (found == 2) {
      d.line = numbers[0];
      d.column = numbers[1];
      rest.remove_prefix(at);
    }
    while (!rest.empty() && rest.front() == ' ')
      rest.remove_prefix(1);
  }
  const size_t comma = rest.find(", found ");
  if (rest.compare(0, 9, "expected ") == 0 && comma != std::string_view::npos) {
    d.expected = std::string(rest.substr(9, comma - 9));
    d.found = std::string(rest.substr(comma + 8));
  } else {
    d.found = std::string(rest);
  }
  return d;
}

} // namespace

LoadedAam load_input(const std::string& path, const InputOptions& options) {
  std::error_code ec;
  std::optional<Format> format = fs::is_directory(path, ec) ? std::nullopt : sniff_file_format(path);
  // note: content that matches nothing (an empty or damaged file) goes to
  // the reader its extension names, which says precisely what is wrong
  // and where; only a file unknown by both is "none of them".
  if (!format) format = format_from_path(path);
  if (!format) {
    // Unreadable (or a directory, a FIFO): load_aam says why, exit 3.
    std::string why;
    if (fs::is_directory(path, ec) || !read_bytes(path, &why)) return load_aam(path, options.strict);
    LoadedAam out;
    out.path = path;
    Diagnostic d;
    d.file = path;
    d.expected = "a file aamopt reads (AAM, OBJ, PLY, OFF, STL, glTF)";
    d.found = "none of them (its first bytes match no known format)";
    out.diagnostics.push_back(std::move(d));
    out.exit_code = kExitInvalidInput;
    return out;
  }
  if (*format == Format::Aam) return load_aam(path, options.strict);

  LoadedAam out;
  out.path = path;
  out.format = *format;
  out.reader = std::string("aamio ") + format_name(*format) + " reader";
  MeshReadOptions read;
  read.lenient = options.lenient;
  MeshReadStats stats;
  Document doc;
  const Status s = read_mesh_file(path, *format, fs::path(path).stem().string(), &doc, read, &stats);
  for (const std::string& w : stats.warnings)
    out.diagnostics.push_back(diagnostic(Severity::Warning, path, w));
  if (stats.unused_vertices > 0) {
    Diagnostic d;
    d.severity = Severity::Note;
    d.file = path;
    d.found = fmt::format("{} vertices no face uses were left out", stats.unused_vertices);
    out.diagnostics.push_back(std::move(d));
  }
  if (stats.invalid_faces > 0)
    out.diagnostics.push_back(
        diagnostic(Severity::Warning, path,
                   fmt::format("--lenient: {} invalid face{} dropped; the first: {}", stats.invalid_faces,
                               stats.invalid_faces == 1 ? "" : "s", stats.first_invalid)));
  if (!s.ok()) {
    out.diagnostics.push_back(diagnostic(Severity::Error, path, s.message));
    out.exit_code = s.code == Status::Code::IoError ? kExitIoError : kExitInvalidInput;
    return out;
  }
  out.document = std::move(doc);
  out.embedded_files = std::move(stats.embedded_files);
  out.exit_code = kExitOk;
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
  d.found = fmt::format("texture file '{}' ({} {}) not found next to the file", printable(ref.file),
                        ref.material, ref.layer == 0 ? "Tx" : "TS");
  return d;
}

} // namespace aam::cli
