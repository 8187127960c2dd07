// Procedural AAM documents (see generators.h).
#include "generators.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace aam::testing {

namespace {

/// SplitMix64: a small, portable, well-mixed generator. Floats are built from
/// its integer output, so every platform produces the same documents.
class Rng {
public:
  explicit Rng(uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}

  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1), 24 random bits (exact in float).
  float unit() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
  float range(float lo, float hi) { return lo + (hi - lo) * unit(); }
  uint32_t below(uint32_t n) { return static_cast<uint32_t>(next() % n); }

private:
  uint64_t state_;
};

/// A stateless hash of a position in a grid, for values that must not depend
/// on generation order.
uint64_t hash3(uint64_t a, uint64_t b, uint64_t c) {
  Rng r(a * 0x100000001B3ull ^ (b << 21) ^ (c << 42) ^ b ^ (c >> 22));
  return r.next();
}

Color random_color(Rng& rng) {
  return {rng.unit(), rng.unit(), rng.unit()};
}

/// A texture block with every tag; `channel` only for lighting maps.
Texture make_texture(Rng& rng, std::string file, bool lighting_map) {
  Texture t;
  t.file = std::move(file);
  t.filtering = "PYRAMIDAL";
  if (lighting_map) t.channel = 5;
  t.intensity = 1.0f;
  t.u_angle = 0.0f;
  t.v_angle = 0.0f;
  t.w_angle = rng.range(-180.0f, 180.0f);
  t.u_offset = rng.range(-1.0f, 1.0f);
  t.v_offset = rng.range(-1.0f, 1.0f);
  t.u_tiling = lighting_map ? 1.0f : static_cast<float>(1 + rng.below(4));
  t.v_tiling = lighting_map ? 1.0f : static_cast<float>(1 + rng.below(4));
  return t;
}

Material make_standard(Rng& rng, int32_t id, std::string name, bool primary, bool secondary,
                       const std::string& texture_stem) {
  Material m;
  m.id = id;
  m.name = std::move(name);
  m.class_name = "Standard";
  m.ambient = random_color(rng);
  m.diffuse = random_color(rng);
  m.specular = random_color(rng);
  m.transparency = 0.0f;
  m.shininess = rng.unit();
  m.primary.flag = primary ? Flag::Yes : Flag::No;
  if (primary) m.primary.texture = make_texture(rng, texture_stem + "_diffuse.png", false);
  m.secondary.flag = secondary ? Flag::Yes : Flag::No;
  if (secondary) m.secondary.texture = make_texture(rng, texture_stem + "_lightmap.jpg", true);
  return m;
}

/// The charts of one UV layer along one axis of an n-cell grid: charts of
/// `size` cells, the first one shortened by `shift`. Each chart has its own
/// texture vertices, so chart boundaries are seams.
struct AxisCharts {
  std::vector<uint32_t> chart_of_cell; ///< n entries
  std::vector<uint32_t> first_cell;    ///< per chart
  std::vector<uint32_t> points;        ///< per chart: cells + 1

  /// Must: shift < size.
  AxisCharts(uint32_t n, uint32_t size, uint32_t shift) {
    for (uint32_t i = 0; i < n; ++i) {
      if (i == 0 || (i + shift) % size == 0) {
        first_cell.push_back(i);
        points.push_back(1);
      }
      chart_of_cell.push_back(static_cast<uint32_t>(first_cell.size() - 1));
      ++points.back();
    }
  }
};

/// One UV layer of the large mesh: texture vertices per chart, appended to
/// `tex`, and the index of grid point (i, j) as seen from cell (ci, cj).
class UvLayer {
public:
  UvLayer(uint32_t nx, uint32_t ny, uint32_t size, uint32_t shift, float jitter, Rng& rng,
          std::vector<Vec2>& tex)
      : ax_(nx, size, shift), ay_(ny, size, shift) {
    const size_t cx = ax_.first_cell.size(), cy = ay_.first_cell.size();
    base_.resize(cx * cy);
    for (size_t ky = 0; ky < cy; ++ky) {
      for (size_t kx = 0; kx < cx; ++kx) {
        base_[ky * cx + kx] = static_cast<uint32_t>(tex.size());
        const uint32_t px = ax_.points[kx], py = ay_.points[ky];
        // Each chart is packed in its own square of the unit square.
        const float u0 = static_cast<float>(kx) / static_cast<float>(cx);
        const float v0 = static_cast<float>(ky) / static_cast<float>(cy);
        const float su = 1.0f / static_cast<float>(cx) / static_cast<float>(px);
        const float sv = 1.0f / static_cast<float>(cy) / static_cast<float>(py);
        for (uint32_t y = 0; y < py; ++y)
          for (uint32_t x = 0; x < px; ++x)
            tex.push_back({u0 + su * (static_cast<float>(x) + jitter * rng.unit()),
                           v0 + sv * (static_cast<float>(y) + jitter * rng.unit())});
      }
    }
  }

