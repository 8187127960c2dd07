// glTF reader, internal: KHR_draco_mesh_compression primitives.
#pragma once

#include "gltf_read_accessors.h"

#include <map>
#include <string>
#include <vector>

namespace aam::gltf_read {

/// A decoded Draco primitive: triangle indices and, per glTF attribute name
/// listed in the extension, `components` floats per vertex.
struct DracoPrimitive {
  size_t vertex_count = 0;
  std::vector<uint32_t> indices;
  struct Attribute {
    int components = 0;
    std::vector<float> values;
  };
  std::map<std::string, Attribute> attributes;
};

/// Decodes the extension object `ext` of the primitive at JSON path `path`
/// (bufferView, attributes). The accessors of the primitive's own
/// `attributes` (`accessors_of`: name -> accessor index) give the component
/// counts and whether integers are normalized. A stream Draco refuses is an
/// error naming the bufferView and its byte offset in the buffer.
DracoPrimitive decode_draco(const Where& w, BufferData& data, const Json& root, const Json& ext,
                            const std::string& path, const std::map<std::string, size_t>& accessors_of);

} // namespace aam::gltf_read
