// glTF reader, internal: EXT_meshopt_compression bufferViews.
#pragma once

#include "gltf_read_json.h"

#include <string>
#include <string_view>

namespace aam::gltf_read {

/// Decodes a bufferView's EXT_meshopt_compression object `ext` (at JSON
/// path `path`) whose compressed bytes are `source` (already range-checked)
/// into count * byteStride bytes: mode ATTRIBUTES (with filter NONE,
/// OCTAHEDRAL, QUATERNION or EXPONENTIAL), TRIANGLES or INDICES.
///
/// The decoded size is a count the file claims, so it is bounded first by
/// what the codecs can produce from `source`: at most 64 output bytes per
/// input byte (the vertex codec's best case: 2 header bits per 16-byte
/// group), an error beyond.
std::string decode_meshopt_view(const Where& w, const Json& ext, const std::string& path,
                                std::string_view source);

} // namespace aam::gltf_read