  /// Texture vertex of grid point (i, j) within the charts of cell (ci, cj).
  uint32_t index(uint32_t ci, uint32_t cj, uint32_t i, uint32_t j) const {
    const uint32_t kx = ax_.chart_of_cell[ci], ky = ay_.chart_of_cell[cj];
    const uint32_t lx = i - ax_.first_cell[kx], ly = j - ay_.first_cell[ky];
    return base_[ky * ax_.first_cell.size() + kx] + ly * ax_.points[kx] + lx;
  }

private:
  AxisCharts ax_, ay_;
  std::vector<uint32_t> base_;
};

} // namespace

Document make_large_mesh(size_t target_triangles, uint32_t seed) {
  Rng rng(seed);
  Document doc;
  doc.header = Header::Mesh;
  doc.smoothing_groups_enabled = true;
  doc.frame_count = 1;
  doc.animation_mode = AnimationMode::None;
  doc.frame_labels = {0};

  constexpr int kSubs = 4;
  Material multi;
  multi.id = 0;
  multi.name = "Terrain Multi";
  multi.class_name = "Multi";
  multi.sub_materials.emplace();
  for (int s = 0; s < kSubs; ++s)
    multi.sub_materials->push_back(
        make_standard(rng, s, "Terrain " + std::to_string(s), true, true, "terrain" + std::to_string(s)));
  doc.materials.push_back(std::move(multi));

  // Smallest nx x ny grid, nearly square, with 2 * nx * ny >= target.
  const size_t quads = std::max<size_t>(1, (target_triangles + 1) / 2);
  const uint32_t nx = static_cast<uint32_t>(std::max<double>(1.0, std::ceil(std::sqrt(double(quads)))));
  const uint32_t ny = static_cast<uint32_t>((quads + nx - 1) / nx);

  Object& obj = doc.objects.emplace_back();
  obj.id = 0;
  obj.name = "Terrain";
  obj.parent = -1;
  obj.material_id = 0;

  const float cell = 0.05f;
  obj.positions.reserve(size_t(nx + 1) * (ny + 1));
  for (uint32_t j = 0; j <= ny; ++j) {
    for (uint32_t i = 0; i <= nx; ++i) {
      const uint64_t h = hash3(seed, i, j);
      const float jx = static_cast<float>(h & 0xFFFF) / 65536.0f - 0.5f;
      const float jy = static_cast<float>((h >> 16) & 0xFFFF) / 65536.0f - 0.5f;
      const float height = static_cast<float>((h >> 32) & 0xFFFFF) / 1048576.0f;
      obj.positions.push_back({(static_cast<float>(i) + 0.3f * jx) * cell - 0.5f * cell * nx,
                               height * 2.0f - 1.0f + 0.01f * static_cast<float>(i % 17),
                               (static_cast<float>(j) + 0.3f * jy) * cell - 0.5f * cell * ny});
    }
  }
  auto vertex = [&](uint32_t i, uint32_t j) { return j * (nx + 1) + i; };

  const UvLayer layer0(nx, ny, 8, 0, 0.25f, rng, obj.tex_coords);
  const UvLayer layer1(nx, ny, 12, 5, 0.0f, rng, obj.tex_coords);

  const uint32_t bands = std::min<uint32_t>(6, ny);
  obj.groups.resize(bands);
  for (uint32_t b = 0; b < bands; ++b) {
    Group& g = obj.groups[b];
    g.id = static_cast<int32_t>(b % kSubs);
    const uint32_t row0 = static_cast<uint32_t>(uint64_t(ny) * b / bands);
    const uint32_t row1 = static_cast<uint32_t>(uint64_t(ny) * (b + 1) / bands);
    const size_t n = size_t(row1 - row0) * nx * 2;
    g.triangles.reserve(n);
    g.tex[0].reserve(n);
    g.tex[1].reserve(n);
    for (uint32_t j = row0; j < row1; ++j) {
      for (uint32_t i = 0; i < nx; ++i) {
        const uint32_t region = (i / 16) * 131 + (j / 16) * 7 + seed;
        const uint32_t kind = region % 5;
        const uint32_t bit = region % 32;
        const uint32_t mask = kind == 0 ? 0u : kind == 1 ? (1u << bit) | (1u << ((bit + 1) % 32)) : 1u << bit;
        // Quad corners a (i,j), b (i+1,j), c (i+1,j+1), d (i,j+1), split along a-c.
        const uint32_t ci[4] = {i, i + 1, i + 1, i}, cj[4] = {j, j, j + 1, j + 1};
        const int corners[2][3] = {{0, 1, 2}, {0, 2, 3}};
        for (const auto& tri : corners) {
          Triangle t;
          TexTriangle t0, t1;
          for (int k = 0; k < 3; ++k) {
            const int c = tri[k];
            t.v[k] = vertex(ci[c], cj[c]);
            t0[k] = layer0.index(i, j, ci[c], cj[c]);
            t1[k] = layer1.index(i, j, ci[c], cj[c]);
          }
          t.smoothing = mask;
          g.triangles.push_back(t);
          g.tex[0].push_back(t0);
          g.tex[1].push_back(t1);
        }
      }
    }
  }
  return doc;
}

