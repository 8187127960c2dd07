// glTF reader, internal: glTF materials -> AAM materials (the inverse of
// gltf_write_materials: baseColorFactor in linear light -> Di in sRGB,
// alpha -> Tr = 1 - alpha, baseColorTexture -> Tx FN, MOZ_lightmap -> TS
// with Ch 5 and In = its intensity), images embedded in a bufferView -> side
// files the material names.
#pragma once

#include "gltf_read_accessors.h"

#include <aam/document.h>
#include <aam/gltf.h>

#include <array>
#include <map>
#include <vector>

namespace aam::gltf_read {

/// The sRGB value of a linear component (inverse of the writer's srgb_to_linear).
double linear_to_srgb(double c);

class MaterialReader {
public:
  MaterialReader(const Where& w, const Json& root, BufferData& data, std::vector<GltfSideFile>* images)
      : w_(w), root_(root), data_(data), images_(images) {}

  /// The AAM material of materials[i] (id 0, to be set by the caller).
  Material material(size_t i);

  /// KHR_texture_transform of materials[i]'s base colour texture (for UV
  /// layer 0) and lighting map (layer 1) as affine maps in glTF's UV space,
  /// {a, b, c, d, e, f}: u' = a u + b v + c, v' = d u + e v + f. Identity
  /// where there is none: AAM has no such transform, so the reader bakes it
  /// into the texture coordinates (gltfpack quantizes UVs that way).
  std::array<std::array<double, 6>, 2> uv_transforms(size_t i);

private:
  /// The file name of textures[t]'s image, or "" when it has none.
  std::string texture_file(size_t t, const std::string& path);
  std::string image_file(size_t image, const std::string& path);

  const Where& w_;
  const Json& root_;
  BufferData& data_;
  std::vector<GltfSideFile>* images_;
  std::map<size_t, std::string> image_names_;
};

} // namespace aam::gltf_read
