// Loading AAM inputs and checking the textures they name (see input.h).
#include "input.h"

#include "exit_codes.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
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
  out.bytes = std::move(*bytes);
  ReadOptions options;
  options.file_name = path;
  options.strict = strict;
  ReadResult result = read_memory(out.bytes, options);
  out.document = std::move(result.document);
  out.diagnostics = std::move(result.diagnostics);
  out.exit_code = out.document ? kExitOk : kExitInvalidInput;
  return out;
}

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// `rel` (with '/' separators) under `dir`, matching each component without
/// case when the exact spelling does not exist.
bool exists_ignoring_case(const fs::path& dir, const std::string& rel) {
  fs::path at = dir;
  size_t start = 0;
  std::error_code ec;
  while (start <= rel.size()) {
    size_t slash = rel.find('/', start);
    std::string part = rel.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    start = slash == std::string::npos ? rel.size() + 1 : slash + 1;
    if (part.empty() || part == ".") continue;
    if (fs::exists(at / part, ec)) {
      at /= part;
      continue;
    }
    if (!fs::is_directory(at, ec)) return false;
    std::string want = lower(part);
    bool found = false;
    for (fs::directory_iterator it(at, ec), end; !ec && it != end; it.increment(ec)) {
      if (lower(it->path().filename().string()) == want) {
        at = it->path();
        found = true;
        break;
      }
    }
    if (!found) return false;
  }
  return fs::is_regular_file(at, ec);
}

struct FnLine {
  std::string name;
  uint32_t line, column;
  bool used = false;
};

/// Every line whose first token is `FN:`, with the rest of the line as the
/// reader takes it. Lines are counted as the reader counts them (binary
/// files: LF only).
std::vector<FnLine> fn_lines(const std::string& bytes, bool lf_only) {
  std::vector<FnLine> out;
  uint32_t line = 1;
  size_t i = 0, n = bytes.size();
  while (i < n) {
    size_t start = i;
    while (i < n && bytes[i] != '\n' && (lf_only || bytes[i] != '\r'))
      ++i;
    size_t end = i;
    size_t p = start;
    while (p < end && (bytes[p] == ' ' || bytes[p] == '\t'))
      ++p;
    if (end - p >= 3 && bytes.compare(p, 3, "FN:") == 0) {
      size_t q = p + 3;
      while (q < end && (bytes[q] == ' ' || bytes[q] == '\t'))
        ++q;
      size_t e = end;
      while (e > q && (bytes[e - 1] == ' ' || bytes[e - 1] == '\t' || bytes[e - 1] == '\r'))
        --e;
      out.push_back({bytes.substr(q, e - q), line, static_cast<uint32_t>(p - start + 1)});
    }
    if (i < n) {
      if (bytes[i] == '\r' && i + 1 < n && bytes[i + 1] == '\n') ++i;
      ++i;
      ++line;
    }
  }
  return out;
}

void collect(const std::vector<Material>& materials, const std::string& prefix, bool top,
             std::vector<TextureRef>& out) {
  for (const Material& m : materials) {
    std::string label = top ? fmt::format("Mat# {}", m.id) : fmt::format("{} Sub {}", prefix, m.id);
    const TextureSlot* slots[2] = {&m.primary, &m.secondary};
    for (int layer = 0; layer < 2; ++layer) {
      const TextureSlot& slot = *slots[layer];
      if (slot.flag == Flag::Yes && slot.texture.file && !slot.texture.file->empty())
        out.push_back({*slot.texture.file, label, layer, false, 0, 0});
    }
    if (m.sub_materials) collect(*m.sub_materials, label, false, out);
  }
}

} // namespace

bool find_texture(const std::string& dir, const std::string& name) {
  std::string rel = name;
  std::replace(rel.begin(), rel.end(), '\\', '/');
  fs::path p(rel);
  std::error_code ec;
  if (p.is_absolute() && fs::is_regular_file(p, ec)) return true;
  // "C:/maps/x.jpg" and absolute paths from the artist's machine: look next
  // to the file for the bare name.
  bool has_drive = rel.size() >= 2 && rel[1] == ':';
  if (!p.is_absolute() && !has_drive && exists_ignoring_case(dir, rel)) return true;
  std::string base = rel.substr(rel.find_last_of('/') == std::string::npos ? 0 : rel.find_last_of('/') + 1);
  return base != rel && exists_ignoring_case(dir, base);
}

std::vector<TextureRef> texture_references(const Document& doc, const std::string& bytes,
                                           const std::string& path) {
  std::vector<TextureRef> refs;
  collect(doc.materials, "", true, refs);
  if (refs.empty()) return refs;
  fs::path parent = fs::path(path).parent_path();
  std::string dir = parent.empty() ? "." : parent.string();
  std::vector<FnLine> lines = fn_lines(bytes, doc.encoding == Encoding::Binary);
  for (TextureRef& ref : refs) {
    ref.exists = find_texture(dir, ref.file);
    // The first unused FN: line with this name: the file order of textures
    // with equal names does not matter, they are all missing or all present.
    for (FnLine& l : lines) {
      if (!l.used && l.name == ref.file) {
        l.used = true;
        ref.line = l.line;
        ref.column = l.column;
        break;
      }
    }
  }
  return refs;
}

Diagnostic missing_texture_note(const std::string& path, const TextureRef& ref) {
  Diagnostic d;
  d.severity = Severity::Note;
  d.file = path;
  d.line = ref.line;
  d.column = ref.column;
  d.found = fmt::format("texture file '{}' ({} {}) not found next to the file", ref.file, ref.material,
                        ref.layer == 0 ? "Tx" : "TS");
  return d;
}

} // namespace aam::cli
