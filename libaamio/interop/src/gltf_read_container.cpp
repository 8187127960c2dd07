// glTF reader, internal: the GLB container and the buffers.
//
// GLB (glTF 2.0 spec, "Binary glTF Layout"): a 12-byte header (magic
// "glTF", version 2, total length), then chunks of (length, type, bytes):
// the JSON chunk first, then optionally one BIN chunk. Every length is
// checked against the bytes actually present before anything is read.
#include "gltf_read_container.h"

#include <aam/aamio.h>

#include <cctype>
#include <cstdio>

namespace aam::gltf_read {

namespace {

constexpr uint32_t kMagic = 0x46546C67;     // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A; // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;  // "BIN\0"

uint32_t le32(const char* p) {
  const auto* u = reinterpret_cast<const unsigned char*>(p);
  return uint32_t(u[0]) | uint32_t(u[1]) << 8 | uint32_t(u[2]) << 16 | uint32_t(u[3]) << 24;
}

std::string byte(size_t offset) {
  return "byte " + std::to_string(offset);
}

Json parse_json(const Where& w, std::string_view text, size_t offset) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // e.byte counts from 1 at the character that failed.
    size_t at = offset + (e.byte > 0 ? e.byte - 1 : 0);
    std::string what = e.what();
    // nlohmann's text is "[json.exception.parse_error.101] parse error at
    // line 1, column 2: syntax error ... - <reason>"; keep the reason.
    size_t colon = what.find(": ", what.find("parse error"));
    std::string reason = colon != std::string::npos ? what.substr(colon + 2) : what;
    w.fail(byte(at) + ": expected JSON, found a syntax error (" + reason + ")");
  }
}

std::string directory_of(const std::string& path) {
  size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

} // namespace

