// glTF reader, internal: the container (.glb chunks or .gltf JSON) and the
// buffers it names (the GLB BIN chunk, data: URIs, files beside the input).
#pragma once

#include "gltf_read_json.h"

#include <string>
#include <string_view>
#include <vector>

namespace aam::gltf_read {

/// The parsed JSON and the bytes of every buffer, indexed like `buffers`.
struct Container {
  Json json;
  /// Byte offset of the JSON text in the file (20 in a .glb), for messages.
  size_t json_offset = 0;
  std::vector<std::string> buffers;
  /// A buffer with no bytes of its own: an EXT_meshopt_compression fallback
  /// buffer (no uri); its views must be decoded from their extension.
  std::vector<bool> buffer_is_fallback;
};

/// Reads a .glb (by its magic) or a .gltf. `path` is options.path: its
/// directory resolves external buffer URIs (regular files only).
Container read_container(const Where& w, std::string_view bytes, const std::string& path);

/// Decodes standard base64 (RFC 4648, padding optional); false on a
/// character outside the alphabet.
bool decode_base64(std::string_view in, std::string* out);

/// Decodes %XX escapes of a URI path; false on a malformed escape.
bool decode_uri_path(std::string_view in, std::string* out);

} // namespace aam::gltf_read
