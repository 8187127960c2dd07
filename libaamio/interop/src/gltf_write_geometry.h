// glTF writer, part 1: an AAM object's triangles as glTF primitives — one
// per (sub-)material, vertices split per distinct corner (see gltf.h).
#pragma once

#include <aam/diagnostics.h>
#include <aam/document.h>

#include <cstdint>
#include <string>
#include <vector>

namespace aam::gltf_write {

/// One primitive: its own vertex arrays (so that Draco can compress it
/// alone), triangles as index triples into them.
struct Primitive {
  const Material* material = nullptr; ///< nullptr: the object has none
  bool has_normal = false, has_uv0 = false, has_uv1 = false;
  /// glTF needs TEXCOORD_0 wherever TEXCOORD_1 is: a group with only the
  /// lighting-map layer gets a copy of it as uv0, and the primitive says so
  /// (extras "AAM_uv0_absent": true) for the way back.
  bool uv0_is_copy = false;
  std::vector<float> position;     ///< 3 per vertex, as stored
  std::vector<float> normal;       ///< 3 per vertex, unit length (when has_normal)
  std::vector<float> uv0, uv1;     ///< 2 per vertex, v already flipped (1 - v)
  std::vector<uint16_t> smoothing; ///< 2 per vertex: the mask's low, high 16 bits
  std::vector<uint16_t> group;     ///< 1 per vertex: the group id, 16-bit two's complement
  std::vector<uint32_t> indices;   ///< 3 per triangle
  std::vector<uint32_t> source;    ///< 1 per vertex: its V_List index (for Full frames' positions)

  size_t vertex_count() const { return position.size() / 3; }
};

struct Mesh {
  std::vector<Primitive> primitives; ///< in the order of their first group
};

/// The primitives of `object`; InvalidInput when an index is out of range
/// or a group id does not fit 16 bits (-32768..32767) (the message names the object).
Status build_mesh(const Document& doc, const Object& object, Mesh* mesh);

} // namespace aam::gltf_write
