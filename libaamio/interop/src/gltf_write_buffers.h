// glTF writer, part 2: the binary buffer, its bufferViews and accessors,
// plain or EXT_meshopt_compression-compressed, every view 4-byte aligned.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace aam::gltf_write {

enum : int {
  kByte = 5120,
  kUnsignedByte = 5121,
  kShort = 5122,
  kUnsignedShort = 5123,
  kUnsignedInt = 5125,
  kFloat = 5126
};
enum : int { kArrayBuffer = 34962, kElementArrayBuffer = 34963 };

/// Collects the bytes of buffer 0 and the document's bufferViews and
/// accessors. With meshopt, buffer 0 holds the compressed streams and
/// buffer 1 is the fallback buffer without data (`fallback: true`) that
/// every compressed view points at, as EXT_meshopt_compression specifies.
class Buffers {
public:
  explicit Buffers(bool meshopt) : meshopt_(meshopt) {}

  /// A vertex attribute's view: `count` elements of `stride` bytes (a
  /// multiple of 4), meshopt mode ATTRIBUTES when compressing. With
  /// `filter` ("OCTAHEDRAL"), meshopt compresses `filtered` (the filter's
  /// input, which decodes to `bytes`) instead.
  int add_vertex_view(const std::string& bytes, size_t count, size_t stride, const char* filter = nullptr,
                      const std::string* filtered = nullptr);
  /// An index view: `indices` as 16- or 32-bit values, meshopt mode
  /// TRIANGLES when compressing.
  int add_index_view(const std::vector<uint32_t>& indices, bool wide);
  /// A view of raw bytes (a Draco stream): never meshopt-compressed.
  int add_raw_view(const std::string& bytes);

  /// An accessor; `view` < 0 for none (Draco). Returns its index.
  int add_accessor(int view, int component_type, bool normalized, size_t count, const char* type,
                   const nlohmann::ordered_json& min = nullptr, const nlohmann::ordered_json& max = nullptr);

  bool meshopt() const { return meshopt_; }
  const std::string& data() const { return data_; }
  nlohmann::ordered_json buffer_views() const { return views_; }
  nlohmann::ordered_json accessors() const { return accessors_; }
  size_t fallback_length() const { return fallback_length_; }

private:
  size_t append(const std::string& bytes); ///< at a 4-byte boundary of buffer 0
  /// Makes `view` an EXT_meshopt_compression view: `packed` (the stream) in
  /// buffer 0, the view's `decoded_size` bytes in the fallback buffer.
  void compressed(nlohmann::ordered_json* view, const std::string& packed, size_t stride, size_t count,
                  const char* mode, const char* filter, size_t decoded_size);

  bool meshopt_;
  std::string data_;
  size_t fallback_length_ = 0;
  nlohmann::ordered_json views_ = nlohmann::ordered_json::array();
  nlohmann::ordered_json accessors_ = nlohmann::ordered_json::array();
};

} // namespace aam::gltf_write
