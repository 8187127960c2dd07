// glTF reader, internal: bufferViews and accessors, every offset, stride and
// count checked against the bytes actually there before anything is
// allocated; meshopt-compressed views (EXT_meshopt_compression) decoded on
// first use.
#pragma once

#include "gltf_read_container.h"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace aam::gltf_read {

/// What an accessor declares (checked: known type and component type).
struct AccessorInfo {
  size_t count = 0;
  int components = 0;      ///< 1 SCALAR .. 4 VEC4
  int component_type = 0;  ///< 5120 BYTE .. 5126 FLOAT
  bool normalized = false; ///< integers mapped to [0, 1] or [-1, 1] (KHR_mesh_quantization)
  bool has_view = false;
};

/// Byte size of one component of a glTF component type (0 if unknown).
int component_size(int component_type);

class BufferData {
public:
  BufferData(const Where& w, const Container& c) : w_(w), c_(c) {}

  /// The bytes of bufferViews[v] (decoded when meshopt-compressed); `path`
  /// names the JSON field that referred to it.
  std::string_view view(size_t v, const std::string& path);
  /// bufferViews[v].byteStride, or 0 when absent.
  size_t view_stride(size_t v);

  AccessorInfo info(size_t accessor, const std::string& path) const;

  /// The accessor's values as floats, `count * components` of them; integer
  /// components converted (normalized ones mapped as the spec says). The
  /// accessor must have `components` components (error otherwise).
  std::vector<float> floats(size_t accessor, const std::string& path, int components);

  /// An index accessor (SCALAR UNSIGNED_BYTE / SHORT / INT, not normalized),
  /// exact as 32-bit integers.
  std::vector<uint32_t> indices(size_t accessor, const std::string& path);

private:
  /// Bytes of the accessor's elements (checked), its stride and element size.
  std::string_view elements(size_t accessor, const std::string& path, const AccessorInfo& a, size_t* stride,
                            size_t* element_size);

  const Where& w_;
  const Container& c_;
  std::map<size_t, std::string> decoded_; ///< meshopt views, by index
};

} // namespace aam::gltf_read
