// Checks shared by the weld, compact and cleanup tests: what a triangle
// renders as (computed from the document, independently of the filters),
// exact collinearity by rational arithmetic, and validity + round trips.
#pragma once

#include <aam/aamio.h>

// note: GCC 12 reports a false -Wmaybe-uninitialized inside cpp_int's
// inlined zero constant; the header is third-party.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/multiprecision/cpp_int.hpp>
#pragma GCC diagnostic pop
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace aam::testing {

/// A float as text, 0.0 and -0.0 alike (they render alike).
inline std::string float_text(float f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%a", static_cast<double>(f == 0.0f ? 0.0f : f));
  return buf;
}

inline std::string vec_text(const Vec3& v) {
  return float_text(v.x) + "," + float_text(v.y) + "," + float_text(v.z);
}

/// The rendering fields of a material, as text (names and numbers left out).
inline std::string material_text(const Material* m) {
  if (!m) return "none";
  std::string s = m->class_name.value_or("?");
  auto color = [&](const std::optional<Color>& c) {
    s += c ? "|" + float_text(c->r) + "," + float_text(c->g) + "," + float_text(c->b) : "|-";
  };
  color(m->ambient);
  color(m->diffuse);
  color(m->specular);
  s += "|" + (m->transparency ? float_text(*m->transparency) : "-");
  s += "|" + (m->shininess ? float_text(*m->shininess) : "-");
  for (const TextureSlot* t : {&m->primary, &m->secondary}) {
    s += "|tex" + std::to_string(static_cast<int>(t->flag));
    if (t->flag == Flag::Yes)
      s += ":" + t->texture.file.value_or("") + ":" + std::to_string(t->texture.channel.value_or(-1));
  }
  if (m->sub_materials) {
    s += "|subs[";
    for (const Material& sub : *m->sub_materials)
      s += material_text(&sub) + ";";
    s += "]";
  }
  return s;
}

struct KeyOptions {
  bool all_frames = true;       ///< positions of every Full frame, not only frame 0
  bool tex_coords = true;       ///< the UV of each corner per layer
  bool material = true;         ///< the (sub-)material the triangle renders with
  bool smoothing = true;        ///< the smoothing mask
  bool skip_degenerate = false; ///< leave out triangles whose corners are collinear in every frame
};

/// Whether three points are collinear (two or three coinciding included), in
/// exact rational arithmetic on the floats.
inline bool rational_collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  using Q = boost::multiprecision::cpp_rational;
  const Q ux = Q(b.x) - Q(a.x), uy = Q(b.y) - Q(a.y), uz = Q(b.z) - Q(a.z);
  const Q vx = Q(c.x) - Q(a.x), vy = Q(c.y) - Q(a.y), vz = Q(c.z) - Q(a.z);
  return uy * vz - uz * vy == 0 && uz * vx - ux * vz == 0 && ux * vy - uy * vx == 0;
}

inline const std::vector<Vec3>& frame_of(const Object& o, size_t f) {
  return f == 0 ? o.positions : o.frame_positions[f - 1];
}

/// One key per triangle of the document, sorted: the object name, then
/// (options) the material, the mask, and the three corners (positions, UVs)
/// rotated so the smallest corner comes first (the winding is kept).
inline std::vector<std::string> triangle_keys(const Document& doc, const KeyOptions& options = {}) {
  std::vector<std::string> keys;
  for (const Object& o : doc.objects) {
    const size_t frames = options.all_frames ? o.frame_positions.size() + 1 : 1;
    for (const Group& g : o.groups) {
      const Material* m = group_material(doc, o, g);
      const int streams = g.tex_stream_count();
      for (size_t t = 0; t < g.triangles.size(); ++t) {
        const Triangle& tri = g.triangles[t];
        if (options.skip_degenerate) {
          bool degenerate = true;
          for (size_t f = 0; f < o.frame_positions.size() + 1 && degenerate; ++f) {
            const std::vector<Vec3>& p = frame_of(o, f);
            degenerate = rational_collinear(p[tri.v[0]], p[tri.v[1]], p[tri.v[2]]);
          }
          if (degenerate) continue;
        }
        std::string corner[3];
        for (int k = 0; k < 3; ++k) {
          for (size_t f = 0; f < frames; ++f)
            corner[k] += vec_text(frame_of(o, f)[tri.v[k]]) + "/";
          if (options.tex_coords)
            for (int s = 0; s < streams; ++s) {
              const Vec2 uv = o.tex_coords[g.tex[s][t][k]];
              corner[k] += "L" + std::to_string(texture_layer_of_stream(m, streams, s)) + ":" +
                           float_text(uv.x) + "," + float_text(uv.y) + "/";
            }
        }
        const int first = static_cast<int>(std::min_element(corner, corner + 3) - corner);
        std::string key = o.name + "#";
        if (options.material) key += material_text(m) + "#";
        if (options.smoothing) key += std::to_string(tri.smoothing) + "#";
        for (int k = 0; k < 3; ++k)
          key += corner[(first + k) % 3] + "|";
        keys.push_back(std::move(key));
      }
    }
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

/// Every output must be valid and survive the writer: text and binary read
/// back to the same document (normals are not part of AAM files, so they
/// are left out of the comparison).
inline void expect_valid_round_trip(const Document& doc) {
  ASSERT_EQ(check_document(doc), "");
  Document expected = doc;
  for (Object& o : expected.objects) {
    o.normals.clear();
    for (Group& g : o.groups)
      g.normal_indices.clear();
  }
  for (Encoding e : {Encoding::Text, Encoding::Binary}) {
    WriteOptions w;
    w.encoding = e;
    const std::string bytes = write_string(doc, w);
    ReadResult r = read_memory(bytes);
    ASSERT_TRUE(r.ok()) << (r.error() ? r.error()->format() : "");
    EXPECT_EQ(first_difference(expected, *r.document), "") << encoding_name(e);
  }
}

/// Frame count and per-frame vertex counts of a Full document.
inline void expect_frames(const Document& doc, size_t frames) {
  ASSERT_EQ(doc.animation_mode, AnimationMode::Full);
  EXPECT_EQ(doc.frame_labels.size(), frames);
  for (const Object& o : doc.objects) {
    ASSERT_EQ(o.frame_positions.size() + 1, frames) << o.name;
    for (const std::vector<Vec3>& f : o.frame_positions)
      EXPECT_EQ(f.size(), o.positions.size()) << o.name;
  }
}

/// A deterministic generator (splitmix64), independent of the library.
class TestRng {
public:
  explicit TestRng(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  float range(float lo, float hi) { return lo + static_cast<float>(unit()) * (hi - lo); }
  size_t below(size_t n) { return static_cast<size_t>(next() % n); }

private:
  uint64_t state_;
};

} // namespace aam::testing
