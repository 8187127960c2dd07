// bufferViews and accessors of the glTF writer (see gltf_write_buffers.h).
#include "gltf_write_buffers.h"

#include <meshoptimizer.h>

#include <cstring>

namespace aam::gltf_write {

using json = nlohmann::ordered_json;

size_t Buffers::append(const std::string& bytes) {
  data_.resize((data_.size() + 3) & ~size_t(3), '\0');
  const size_t offset = data_.size();
  data_ += bytes;
  return offset;
}

void Buffers::compressed(json* view, const std::string& packed, size_t stride, size_t count, const char* mode,
                         const char* filter, size_t decoded_size) {
  json ext{
      {"buffer", 0}, {"byteLength", packed.size()}, {"byteStride", stride}, {"count", count}, {"mode", mode}};
  if (filter) ext["filter"] = filter;
  ext["byteOffset"] = append(packed);
  // The view itself lies in the fallback buffer, which holds no data.
  fallback_length_ = (fallback_length_ + 3) & ~size_t(3);
  (*view)["buffer"] = 1;
  (*view)["byteOffset"] = fallback_length_;
  fallback_length_ += decoded_size;
  (*view)["extensions"]["EXT_meshopt_compression"] = ext;
}

int Buffers::add_vertex_view(const std::string& bytes, size_t count, size_t stride, const char* filter,
                             const std::string* filtered) {
  json view;
  if (!meshopt_) {
    view["buffer"] = 0;
    view["byteOffset"] = append(bytes);
  } else {
    const std::string& source = filter && filtered ? *filtered : bytes;
    std::string packed(meshopt_encodeVertexBufferBound(count, stride), '\0');
    packed.resize(meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(packed.data()), packed.size(),
                                             source.data(), count, stride));
    compressed(&view, packed, stride, count, "ATTRIBUTES", filter && filtered ? filter : nullptr,
               bytes.size());
  }
  view["byteLength"] = bytes.size();
  view["byteStride"] = stride;
  view["target"] = kArrayBuffer;
  views_.push_back(view);
  return int(views_.size() - 1);
}

int Buffers::add_index_view(const std::vector<uint32_t>& indices, bool wide) {
  const size_t size = wide ? 4 : 2;
  std::string bytes(indices.size() * size, '\0');
  for (size_t i = 0; i < indices.size(); ++i) {
    if (wide) {
      std::memcpy(&bytes[i * 4], &indices[i], 4);
    } else {
      const uint16_t v = uint16_t(indices[i]);
      std::memcpy(&bytes[i * 2], &v, 2);
    }
  }
  json view;
  if (!meshopt_) {
    view["buffer"] = 0;
    view["byteOffset"] = append(bytes);
  } else {
    // note: the vertex count bounds the worst case; indices never exceed it.
    uint32_t vertices = 0;
    for (uint32_t i : indices)
      vertices = std::max(vertices, i + 1);
    // EXT_meshopt_compression's mode TRIANGLES is the index codec's
    // version 1 (header 0xe1); meshoptimizer 0.18 still writes version 0
    // unless told. (Process-wide, and every caller wants 1.)
    meshopt_encodeIndexVersion(1);
    std::string packed(meshopt_encodeIndexBufferBound(indices.size(), vertices), '\0');
    packed.resize(meshopt_encodeIndexBuffer(reinterpret_cast<unsigned char*>(packed.data()), packed.size(),
                                            indices.data(), indices.size()));
    compressed(&view, packed, size, indices.size(), "TRIANGLES", nullptr, bytes.size());
  }
  view["byteLength"] = bytes.size();
  view["target"] = kElementArrayBuffer;
  views_.push_back(view);
  return int(views_.size() - 1);
}

int Buffers::add_raw_view(const std::string& bytes) {
  json view{{"buffer", 0}, {"byteLength", bytes.size()}};
  view["byteOffset"] = append(bytes);
  views_.push_back(view);
  return int(views_.size() - 1);
}

int Buffers::add_accessor(int view, int component_type, bool normalized, size_t count, const char* type,
                          const json& min, const json& max) {
  json a{{"componentType", component_type}, {"count", count}, {"type", type}};
  if (view >= 0) {
    a["bufferView"] = view;
    a["byteOffset"] = 0;
  }
  if (normalized) a["normalized"] = true;
  if (!min.is_null()) a["min"] = min;
  if (!max.is_null()) a["max"] = max;
  accessors_.push_back(a);
  return int(accessors_.size() - 1);
}

} // namespace aam::gltf_write
