// glTF reader, internal: EXT_meshopt_compression decoding (meshoptimizer's
// vertex and index codecs and its decode filters).
#include "gltf_read_meshopt.h"

#include <meshoptimizer.h>

namespace aam::gltf_read {

std::string decode_meshopt_view(const Where& w, const Json& ext, const std::string& path,
                                std::string_view source) {
  const uint64_t stride = required_uint(w, ext, "byteStride", path + ".byteStride");
  const uint64_t count = required_uint(w, ext, "count", path + ".count");
  const std::string mode = string_member(w, ext, "mode", path + ".mode", "ATTRIBUTES");
  const std::string filter = string_member(w, ext, "filter", path + ".filter", "NONE");
  if (stride == 0 || stride > 256) w.expected(path + ".byteStride", "1..256", std::to_string(stride));
  // Bound the allocation by the input (see the header) before multiplying.
  const uint64_t limit = 64 * uint64_t(source.size()) + 256;
  if (count > limit || count * stride > limit)
    w.fail(path + ".count: " + std::to_string(count) + " elements of " + std::to_string(stride) +
           " bytes cannot come from " + std::to_string(source.size()) + " compressed bytes");
  std::string out(static_cast<size_t>(count * stride), '\0');
  const auto* src = reinterpret_cast<const unsigned char*>(source.data());
  int rc = 0;
  if (mode == "ATTRIBUTES") {
    if (stride % 4 != 0) w.expected(path + ".byteStride", "a multiple of 4", std::to_string(stride));
    rc = meshopt_decodeVertexBuffer(out.data(), count, stride, src, source.size());
    if (rc == 0) {
      if (filter == "OCTAHEDRAL") {
        if (stride != 4 && stride != 8)
          w.expected(path + ".byteStride", "4 or 8 for OCTAHEDRAL", std::to_string(stride));
        meshopt_decodeFilterOct(out.data(), count, stride);
      } else if (filter == "QUATERNION") {
        if (stride != 8) w.expected(path + ".byteStride", "8 for QUATERNION", std::to_string(stride));
        meshopt_decodeFilterQuat(out.data(), count, stride);
      } else if (filter == "EXPONENTIAL") {
        meshopt_decodeFilterExp(out.data(), count, stride);
      } else if (filter != "NONE") {
        w.expected(path + ".filter", "NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL", "\"" + filter + "\"");
      }
    }
  } else if (mode == "TRIANGLES" || mode == "INDICES") {
    if (stride != 2 && stride != 4)
      w.expected(path + ".byteStride", "2 or 4 for indices", std::to_string(stride));
    if (filter != "NONE") w.expected(path + ".filter", "NONE for indices", "\"" + filter + "\"");
    if (mode == "TRIANGLES") {
      if (count % 3 != 0) w.expected(path + ".count", "a multiple of 3", std::to_string(count));
      rc = meshopt_decodeIndexBuffer(out.data(), count, stride, src, source.size());
    } else {
      rc = meshopt_decodeIndexSequence(out.data(), count, stride, src, source.size());
    }
  } else {
    w.expected(path + ".mode", "ATTRIBUTES, TRIANGLES or INDICES", "\"" + mode + "\"");
  }
  if (rc != 0)
    w.fail(path + ": the meshopt " + mode + " stream (" + std::to_string(source.size()) +
           " bytes) does not decode (meshoptimizer error " + std::to_string(rc) + ")");
  return out;
}

} // namespace aam::gltf_read
