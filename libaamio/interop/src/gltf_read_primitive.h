// glTF reader, internal: one mesh primitive's vertices and triangles, from
// accessors or from its Draco stream, checked (counts agree, indices in
// range, mode triangles / strip / fan).
#pragma once

#include "gltf_read_accessors.h"

#include <aam/document.h>

#include <array>
#include <vector>

namespace aam::gltf_read {

struct PrimitiveData {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;           ///< empty or one per vertex
  std::array<std::vector<Vec2>, 2> uv; ///< TEXCOORD_0/1 as stored (glTF's v), empty or one per vertex
  std::vector<uint32_t> smoothing;     ///< _AAM_SMOOTHING as a mask, empty or one per vertex
  std::vector<uint32_t> group;         ///< _AAM_GROUP, empty or one per vertex
  std::vector<std::array<uint32_t, 3>> triangles; ///< indices into this primitive's vertices
  long material = -1;                             ///< glTF material index, -1: none
  /// Morph targets' POSITION displacements, one per vertex each (zeros for
  /// a target without POSITION): the writer's Full frames 1.. (gltf.h).
  std::vector<std::vector<Vec3>> target_deltas;
};

/// Reads meshes[m].primitives[p] (`prim`, at JSON path `path`).
PrimitiveData read_primitive(const Where& w, BufferData& data, const Json& root, const Json& prim,
                             const std::string& path);

} // namespace aam::gltf_read