namespace {

/// A jittered box of 8 vertices and 12 triangles around `center`, in one new
/// group; with `streams` > 0, 4 texture vertices per face and that many TI:
/// lines per triangle.
void add_box(Object& obj, Rng& rng, Vec3 center, float size, int streams, int32_t group_id) {
  const uint32_t base = static_cast<uint32_t>(obj.positions.size());
  for (int k = 0; k < 8; ++k) {
    const float sx = (k & 1) ? 1.0f : -1.0f, sy = (k & 2) ? 1.0f : -1.0f, sz = (k & 4) ? 1.0f : -1.0f;
    obj.positions.push_back({center.x + sx * size * rng.range(0.9f, 1.1f),
                             center.y + sy * size * rng.range(0.9f, 1.1f),
                             center.z + sz * size * rng.range(0.9f, 1.1f)});
  }
  // Faces as quads of corner numbers (bit 0 = +x, bit 1 = +y, bit 2 = +z).
  const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  Group& g = obj.groups.emplace_back();
  g.id = group_id;
  for (const auto& f : faces) {
    const uint32_t tex_base = static_cast<uint32_t>(obj.tex_coords.size());
    if (streams > 0) {
      obj.tex_coords.push_back({0.0f, 0.0f});
      obj.tex_coords.push_back({1.0f, 0.0f});
      obj.tex_coords.push_back({1.0f, 1.0f});
      obj.tex_coords.push_back({rng.unit(), 1.0f});
    }
    const uint32_t mask = 1u << rng.below(32);
    for (const auto& tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      Triangle t;
      TexTriangle tt;
      for (int k = 0; k < 3; ++k) {
        t.v[k] = base + f[tri[k]];
        tt[k] = tex_base + static_cast<uint32_t>(tri[k]);
      }
      t.smoothing = mask;
      g.triangles.push_back(t);
      for (int s = 0; s < streams; ++s)
        g.tex[s].push_back(tt);
    }
  }
}

Track make_track(Rng& rng, TrackKind kind, int frame_count) {
  Track t;
  t.kind = kind;
  const int keys = 3 + static_cast<int>(rng.below(4)); // 3..6
  const int floats = track_floats_per_key(kind);
  int frame = static_cast<int>(rng.below(5));
  for (int k = 0; k < keys; ++k) {
    t.frames.push_back(std::min(frame, frame_count));
    frame += 1 + static_cast<int>(rng.below(static_cast<uint32_t>(frame_count / keys)));
    for (int i = 0; i < floats; ++i)
      t.values.push_back(rng.range(-10.0f, 10.0f));
    if (track_has_flag(kind)) t.flags.push_back(static_cast<int32_t>(rng.below(2)));
  }
  return t;
}

} // namespace

