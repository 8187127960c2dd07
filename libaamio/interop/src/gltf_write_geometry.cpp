// AAM groups -> glTF primitives (see gltf_write_geometry.h).
#include "gltf_write_geometry.h"

#include <aam/queries.h>

#include <array>
#include <cmath>
#include <map>
#include <tuple>
#include <unordered_map>

namespace aam::gltf_write {

namespace {

/// What makes a corner a distinct glTF vertex: its position, normal and UV
/// indices, the triangle's smoothing mask and group id.
using CornerKey = std::array<uint32_t, 6>;

struct KeyHash {
  size_t operator()(const CornerKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t x : k)
      h = (h ^ x) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};

/// The primitive a group's triangles go to: same material and the same
/// attributes (a glTF primitive's vertices all have the same ones).
using PrimitiveKey = std::tuple<const Material*, bool, bool, bool>;

Vec3 unit(Vec3 n) {
  const double len = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
  // note: glTF requires unit normals; a zero one (a degenerate face's) gets +Z
  // rather than a NaN.
  if (!(len > 1e-30)) return {0, 0, 1};
  return {float(n.x / len), float(n.y / len), float(n.z / len)};
}

} // namespace

Status build_mesh(const Document& doc, const Object& object, Mesh* mesh) {
  mesh->primitives.clear();
  std::map<PrimitiveKey, size_t> primitive_of;
  std::vector<std::unordered_map<CornerKey, uint32_t, KeyHash>> vertex_of;
  const std::string where = "object '" + object.name + "'";
  for (const Group& g : object.groups) {
    if (g.triangles.empty()) continue;
    // _AAM_GROUP holds the id as a 16-bit two's complement value (files
    // have -1: MatID -1's groups), read back as int16.
    if (g.id < -32768 || g.id > 32767)
      return Status::invalid(where + ": group id " + std::to_string(g.id) +
                             " does not fit _AAM_GROUP (-32768..32767)");
    const int s0 = layer_stream(doc, object, g, 0), s1 = layer_stream(doc, object, g, 1);
    const bool normals = g.normal_indices.size() == g.triangles.size();
    const PrimitiveKey key{group_material(doc, object, g), s0 >= 0, s1 >= 0, normals};
    auto [it, added] = primitive_of.emplace(key, mesh->primitives.size());
    if (added) {
      Primitive p;
      p.material = std::get<0>(key);
      p.has_uv0 = s0 >= 0;
      p.has_uv1 = s1 >= 0;
      p.has_normal = normals;
      mesh->primitives.push_back(std::move(p));
      vertex_of.emplace_back();
    }
    Primitive& p = mesh->primitives[it->second];
    auto& vertices = vertex_of[it->second];
    for (size_t t = 0; t < g.triangles.size(); ++t) {
      const Triangle& tri = g.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = tri.v[k];
        const uint32_t n = normals ? g.normal_indices[t][k] : 0;
        const uint32_t t0 = s0 >= 0 ? g.tex[s0][t][k] : 0;
        const uint32_t t1 = s1 >= 0 ? g.tex[s1][t][k] : 0;
        if (v >= object.positions.size() || (normals && n >= object.normals.size()) ||
            (s0 >= 0 && t0 >= object.tex_coords.size()) || (s1 >= 0 && t1 >= object.tex_coords.size()))
          return Status::invalid(where + ", group " + std::to_string(g.id) + ", triangle " +
                                 std::to_string(t) + ": an index is out of range");
        const CornerKey ck{v, n, t0, t1, tri.smoothing, uint32_t(g.id)};
        auto [vit, fresh] = vertices.emplace(ck, uint32_t(p.vertex_count()));
        if (fresh) {
          const Vec3& pos = object.positions[v];
          p.position.insert(p.position.end(), {pos.x, pos.y, pos.z});
          if (normals) {
            const Vec3 u = unit(object.normals[n]);
            p.normal.insert(p.normal.end(), {u.x, u.y, u.z});
          }
          // glTF's UV origin is the image's top-left corner, AAM's (OpenGL's)
          // the bottom-left one.
          if (s0 >= 0) p.uv0.insert(p.uv0.end(), {object.tex_coords[t0].x, 1.0f - object.tex_coords[t0].y});
          if (s1 >= 0) p.uv1.insert(p.uv1.end(), {object.tex_coords[t1].x, 1.0f - object.tex_coords[t1].y});
          p.smoothing.insert(p.smoothing.end(),
                             {uint16_t(tri.smoothing & 0xFFFF), uint16_t(tri.smoothing >> 16)});
          p.group.push_back(uint16_t(int16_t(g.id)));
          p.source.push_back(v);
        }
        p.indices.push_back(vit->second);
      }
    }
  }
  for (Primitive& p : mesh->primitives)
    if (p.has_uv1 && !p.has_uv0) {
      p.uv0 = p.uv1;
      p.has_uv0 = p.uv0_is_copy = true;
    }
  return Status::success();
}

} // namespace aam::gltf_write
