// The OBJ writer (see obj_writer.h).
//
// note: written here rather than through OpenMesh: OpenMesh 9.0's exporter
// interface (BaseExporter) offers a normal per vertex and per face, none per
// halfedge, and its OBJ writer writes one `vn` per vertex, indexed like the
// vertex. Per-corner normals through it would need every vertex split by
// normal first, turning a flat-shaded cube's 8 `v` into 24 `v` and 24 `vn`,
// where OBJ indexes normals per corner natively (8 `v`, 6 `vn`). The layout
// follows OpenMesh's writer: a header comment, 9 significant digits (enough
// to read back every float exactly).
#include "obj_writer.h"

#include <aam/hash.h>
#include <aam/queries.h>

#include <cstring>
#include <unordered_map>

#include <fmt/format.h>

namespace aam::interop {

namespace {

/// The bits of a float compared as a number (-0.0 as 0.0).
uint32_t value_bits(float f) {
  f += 0.0f;
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

struct Key3 {
  uint32_t a, b, c;
  bool operator==(const Key3& o) const { return a == o.a && b == o.b && c == o.c; }
};
struct Key3Hash {
  size_t operator()(const Key3& k) const {
    return static_cast<size_t>(mix64((uint64_t(k.a) << 32 | k.b) ^ mix64(uint64_t(k.c) + 1)));
  }
};

} // namespace

std::string obj_text(const Document& doc, bool normals) {
  const bool uv = uv_layers_used(doc)[0];
  std::string head = fmt::format("# {} vertices, {} faces\n", doc.vertex_count(), doc.triangle_count());
  std::string vt, vn, f;
  auto vt_out = std::back_inserter(vt);
  auto vn_out = std::back_inserter(vn);
  auto f_out = std::back_inserter(f);
  auto v_out = std::back_inserter(head);
  std::unordered_map<uint64_t, size_t> uv_index;
  std::unordered_map<Key3, size_t, Key3Hash> normal_index;
  size_t base = 0;
  for (const Object& o : doc.objects) {
    for (const Vec3& p : o.positions)
      fmt::format_to(v_out, "v {:.9g} {:.9g} {:.9g}\n", p.x, p.y, p.z);
    for (const Group& g : o.groups) {
      const int s0 = uv ? layer_stream(doc, o, g, 0) : -1;
      for (size_t t = 0; t < g.triangles.size(); ++t) {
        f += 'f';
        for (size_t k = 0; k < 3; ++k) {
          const size_t v = base + g.triangles[t].v[k] + 1;
          fmt::format_to(f_out, " {}", v);
          if (uv) {
            // note: a group without layer 0 in a document with it gets UV
            // (0, 0), so every face has the same `f` shape.
            const Vec2 c = s0 >= 0 ? o.tex_coords[g.tex[static_cast<size_t>(s0)][t][k]] : Vec2{0, 0};
            auto [ti, new_uv] =
                uv_index.try_emplace(uint64_t(value_bits(c.x)) << 32 | value_bits(c.y), uv_index.size() + 1);
            if (new_uv) fmt::format_to(vt_out, "vt {:.9g} {:.9g}\n", c.x, c.y);
            fmt::format_to(f_out, "/{}", ti->second);
          }
          if (normals) {
            const Vec3& n = o.normals[g.normal_indices[t][k]];
            auto [ni, new_normal] = normal_index.try_emplace(
                Key3{value_bits(n.x), value_bits(n.y), value_bits(n.z)}, normal_index.size() + 1);
            if (new_normal) fmt::format_to(vn_out, "vn {:.9g} {:.9g} {:.9g}\n", n.x, n.y, n.z);
            fmt::format_to(f_out, uv ? "/{}" : "//{}", ni->second);
          }
        }
        f += '\n';
      }
    }
    base += o.positions.size();
  }
  head.reserve(head.size() + vt.size() + vn.size() + f.size());
  return head + vt + vn + f;
}

} // namespace aam::interop
