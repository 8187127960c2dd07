// The scene a bake lights: every triangle of frame 0 of every object, in
// one world-space soup for the ray tracer, with its smoothing-group normals
// and the albedo of its material.
#pragma once

#include "lights.h"

#include <aam/document.h>
#include <aam/raytrace.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace aam::filters::baker {

/// Where a scene triangle comes from in the document.
struct TriangleSource {
  uint32_t object = 0;
  uint32_t group = 0;
  uint32_t triangle = 0; ///< in the group
};

struct BakeScene {
  /// Triangle t of the soup is triangles[t] of the document: objects,
  /// groups and triangles in document order.
  raytrace::TriangleSoup soup;
  std::vector<TriangleSource> triangles;
  /// The first scene triangle of each object (and the count at the end), so
  /// object o holds [object_first[o], object_first[o + 1]).
  std::vector<uint32_t> object_first;
  /// Per triangle, its three corners' unit normals in world space (9 floats).
  std::vector<float> corner_normals;
  /// Per triangle, the diffuse reflectance its bounces use (0..1).
  std::vector<Rgb> albedo;
  /// The diagonal of the scene's box (scales ray offsets); > 0.
  double diagonal = 1;
};

/// World position of a vertex of a character object: its `TM:` applied to
/// the stored (bind-pose) position, 3ds Max's row-vector convention: p' =
/// (s ⊙ p) · R + t, with R the nine values row by row, t the translation
/// and s the scale. Other objects' positions are world positions as stored.
Vec3 world_position(const Object& object, const Vec3& p);

/// Builds the scene of frame 0 of `doc`. Albedo: the group material's `Di`
/// (white without one) times the mean linear colour of its `Tx:` image when
/// `texture_dir` is not empty and the image is found there and decodes;
/// `notes` gets one line per texture that could not be used.
BakeScene build_scene(const Document& doc, const std::string& texture_dir, std::vector<std::string>* notes);

} // namespace aam::filters::baker
