// Which format a file's bytes are in (see sniff_format in aam/mesh_formats.h).
//
// note: the extension says what a file should be, its first bytes what it
// is: an OBJ named x.aam, or a .ply that is really STL, must reach the
// reader that understands it or a message that says what it is, never a
// parse error of another format's grammar.
#include <aam/mesh_formats.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace aam {

namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

/// The first word of the first line that is not blank and not a comment
/// (`#` lines), at most 32 bytes.
std::string_view first_word(std::string_view head) {
  size_t i = 0;
  while (i < head.size()) {
    while (i < head.size() && is_space(head[i]))
      ++i;
    if (i < head.size() && head[i] == '#') {
      while (i < head.size() && head[i] != '\n')
        ++i;
      continue;
    }
    break;
  }
  size_t j = i;
  while (j < head.size() && !is_space(head[j]) && j - i < 32)
    ++j;
  return head.substr(i, j - i);
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

} // namespace

std::optional<Format> sniff_format(std::string_view head, uint64_t file_size) {
  if (starts_with(head, "\xEF\xBB\xBF")) head.remove_prefix(3);
  // glb: the magic and container version 2 (little-endian).
  if (starts_with(head, std::string_view("glTF\x02\0\0\0", 8))) return Format::Glb;
  if (starts_with(head, "ply\n") || starts_with(head, "ply\r")) return Format::Ply;
  // Binary STL: an 80-byte header and a count that gives the file's size
  // exactly (checked before "solid", which binary headers often start with).
  if (head.size() >= 84) {
    uint32_t count = 0;
    std::memcpy(&count, head.data() + 80, 4);
    if (84 + 50 * uint64_t(count) == file_size) return Format::Stl;
  }
  // glTF JSON: an object whose first key is one of glTF's top-level
  // properties, or whose first bytes hold the required "asset" (no other
  // format here starts with `{`).
  if (size_t i = head.find_first_not_of(" \t\r\n"); i != std::string_view::npos && head[i] == '{') {
    if (head.find("\"asset\"") != std::string_view::npos) return Format::Gltf;
    const size_t q = head.find_first_not_of(" \t\r\n", i + 1);
    const size_t end = q == std::string_view::npos ? q : head.find('"', q + 1);
    if (end != std::string_view::npos && head[q] == '"') {
      const std::string_view key = head.substr(q + 1, end - q - 1);
      for (const char* k : {"accessors", "animations", "buffers", "bufferViews", "cameras", "extensions",
                            "extensionsUsed", "extensionsRequired", "extras", "images", "materials", "meshes",
                            "nodes", "samplers", "scene", "scenes", "skins", "textures"})
        if (key == k) return Format::Gltf;
    }
  }
  const std::string_view word = first_word(head);
  if (word == "BINARY" || word == "MATERIALS" || starts_with(word, "AAM_")) return Format::Aam;
  if (word == "solid") return Format::Stl;
  // OFF headers: [ST][C][N][4][n]OFF, optionally followed by counts.
  if (word.size() >= 3 && word.size() <= 8 && word.substr(word.size() - 3) == "OFF") {
    bool prefix = true;
    for (char c : word.substr(0, word.size() - 3))
      prefix = prefix && std::strchr("STCN4n", c) != nullptr;
    if (prefix) return Format::Off;
  }
  for (const char* tag : {"v", "vt", "vn", "vp", "f", "o", "g", "s", "l", "p", "mtllib", "usemtl"})
    if (word == tag) return Format::Obj;
  return std::nullopt;
}

std::optional<Format> sniff_file_format(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  std::optional<Format> format;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    char buf[4096];
    ssize_t n = 0;
    do
      n = ::read(fd, buf, sizeof buf);
    while (n < 0 && errno == EINTR);
    if (n >= 0) format = sniff_format(std::string_view(buf, static_cast<size_t>(n)), uint64_t(st.st_size));
  }
  ::close(fd);
  return format;
}

} // namespace aam