bool decode_base64(std::string_view in, std::string* out) {
  out->clear();
  out->reserve(in.size() / 4 * 3 + 3);
  uint32_t acc = 0;
  int bits = 0;
  size_t i = 0;
  for (; i < in.size() && in[i] != '='; ++i) {
    char c = in[i];
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else
      return false;
    acc = (acc << 6) | uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out->push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  for (; i < in.size(); ++i)
    if (in[i] != '=') return false;
  return true;
}

bool decode_uri_path(std::string_view in, std::string* out) {
  out->clear();
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out->push_back(in[i]);
      continue;
    }
    if (i + 2 >= in.size() || !std::isxdigit(static_cast<unsigned char>(in[i + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(in[i + 2])))
      return false;
    out->push_back(static_cast<char>(std::stoi(std::string(in.substr(i + 1, 2)), nullptr, 16)));
    i += 2;
  }
  return true;
}

Container read_container(const Where& w, std::string_view bytes, const std::string& path) {
  Container c;
  std::string_view bin;
  bool has_bin = false;
  if (bytes.size() >= 4 && le32(bytes.data()) == kMagic) {
    if (bytes.size() < 12)
      w.fail(byte(bytes.size()) + ": expected a 12-byte GLB header, found the end of the file");
    uint32_t version = le32(bytes.data() + 4), length = le32(bytes.data() + 8);
    if (version != 2) w.fail(byte(4) + ": expected GLB version 2, found " + std::to_string(version));
    if (length != bytes.size())
      w.fail(byte(8) + ": expected the GLB length " + std::to_string(bytes.size()) +
             " (the file's size), found " + std::to_string(length));
    size_t at = 12;
    int chunk = 0;
    while (at < bytes.size()) {
      if (bytes.size() - at < 8)
        w.fail(byte(at) + ": expected an 8-byte chunk header, found " + std::to_string(bytes.size() - at) +
               " bytes");
      uint32_t clen = le32(bytes.data() + at), type = le32(bytes.data() + at + 4);
      if (clen > bytes.size() - at - 8)
        w.fail(byte(at) + ": expected a chunk length of at most " + std::to_string(bytes.size() - at - 8) +
               " (the bytes left), found " + std::to_string(clen));
      std::string_view data = bytes.substr(at + 8, clen);
      if (chunk == 0) {
        if (type != kChunkJson) w.fail(byte(at + 4) + ": expected the JSON chunk first, found another type");
        c.json = parse_json(w, data, at + 8);
        c.json_offset = at + 8;
      } else if (chunk == 1 && type == kChunkBin) {
        bin = data;
        has_bin = true;
      } else if (type == kChunkJson || type == kChunkBin) {
        w.fail(byte(at + 4) + ": expected at most one JSON and one BIN chunk, found another");
      } // other chunk types: ignored, as the spec says
      at += 8 + size_t(clen);
      ++chunk;
    }
    if (chunk == 0) w.fail(byte(12) + ": expected the JSON chunk, found the end of the file");
  } else {
    // Not GLB: must be JSON text (an optional UTF-8 BOM, then an object).
    size_t at = bytes.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    while (at < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[at])))
      ++at;
    if (at >= bytes.size() || bytes[at] != '{') {
      std::string found = "the end of the file";
      if (at < bytes.size()) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(bytes[at]));
        found = std::string("byte ") + hex;
      }
      w.fail(byte(at) + ": expected the GLB magic \"glTF\" or a JSON object, found " + found);
    }
    c.json = parse_json(w, bytes.substr(at), at);
  }
  if (!c.json.is_object()) w.expected("(root)", "a JSON object", describe(c.json));
  const Json* asset = object_member(w, c.json, "asset", "asset");
  if (!asset) w.expected("asset", "the asset object", "nothing");
  std::string version = string_member(w, *asset, "version", "asset.version", "");
  if (version.empty() || version[0] != '2')
    w.expected("asset.version", "\"2.x\"", version.empty() ? "nothing" : "\"" + version + "\"");

  const Json* buffers = array_member(w, c.json, "buffers", "buffers");
  size_t n = buffers ? buffers->size() : 0;
  c.buffers.resize(n);
  c.buffer_is_fallback.assign(n, false);
  for (size_t i = 0; i < n; ++i) {
    const Json& b = (*buffers)[i];
    const std::string p = "buffers[" + std::to_string(i) + "]";
    if (!b.is_object()) w.expected(p, "an object", describe(b));
    uint64_t length = required_uint(w, b, "byteLength", p + ".byteLength");
    const Json* uri = member(b, "uri");
    std::string data;
    if (!uri) {
      const Json* ext = member(b, "extensions");
      bool fallback = ext && member(*ext, "EXT_meshopt_compression");
      if (i == 0 && has_bin) {
        data = std::string(bin);
      } else if (fallback) {
        c.buffer_is_fallback[i] = true;
        continue; // no bytes: only meshopt-decoded views use it
      } else {
        w.fail(p + ": expected a uri or the GLB BIN chunk, found neither");
      }
    } else {
      if (!uri->is_string()) w.expected(p + ".uri", "a string", describe(*uri));
      const std::string& u = uri->get_ref<const std::string&>();
      if (u.compare(0, 5, "data:") == 0) {
        size_t comma = u.find(',');
        if (comma == std::string::npos || comma < 12 || u.compare(comma - 7, 7, ";base64") != 0)
          w.expected(p + ".uri", "a base64 data: URI", "\"" + u.substr(0, 40) + "\"");
        if (!decode_base64(std::string_view(u).substr(comma + 1), &data))
          w.expected(p + ".uri", "base64 data", "a character outside the base64 alphabet");
      } else {
        std::string rel;
        if (u.find("://") != std::string::npos || !decode_uri_path(u, &rel) || rel.empty() || rel[0] == '/')
          w.expected(p + ".uri", "a relative file name or a data: URI", "\"" + u + "\"");
        std::string error;
        std::optional<std::string> file = read_bytes(directory_of(path) + rel, &error);
        if (!file) w.fail(p + ".uri: cannot read \"" + rel + "\": " + error);
        data = std::move(*file);
      }
    }
    if (length > data.size())
      w.fail(p + ".byteLength: expected at most " + std::to_string(data.size()) +
             " (the bytes the buffer holds), found " + std::to_string(length));
    data.resize(static_cast<size_t>(length));
    c.buffers[i] = std::move(data);
  }
  return c;
}

} // namespace aam::gltf_read
