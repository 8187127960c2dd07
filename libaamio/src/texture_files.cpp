// Finding the texture files a material names (see find_texture in aamio.h).
//
// note: XVR runs on Windows and the exporters write whatever the artist's
// machine had (`C:\maps\Wood.JPG`, `..\tex\wood.jpg`), so names are matched
// without case, backslashes separate directories, and a name whose directory
// part does not resolve is also looked for as its bare file name next to the
// AAM file, where build scripts usually copy the textures.
#include <aam/aamio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace aam {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// `rel` (with '/' separators) under `dir`, matching each component without
/// case when the exact spelling does not exist; the path found, or nothing.
std::optional<fs::path> find_ignoring_case(const fs::path& dir, const std::string& rel) {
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
    if (!fs::is_directory(at, ec)) return std::nullopt;
    const std::string want = lower(part);
    bool found = false;
    // note: the first match in listing order; two files differing only in
    // case cannot both be what a Windows exporter meant.
    for (fs::directory_iterator it(at, ec), end; !ec && it != end; it.increment(ec)) {
      if (lower(it->path().filename().string()) == want) {
        at = it->path();
        found = true;
        break;
      }
    }
    if (!found) return std::nullopt;
  }
  if (!fs::is_regular_file(at, ec)) return std::nullopt;
  return at;
}

} // namespace

std::optional<std::string> find_texture(const std::string& directory, const std::string& name) {
  std::string rel = name;
  std::replace(rel.begin(), rel.end(), '\\', '/');
  const fs::path p(rel);
  const fs::path dir = directory.empty() ? fs::path(".") : fs::path(directory);
  std::error_code ec;
  if (p.is_absolute() && fs::is_regular_file(p, ec)) return p.string();
  // "C:/maps/x.jpg" and absolute paths from the artist's machine: look next
  // to the file for the bare name.
  const bool has_drive = rel.size() >= 2 && rel[1] == ':';
  if (!p.is_absolute() && !has_drive)
    if (std::optional<fs::path> found = find_ignoring_case(dir, rel)) return found->string();
  const size_t slash = rel.find_last_of('/');
  const std::string base = rel.substr(slash == std::string::npos ? 0 : slash + 1);
  if (base == rel) return std::nullopt;
  if (std::optional<fs::path> found = find_ignoring_case(dir, base)) return found->string();
  return std::nullopt;
}

} // namespace aam