Document make_character_all_tracks(uint32_t seed) {
  Rng rng(seed);
  Document doc;
  doc.header = Header::Character;
  doc.smoothing_groups_enabled = true;
  doc.frame_count = 100;
  doc.animation_mode = AnimationMode::Keyframe;
  doc.frame_labels = {0};

  doc.materials.push_back(make_standard(rng, 0, "Skin", true, false, "skin"));
  Material shell = make_standard(rng, 1, "Armor_mtl [Armor]", false, true, "armor");
  shell.class_name = "Shell Material";
  shell.wire_size = 1.0f;
  shell.shading = "BLINN";
  doc.materials.push_back(std::move(shell));

  using K = TrackKind;
  struct Bone {
    const char* name;
    int32_t parent;
    int32_t material;
    std::vector<TrackKind> tracks; ///< empty: Anim_Ctrl: N
  };
  const Bone bones[] = {
      {"Bip01", -1, -1, {K::PsBez, K::RtBez, K::ScBez}},
      {"Bip01 Pelvis", 0, 0, {K::PsSam, K::RtSam, K::ScSam}},
      {"Bip01 Spine", 1, 1, {K::RtTcb, K::RtIPA, K::PsSam}},
      {"Bip01 Head", 2, 0, {K::PsBez, K::RtBez, K::ScBez, K::PsSam, K::RtSam, K::ScSam, K::RtTcb, K::RtIPA}},
      {"Sword", -1, 1, {}},
  };
  for (int32_t id = 0; id < 5; ++id) {
    const Bone& b = bones[id];
    Object& o = doc.objects.emplace_back();
    o.id = id;
    o.name = b.name;
    o.parent = b.parent;
    std::array<float, 7> pivot{};
    for (int k = 0; k < 3; ++k)
      pivot[k] = rng.range(-50.0f, 50.0f);
    // A unit quaternion; its components are whatever float division gives.
    float q[4], len = 0;
    for (float& c : q) {
      c = rng.range(-1.0f, 1.0f);
      len += c * c;
    }
    len = std::sqrt(len);
    for (int k = 0; k < 4; ++k)
      pivot[3 + k] = q[k] / len;
    o.pivot = pivot;
    o.mirror = id == 4 ? 1 : 0;
    std::array<float, 15> tm{};
    for (float& v : tm)
      v = rng.range(-2.0f, 2.0f);
    tm[12] = tm[13] = tm[14] = 1.0f; // unit scale
    o.transform = tm;
    o.material_id = b.material;
    if (id % 2 == 0) o.user_prop = id == 0 ? "(null)" : "bone = true";
    if (id != 4) o.skin.flag = Flag::No;
    const int streams = b.material < 0 ? 0 : 1; // each material has exactly one texture layer
    add_box(o, rng, {pivot[0], pivot[1], pivot[2]}, 1.0f + static_cast<float>(id), streams,
            b.material < 0 ? 0 : b.material);
    o.anim_ctrl = b.tracks.empty() ? Flag::No : Flag::Yes;
    for (TrackKind kind : b.tracks)
      o.tracks.push_back(make_track(rng, kind, doc.frame_count));
  }
  return doc;
}

namespace {

Material make_nested(Rng& rng, int32_t id, int depth, int fanout, const std::string& path) {
  if (depth == 0) return make_standard(rng, id, "Leaf " + path, true, true, "leaf" + path);
  Material m;
  m.id = id;
  m.name = "Multi " + path;
  m.class_name = "Multi";
  m.sub_materials.emplace();
  for (int s = 0; s < fanout; ++s)
    m.sub_materials->push_back(make_nested(rng, s, depth - 1, fanout, path + "." + std::to_string(s)));
  return m;
}

} // namespace

