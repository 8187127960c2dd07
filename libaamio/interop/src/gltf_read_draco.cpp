// glTF reader, internal: KHR_draco_mesh_compression, decoded with Draco's
// reference decoder (draco::Decoder, Debian libdraco-dev 1.5.5).
#include "gltf_read_draco.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

#include <limits>
#include <string>
#include <string_view>

namespace aam::gltf_read {

namespace {

/// The divisor mapping a normalized integer of Draco's type to [0, 1] or
/// [-1, 1]; 0 for floats.
double normalizer(draco::DataType t) {
  switch (t) {
  case draco::DT_INT8: return 127.0;
  case draco::DT_UINT8: return 255.0;
  case draco::DT_INT16: return 32767.0;
  case draco::DT_UINT16: return 65535.0;
  case draco::DT_INT32: return 2147483647.0;
  case draco::DT_UINT32: return 4294967295.0;
  default: return 0.0;
  }
}

/// A varUI32 of the Draco bitstream (LEB128, at most 5 bytes) at `*at`.
bool read_var_u32(std::string_view bytes, size_t* at, uint64_t* out) {
  uint64_t value = 0;
  for (int shift = 0; shift < 35; shift += 7) {
    if (*at >= bytes.size()) return false;
    const uint8_t b = uint8_t(bytes[(*at)++]);
    value |= uint64_t(b & 0x7F) << shift;
    if (!(b & 0x80)) {
      *out = value;
      return true;
    }
  }
  return false;
}

/// The largest face or point count a Draco stream may claim per byte. Draco's
/// decoder sizes its tables by the counts in the stream's header before
/// reading the data they describe, so a few bytes claiming millions of faces
/// would cost hundreds of MB; the counts are checked here first. Real streams
/// hold well under 1 face per byte (the bunny at 14 bits: 0.55); 64 leaves
/// room for the most regular meshes and still bounds the decoder's memory by
/// the input's size.
constexpr uint64_t kDracoCountsPerByte = 64;

/// "" when the header's counts (Draco bitstream 2.2: the sequential
/// num_faces, num_points; Edgebreaker's num_encoded_vertices, num_faces)
/// fit the stream by kDracoCountsPerByte, else the problem. Streams with
/// metadata (their counts come after it) and of other versions are left to
/// the decoder.
std::string check_draco_counts(std::string_view bytes) {
  if (bytes.size() < 11 || bytes.compare(0, 5, "DRACO") != 0) return {};
  const uint8_t major = uint8_t(bytes[5]), minor = uint8_t(bytes[6]), type = uint8_t(bytes[7]),
                method = uint8_t(bytes[8]);
  const uint16_t flags = uint16_t(uint8_t(bytes[9]) | uint8_t(bytes[10]) << 8);
  if (major != 2 || minor != 2 || type != 1 || (flags & 0x8000)) return {};
  size_t at = 11;
  uint64_t a = 0, b = 0;
  if (method == 0) { // sequential: num_faces, num_points
    if (!read_var_u32(bytes, &at, &a) || !read_var_u32(bytes, &at, &b)) return {};
  } else if (method == 1) { // Edgebreaker: traversal type, num_encoded_vertices, num_faces
    ++at;
    if (!read_var_u32(bytes, &at, &b) || !read_var_u32(bytes, &at, &a)) return {};
  } else {
    return {};
  }
  const uint64_t limit = kDracoCountsPerByte * bytes.size();
  if (a > limit || b > limit)
    return "its header claims " + std::to_string(a) + " faces and " + std::to_string(b) +
           " points, more than " + std::to_string(kDracoCountsPerByte) + " per byte of the stream";
  return {};
}

} // namespace

DracoPrimitive decode_draco(const Where& w, BufferData& data, const Json& root, const Json& ext,
                            const std::string& path, const std::map<std::string, size_t>& accessors_of) {
  const size_t v =
      index_member(w, ext, "bufferView", path + ".bufferView", "bufferView", top_count(root, "bufferViews"));
  std::string_view bytes = data.view(v, path + ".bufferView");
  const Json& view = root["bufferViews"][v];
  const uint64_t view_offset =
      view.is_object() && view.contains("byteOffset") && view["byteOffset"].is_number_unsigned()
          ? view["byteOffset"].get<uint64_t>()
          : 0;
  const std::string where = "bufferViews[" + std::to_string(v) + "] (" + std::to_string(bytes.size()) +
                            " bytes at byte " + std::to_string(view_offset) + " of its buffer)";

  if (std::string problem = check_draco_counts(bytes); !problem.empty())
    w.fail(path + ": the Draco stream in " + where + ": " + problem);
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok())
    w.fail(path + ": the Draco stream in " + where + " does not decode (" +
           decoded.status().error_msg_string() + ", stopped at byte " +
           std::to_string(view_offset + uint64_t(buffer.decoded_size())) + ")");
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();

  DracoPrimitive out;
  out.vertex_count = mesh->num_points();
  out.indices.reserve(size_t(mesh->num_faces()) * 3);
  for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      uint32_t p = mesh->face(f)[k].value();
      if (p >= out.vertex_count)
        w.fail(path + ": the Draco stream in " + where + " has a face index " + std::to_string(p) +
               " >= its " + std::to_string(out.vertex_count) + " points");
      out.indices.push_back(p);
    }

  const Json* attrs = object_member(w, ext, "attributes", path + ".attributes");
  if (!attrs) w.expected(path + ".attributes", "an object", "nothing");
  for (auto it = attrs->begin(); it != attrs->end(); ++it) {
    const std::string ap = path + ".attributes." + it.key();
    uint64_t id = it->is_number_unsigned() ? it->get<uint64_t>() : std::numeric_limits<uint64_t>::max();
    if (id > std::numeric_limits<uint32_t>::max()) w.expected(ap, "a Draco attribute id", describe(*it));
    const draco::PointAttribute* att = mesh->GetAttributeByUniqueId(static_cast<uint32_t>(id));
    if (!att) w.fail(ap + ": the Draco stream in " + where + " has no attribute " + std::to_string(id));
    auto acc = accessors_of.find(it.key());
    if (acc == accessors_of.end())
      w.fail(ap + ": the primitive's attributes have no accessor named " + it.key());
    AccessorInfo info = data.info(acc->second, ap);
    DracoPrimitive::Attribute a;
    a.components = info.components;
    a.values.resize(out.vertex_count * size_t(a.components));
    // Draco's own normalized flag is applied by ConvertValue; the accessor's
    // (the glTF meaning) is applied here when Draco did not.
    const double norm = info.normalized && !att->normalized() ? normalizer(att->data_type()) : 0.0;
    for (uint32_t p = 0; p < out.vertex_count; ++p) {
      float* dst = a.values.data() + size_t(p) * size_t(a.components);
      if (!att->ConvertValue<float>(att->mapped_index(draco::PointIndex(p)), uint8_t(a.components), dst))
        w.fail(ap + ": the Draco stream in " + where + " has no value for point " + std::to_string(p));
      if (norm > 0)
        for (int c = 0; c < a.components; ++c)
          dst[c] = std::max(float(dst[c] / norm), -1.0f);
    }
    out.attributes[it.key()] = std::move(a);
  }
  return out;
}

} // namespace aam::gltf_read
