// aam_raytrace — triangle scenes for ray tracing (Embree 3), for the
// lightmap baker (filters/bake) and the renderer (render/).
//
// A plain interface over Embree: the scene is built from one triangle soup
// (positions and indices, triangle i of the scene is triangle i of the
// soup), and rays are traced one at a time or in packets of up to 16 (an
// Embree stream), each from any thread. No Embree type appears here.
//
// Deterministic: scenes are built with Embree's robust flag, and a ray's
// result depends on the ray and the scene only, never on the thread that
// traces it (the BVH's shape may depend on the build's threads; the closest
// hit does not, but for exact ties at equal distance, which callers break
// by triangle id where it matters).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace aam::raytrace {

/// A triangle soup: three floats per vertex, three indices per triangle.
struct TriangleSoup {
  std::vector<float> positions;
  std::vector<uint32_t> indices;

  size_t triangle_count() const { return indices.size() / 3; }
};

/// One ray: origin, direction (need not be unit length: distances are in
/// its units), and the interval [tnear, tfar] searched.
struct Ray {
  float org[3] = {0, 0, 0};
  float dir[3] = {0, 0, 1};
  float tnear = 0;
  float tfar = 3.4e38f;
};

/// What a ray hit: the triangle, the distance along the ray, the
/// barycentric coordinates (u, v) of the hit (the point is (1-u-v) p0 + u
/// p1 + v p2) and the geometric normal (p1 - p0) x (p2 - p0), not
/// normalized. `hit` is false when the ray hit nothing in its interval.
struct Hit {
  bool hit = false;
  uint32_t triangle = 0;
  float t = 0;
  float u = 0, v = 0;
  float ng[3] = {0, 0, 0};
};

class Scene {
public:
  /// Builds a scene of `soup` (copied: the soup may go once this returns).
  /// Degenerate triangles are allowed (no ray hits them). Returns null and
  /// sets `*error` when Embree fails (out of memory, an index out of range).
  /// Cost: a BVH build, O(n log n), on the calling thread and Embree's
  /// worker threads.
  static std::unique_ptr<Scene> build(const TriangleSoup& soup, std::string* error);

  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  size_t triangle_count() const { return triangles_; }

  /// The closest hit along `ray`. Thread-safe.
  Hit intersect(const Ray& ray) const;
  /// Whether anything is hit along `ray` (faster than intersect). Thread-safe.
  bool occluded(const Ray& ray) const;

  /// intersect / occluded for `count` rays at once (Embree's stream calls,
  /// coherent rays go faster). Must: `hits` / `blocked` hold `count` entries.
  void intersect(const Ray* rays, size_t count, Hit* hits) const;
  void occluded(const Ray* rays, size_t count, bool* blocked) const;

private:
  Scene() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  size_t triangles_ = 0;
};

} // namespace aam::raytrace