Document make_nested_multimaterial(int depth, int fanout) {
  Rng rng(static_cast<uint64_t>(depth) * 1000 + static_cast<uint64_t>(fanout));
  Document doc;
  doc.header = Header::Mesh;
  doc.materials.push_back(make_nested(rng, 0, depth, fanout, "0"));
  doc.materials.push_back(make_standard(rng, 1, "Plain", false, false, "plain"));

  doc.objects.reserve(2); // references to both objects stay valid
  Object& o = doc.objects.emplace_back();
  o.id = 0;
  o.name = "Nested";
  o.material_id = 0;
  const int groups = depth == 0 ? 1 : fanout;
  for (int g = 0; g < groups; ++g) {
    const float x = static_cast<float>(g) * 2.0f;
    const uint32_t v = static_cast<uint32_t>(o.positions.size());
    const uint32_t t = static_cast<uint32_t>(o.tex_coords.size());
    o.positions.push_back({x, 0.0f, 0.0f});
    o.positions.push_back({x + 1.0f, 0.0f, 0.0f});
    o.positions.push_back({x + 1.0f, 1.0f, rng.unit()});
    o.positions.push_back({x, 1.0f, 0.0f});
    for (int k = 0; k < 4; ++k)
      o.tex_coords.push_back({rng.unit(), rng.unit()});
    Group& grp = o.groups.emplace_back();
    grp.id = depth == 0 ? 0 : g;
    grp.triangles.push_back({{v, v + 1, v + 2}, 1});
    grp.triangles.push_back({{v, v + 2, v + 3}, 1});
    grp.tex[0] = {{t, t + 1, t + 2}, {t, t + 2, t + 3}};
    grp.tex[1] = {{t + 3, t + 2, t + 1}, {t + 3, t + 1, t}}; // a different mapping for the lighting map
  }

  Object& plain = doc.objects.emplace_back();
  plain.id = 1;
  plain.name = "Plain";
  plain.material_id = 1;
  plain.positions = {{0.0f, 0.0f, -1.0f}, {1.0f, 0.0f, -1.0f}, {0.0f, 1.0f, -1.0f}};
  Group& g = plain.groups.emplace_back();
  g.id = 1;
  g.triangles.push_back({{0, 1, 2}, 0});
  return doc;
}

Document make_full_animation(int frames, size_t vertices, uint32_t seed) {
  Rng rng(seed);
  Document doc;
  doc.header = Header::MeshMultiframe;
  doc.frame_count = frames;
  doc.animation_mode = AnimationMode::Full;
  doc.frame_labels.clear();
  for (int f = 0; f < frames; ++f)
    doc.frame_labels.push_back(f);
  doc.materials.push_back(make_standard(rng, 0, "Flag", true, false, "flag"));

  doc.objects.reserve(2); // references to both objects stay valid
  Object& strip = doc.objects.emplace_back();
  strip.id = 0;
  strip.name = "Flag Strip";
  strip.material_id = 0;
  strip.user_prop = "(null)";
  for (size_t i = 0; i < vertices; ++i) {
    const float x = static_cast<float>(i / 2) * 0.1f;
    const float y = (i % 2) ? 1.0f : 0.0f;
    strip.positions.push_back({x, y, rng.range(-0.01f, 0.01f)});
    strip.tex_coords.push_back({x / (static_cast<float>(vertices) * 0.05f + 0.1f), y});
  }
  Group& g = strip.groups.emplace_back();
  g.id = 0;
  for (uint32_t i = 0; i + 2 < vertices; ++i) {
    // Alternate the winding so that every triangle faces the same way.
    Triangle t = (i % 2) ? Triangle{{i + 1, i, i + 2}, 1} : Triangle{{i, i + 1, i + 2}, 1};
    g.triangles.push_back(t);
    g.tex[0].push_back(t.v);
  }

  Object& anchor = doc.objects.emplace_back();
  anchor.id = 1;
  anchor.name = "Anchor";
  anchor.parent = 0;
  anchor.positions = {{-1.0f, 0.0f, 0.0f}, {-1.0f, 1.0f, 0.0f}, {-1.5f, 0.5f, 0.0f}};
  anchor.groups.emplace_back().triangles.push_back({{0, 1, 2}, 0});

  for (Object* o : {&strip, &anchor}) {
    for (int f = 1; f < frames; ++f) {
      std::vector<Vec3>& p = o->frame_positions.emplace_back(o->positions);
      const float phase = static_cast<float>(f) / static_cast<float>(frames);
      for (Vec3& v : p) {
        v.z += phase * v.x * 0.5f + rng.range(-0.001f, 0.001f);
        v.y += rng.range(-0.001f, 0.001f);
      }
    }
  }
  return doc;
}

} // namespace aam::testing
