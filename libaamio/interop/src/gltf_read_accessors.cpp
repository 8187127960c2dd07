// glTF reader, internal: bufferViews and accessors (glTF 2.0 spec, "Binary
// Data Storage"), with KHR_mesh_quantization's normalized integers.
#include "gltf_read_accessors.h"

#include "gltf_read_meshopt.h"

#include <cstring>

namespace aam::gltf_read {

namespace {

std::string vpath(size_t v) {
  return "bufferViews[" + std::to_string(v) + "]";
}
std::string apath(size_t a) {
  return "accessors[" + std::to_string(a) + "]";
}

const Json& entry(const Where& w, const Json& root, const char* key, size_t i) {
  const Json& j = root.at(key).at(i); // callers checked i < top_count
  if (!j.is_object()) w.expected(std::string(key) + "[" + std::to_string(i) + "]", "an object", describe(j));
  return j;
}

/// A component as a float; normalized integers as the spec maps them.
float component(const char* p, int type, bool normalized) {
  switch (type) {
  case 5120: {
    int8_t v;
    std::memcpy(&v, p, 1);
    return normalized ? std::max(v / 127.0f, -1.0f) : float(v);
  }
  case 5121: {
    uint8_t v;
    std::memcpy(&v, p, 1);
    return normalized ? v / 255.0f : float(v);
  }
  case 5122: {
    int16_t v;
    std::memcpy(&v, p, 2);
    return normalized ? std::max(v / 32767.0f, -1.0f) : float(v);
  }
  case 5123: {
    uint16_t v;
    std::memcpy(&v, p, 2);
    return normalized ? v / 65535.0f : float(v);
  }
  case 5125: {
    uint32_t v;
    std::memcpy(&v, p, 4);
    return normalized ? float(v / 4294967295.0) : float(v);
  }
  default: {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  }
}

} // namespace

int component_size(int t) {
  switch (t) {
  case 5120:
  case 5121: return 1;
  case 5122:
  case 5123: return 2;
  case 5125:
  case 5126: return 4;
  default: return 0;
  }
}

std::string_view BufferData::view(size_t v, const std::string& path) {
  if (v >= top_count(c_.json, "bufferViews"))
    w_.fail(path + ": bufferView " + std::to_string(v) + " does not exist");
  auto cached = decoded_.find(v);
  if (cached != decoded_.end()) return cached->second;
  const Json& j = entry(w_, c_.json, "bufferViews", v);
  const std::string p = vpath(v);
  const size_t nb = c_.buffers.size();
  size_t buffer = index_member(w_, j, "buffer", p + ".buffer", "buffer", nb);
  uint64_t offset = uint_member(w_, j, "byteOffset", p + ".byteOffset", 0);
  uint64_t length = required_uint(w_, j, "byteLength", p + ".byteLength");
  const Json* exts = object_member(w_, j, "extensions", p + ".extensions");
  const Json* mo =
      exts ? object_member(w_, *exts, "EXT_meshopt_compression", p + ".extensions.EXT_meshopt_compression")
           : nullptr;
  if (mo) {
    const std::string mp = p + ".extensions.EXT_meshopt_compression";
    size_t sb = index_member(w_, *mo, "buffer", mp + ".buffer", "buffer", nb);
    uint64_t so = uint_member(w_, *mo, "byteOffset", mp + ".byteOffset", 0);
    uint64_t sl = required_uint(w_, *mo, "byteLength", mp + ".byteLength");
    const std::string& sbytes = c_.buffers[sb];
    if (c_.buffer_is_fallback[sb] || so > sbytes.size() || sl > sbytes.size() - so)
      w_.fail(mp + ": bytes " + std::to_string(so) + ".." + std::to_string(so + sl) +
              " lie outside buffers[" + std::to_string(sb) + "], which has " + std::to_string(sbytes.size()));
    std::string out = decode_meshopt_view(w_, *mo, mp, std::string_view(sbytes).substr(so, sl));
    if (out.size() != length)
      w_.fail(p + ".byteLength: expected " + std::to_string(out.size()) + " (count * byteStride of " + mp +
              "), found " + std::to_string(length));
    return decoded_.emplace(v, std::move(out)).first->second;
  }
  if (c_.buffer_is_fallback[buffer])
    w_.fail(p + ": buffer " + std::to_string(buffer) +
            " holds no bytes (a meshopt fallback) and the view has no EXT_meshopt_compression");
  const std::string& bytes = c_.buffers[buffer];
  if (offset > bytes.size() || length > bytes.size() - offset)
    w_.fail(p + ": bytes " + std::to_string(offset) + ".." + std::to_string(offset + length) +
            " lie outside buffers[" + std::to_string(buffer) + "], which has " +
            std::to_string(bytes.size()));
  return std::string_view(bytes).substr(offset, length);
}

size_t BufferData::view_stride(size_t v) {
  const Json& j = entry(w_, c_.json, "bufferViews", v);
  uint64_t s = uint_member(w_, j, "byteStride", vpath(v) + ".byteStride", 0);
  if (s != 0 && (s < 4 || s > 252 || s % 4 != 0))
    w_.expected(vpath(v) + ".byteStride", "a multiple of 4 in 4..252", std::to_string(s));
  return s;
}

AccessorInfo BufferData::info(size_t a, const std::string& path) const {
  if (a >= top_count(c_.json, "accessors"))
    w_.fail(path + ": accessor " + std::to_string(a) + " does not exist");
  const Json& j = entry(w_, c_.json, "accessors", a);
  const std::string p = apath(a);
  AccessorInfo r;
  r.count = static_cast<size_t>(required_uint(w_, j, "count", p + ".count"));
  r.component_type = static_cast<int>(required_uint(w_, j, "componentType", p + ".componentType"));
  if (component_size(r.component_type) == 0)
    w_.expected(p + ".componentType", "5120..5126 (BYTE..FLOAT, not 5124)", std::to_string(r.component_type));
  const std::string type = string_member(w_, j, "type", p + ".type", "");
  if (type == "SCALAR")
    r.components = 1;
  else if (type == "VEC2")
    r.components = 2;
  else if (type == "VEC3")
    r.components = 3;
  else if (type == "VEC4")
    r.components = 4;
  else
    w_.expected(p + ".type", "SCALAR, VEC2, VEC3 or VEC4", type.empty() ? "nothing" : "\"" + type + "\"");
  const Json* n = member(j, "normalized");
  if (n && !n->is_boolean()) w_.expected(p + ".normalized", "true or false", describe(*n));
  r.normalized = n && n->get<bool>();
  if (r.normalized && r.component_type == 5126) w_.expected(p + ".normalized", "false for FLOAT", "true");
  if (member(j, "sparse")) w_.unsupported(p + ".sparse: sparse accessors are not supported");
  r.has_view = member(j, "bufferView") != nullptr;
  return r;
}

std::string_view BufferData::elements(size_t a, const std::string& path, const AccessorInfo& info,
                                      size_t* stride, size_t* element_size) {
  const std::string p = apath(a);
  const Json& j = entry(w_, c_.json, "accessors", a);
  if (!info.has_view)
    w_.unsupported(path + ": " + p + " has no bufferView (all zeros); not supported outside Draco");
  size_t v = static_cast<size_t>(required_uint(w_, j, "bufferView", p + ".bufferView"));
  std::string_view bytes = view(v, p + ".bufferView");
  uint64_t offset = uint_member(w_, j, "byteOffset", p + ".byteOffset", 0);
  const size_t csize = size_t(component_size(info.component_type));
  *element_size = csize * size_t(info.components);
  *stride = view_stride(v);
  if (*stride == 0) *stride = *element_size;
  if (offset % csize != 0)
    w_.expected(p + ".byteOffset", "a multiple of " + std::to_string(csize), std::to_string(offset));
  if (*stride < *element_size)
    w_.fail(vpath(v) + ".byteStride: " + std::to_string(*stride) + " is less than the " +
            std::to_string(*element_size) + "-byte elements of " + p);
  if (info.count == 0) return {};
  // count is a claim: compare it with the view's bytes before any use
  // (64-bit arithmetic; count <= 2^53 from JSON, stride <= 252).
  const uint64_t end = offset + uint64_t(*stride) * (uint64_t(info.count) - 1) + *element_size;
  if (offset > bytes.size() || end > bytes.size() || info.count > bytes.size())
    w_.fail(p + ".count: " + std::to_string(info.count) + " elements of " + std::to_string(*element_size) +
            " bytes (stride " + std::to_string(*stride) + ") need bytes " + std::to_string(offset) + ".." +
            std::to_string(end) + " of " + vpath(v) + ", which has " + std::to_string(bytes.size()));
  return bytes.substr(static_cast<size_t>(offset));
}

std::vector<float> BufferData::floats(size_t a, const std::string& path, int components) {
  AccessorInfo info = this->info(a, path);
  if (info.components != components)
    w_.expected(apath(a) + ".type",
                components == 1 ? std::string("SCALAR") : "VEC" + std::to_string(components),
                std::to_string(info.components) + " components");
  size_t stride = 0, esize = 0;
  std::string_view bytes = elements(a, path, info, &stride, &esize);
  std::vector<float> out(info.count * size_t(components));
  const size_t csize = size_t(component_size(info.component_type));
  for (size_t i = 0; i < info.count; ++i)
    for (int c = 0; c < components; ++c)
      out[i * size_t(components) + size_t(c)] =
          component(bytes.data() + i * stride + size_t(c) * csize, info.component_type, info.normalized);
  return out;
}

std::vector<uint32_t> BufferData::indices(size_t a, const std::string& path) {
  AccessorInfo info = this->info(a, path);
  const std::string p = apath(a);
  if (info.components != 1)
    w_.expected(p + ".type", "SCALAR for indices", std::to_string(info.components) + " components");
  if (info.component_type != 5121 && info.component_type != 5123 && info.component_type != 5125)
    w_.expected(p + ".componentType", "UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT for indices",
                std::to_string(info.component_type));
  if (info.normalized) w_.expected(p + ".normalized", "false for indices", "true");
  size_t stride = 0, esize = 0;
  std::string_view bytes = elements(a, path, info, &stride, &esize);
  std::vector<uint32_t> out(info.count);
  for (size_t i = 0; i < info.count; ++i) {
    const char* q = bytes.data() + i * stride;
    uint32_t v = 0;
    if (esize == 1)
      v = static_cast<unsigned char>(*q);
    else if (esize == 2) {
      uint16_t s;
      std::memcpy(&s, q, 2);
      v = s;
    } else
      std::memcpy(&v, q, 4);
    out[i] = v;
  }
  return out;
}

} // namespace aam::gltf_read
