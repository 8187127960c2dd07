// The scene a bake lights (see geometry.h).
//
// Normals come from the normals filter run on a copy that holds only
// positions and triangles, so the document's own normals (an earlier
// step's, with its options) are left alone and the copy stays small.
#include "geometry.h"

#include "../normals.h"
#include "texture_color.h"

#include <aam/aamio.h>
#include <aam/queries.h>

#include <cmath>

namespace aam::filters::baker {

Vec3 world_position(const Object& object, const Vec3& p) {
  if (!object.transform) return p;
  const std::array<float, 15>& m = *object.transform;
  const double s[3] = {p.x * double(m[12]), p.y * double(m[13]), p.z * double(m[14])};
  Vec3 out;
  out.x = static_cast<float>(s[0] * m[0] + s[1] * m[3] + s[2] * m[6] + m[9]);
  out.y = static_cast<float>(s[0] * m[1] + s[1] * m[4] + s[2] * m[7] + m[10]);
  out.z = static_cast<float>(s[0] * m[2] + s[1] * m[5] + s[2] * m[8] + m[11]);
  return out;
}

namespace {

/// A document of frame 0's world positions and triangles only, for normals.
Document shape_of(const Document& doc) {
  Document shape;
  shape.smoothing_groups_enabled = doc.smoothing_groups_enabled;
  shape.objects.reserve(doc.objects.size());
  for (const Object& o : doc.objects) {
    Object s;
    s.id = o.id;
    s.positions.reserve(o.positions.size());
    for (const Vec3& p : o.positions)
      s.positions.push_back(world_position(o, p));
    for (const Group& g : o.groups) {
      Group t;
      t.id = g.id;
      t.triangles = g.triangles;
      s.groups.push_back(std::move(t));
    }
    shape.objects.push_back(std::move(s));
  }
  return shape;
}

Rgb material_albedo(const Material* m, const std::string& texture_dir, std::vector<std::string>* notes,
                    std::vector<std::pair<std::string, Rgb>>* cache) {
  if (!m) return {1, 1, 1};
  Rgb a{1, 1, 1};
  if (m->diffuse) a = {m->diffuse->r, m->diffuse->g, m->diffuse->b};
  if (m->primary.flag == Flag::Yes && m->primary.texture.file && !texture_dir.empty()) {
    const std::string& name = *m->primary.texture.file;
    for (const auto& [n, c] : *cache)
      if (n == name) return {a.r * c.r, a.g * c.g, a.b * c.b};
    Rgb mean{1, 1, 1};
    std::optional<std::string> path = find_texture(texture_dir, name);
    if (!path) {
      notes->push_back("texture '" + name + "' not found: its material's albedo is Di alone");
    } else if (std::string why = mean_texture_color(*path, &mean); !why.empty()) {
      notes->push_back("texture '" + name + "': " + why + ": its material's albedo is Di alone");
      mean = {1, 1, 1};
    }
    cache->push_back({name, mean});
    a = {a.r * mean.r, a.g * mean.g, a.b * mean.b};
  }
  auto clamp01 = [](double v) { return std::isfinite(v) ? std::min(1.0, std::max(0.0, v)) : 0.0; };
  return {clamp01(a.r), clamp01(a.g), clamp01(a.b)};
}

} // namespace

BakeScene build_scene(const Document& doc, const std::string& texture_dir, std::vector<std::string>* notes) {
  BakeScene scene;
  Document shape = shape_of(doc);
  normals(shape, NormalsOptions{});

  size_t triangles = 0;
  for (const Object& o : doc.objects)
    triangles += o.triangle_count();
  scene.triangles.reserve(triangles);
  scene.soup.indices.reserve(3 * triangles);
  scene.corner_normals.reserve(9 * triangles);
  scene.albedo.reserve(triangles);

  std::vector<std::pair<std::string, Rgb>> texture_cache;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (uint32_t oi = 0; oi < shape.objects.size(); ++oi) {
    const Object& s = shape.objects[oi];
    const Object& o = doc.objects[oi];
    scene.object_first.push_back(static_cast<uint32_t>(scene.triangles.size()));
    const uint32_t base = static_cast<uint32_t>(scene.soup.positions.size() / 3);
    for (const Vec3& p : s.positions) {
      const float c[3] = {p.x, p.y, p.z};
      for (int k = 0; k < 3; ++k) {
        scene.soup.positions.push_back(c[k]);
        lo[k] = std::min(lo[k], double(c[k]));
        hi[k] = std::max(hi[k], double(c[k]));
      }
    }
    for (uint32_t gi = 0; gi < s.groups.size(); ++gi) {
      const Group& g = s.groups[gi];
      const Rgb albedo =
          material_albedo(group_material(doc, o, o.groups[gi]), texture_dir, notes, &texture_cache);
      for (uint32_t ti = 0; ti < g.triangles.size(); ++ti) {
        scene.triangles.push_back({oi, gi, ti});
        for (int k = 0; k < 3; ++k) {
          scene.soup.indices.push_back(base + g.triangles[ti].v[k]);
          const Vec3& n = s.normals[g.normal_indices[ti][k]];
          scene.corner_normals.insert(scene.corner_normals.end(), {n.x, n.y, n.z});
        }
        scene.albedo.push_back(albedo);
      }
    }
  }
  scene.object_first.push_back(static_cast<uint32_t>(scene.triangles.size()));
  double d2 = 0;
  for (int k = 0; k < 3; ++k)
    if (hi[k] >= lo[k]) d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  scene.diagonal = d2 > 0 && std::isfinite(d2) ? std::sqrt(d2) : 1.0;
  return scene;
}

} // namespace aam::filters::baker
