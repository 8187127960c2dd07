// Draco streams of the glTF writer (see gltf_write_draco.h).
#include "gltf_write_draco.h"

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <memory>

namespace aam::gltf_write {

namespace {

/// Adds an attribute of `components` values of type T per point, taken from
/// each primitive's `member` vector, and returns its unique id.
template <typename T>
int add_attribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, draco::DataType data_type,
                  int components, const std::vector<const Primitive*>& primitives,
                  const std::vector<T> Primitive::*member) {
  draco::GeometryAttribute ga;
  ga.Init(type, nullptr, uint8_t(components), data_type, false, sizeof(T) * components, 0);
  const int id = mesh.AddAttribute(ga, true, mesh.num_points());
  draco::PointAttribute* attribute = mesh.attribute(id);
  uint32_t point = 0;
  for (const Primitive* p : primitives) {
    const std::vector<T>& values = p->*member;
    for (size_t v = 0; v < p->vertex_count(); ++v, ++point)
      attribute->SetAttributeValue(draco::AttributeValueIndex(point), &values[v * components]);
  }
  return int(attribute->unique_id());
}

/// True when a triangle has two corners at the same position. Draco drops
/// such triangles once equal positions are merged; they draw nothing, but
/// the way back must find every triangle.
bool has_collapsed_triangle(const std::vector<const Primitive*>& primitives) {
  for (const Primitive* p : primitives)
    for (size_t i = 0; i < p->indices.size(); i += 3)
      for (int a = 0; a < 3; ++a) {
        const float* u = &p->position[3 * size_t(p->indices[i + a])];
        const float* v = &p->position[3 * size_t(p->indices[i + (a + 1) % 3])];
        if (u[0] == v[0] && u[1] == v[1] && u[2] == v[2]) return true;
      }
  return false;
}

} // namespace

Status draco_encode(const std::vector<const Primitive*>& primitives, const GltfBits& bits, bool keep_order,
                    DracoStream* out) {
  draco::Mesh mesh;
  uint32_t points = 0;
  for (const Primitive* p : primitives) {
    for (size_t i = 0; i < p->indices.size(); i += 3) {
      draco::Mesh::Face face;
      for (int k = 0; k < 3; ++k)
        face[k] = draco::PointIndex(points + p->indices[i + k]);
      mesh.AddFace(face);
    }
    points += uint32_t(p->vertex_count());
  }
  mesh.set_num_points(points);
  const Primitive& first = *primitives.front();
  using GA = draco::GeometryAttribute;
  out->attributes.clear();
  out->attributes["POSITION"] =
      add_attribute(mesh, GA::POSITION, draco::DT_FLOAT32, 3, primitives, &Primitive::position);
  if (first.has_normal)
    out->attributes["NORMAL"] =
        add_attribute(mesh, GA::NORMAL, draco::DT_FLOAT32, 3, primitives, &Primitive::normal);
  if (first.has_uv0)
    out->attributes["TEXCOORD_0"] =
        add_attribute(mesh, GA::TEX_COORD, draco::DT_FLOAT32, 2, primitives, &Primitive::uv0);
  if (first.has_uv1)
    out->attributes["TEXCOORD_1"] =
        add_attribute(mesh, GA::TEX_COORD, draco::DT_FLOAT32, 2, primitives, &Primitive::uv1);
  out->attributes["_AAM_SMOOTHING"] =
      add_attribute(mesh, GA::GENERIC, draco::DT_UINT16, 2, primitives, &Primitive::smoothing);
  out->attributes["_AAM_GROUP"] =
      add_attribute(mesh, GA::GENERIC, draco::DT_UINT16, 1, primitives, &Primitive::group);

  if (!keep_order && !has_collapsed_triangle(primitives)) {
    // Points are the primitive's split vertices, one value each; merging
    // equal values (positions first) lets Edgebreaker see the surface
    // connected across UV and normal seams, and points equal in every
    // attribute become one. The sequential encoding (the fallback's
    // order) must keep the points as they are, and so must a primitive
    // with a collapsed triangle, which the merge would drop.
    mesh.DeduplicateAttributeValues();
    mesh.DeduplicatePointIds();
  }
  draco::Encoder encoder;
  // Speed 3 for both, what Draco's own transcoder uses by default
  // (compression level 7): smaller streams than the library's default 5 for
  // a slower encode, and the decoders everyone has read them.
  encoder.SetSpeedOptions(3, 3);
  encoder.SetAttributeQuantization(GA::POSITION, bits.position);
  encoder.SetAttributeQuantization(GA::NORMAL, bits.normal);
  encoder.SetAttributeQuantization(GA::TEX_COORD, bits.uv);
  encoder.SetEncodingMethod(keep_order ? draco::MESH_SEQUENTIAL_ENCODING : draco::MESH_EDGEBREAKER_ENCODING);
  encoder.SetTrackEncodedProperties(true);
  draco::EncoderBuffer buffer;
  const draco::Status s = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!s.ok()) return Status::invalid(std::string("Draco could not encode a primitive: ") + s.error_msg());
  out->bytes.assign(buffer.data(), buffer.size());
  out->points = encoder.num_encoded_points();
  out->faces = encoder.num_encoded_faces();
  return Status::success();
}

} // namespace aam::gltf_write
