// Drawing a document (see aam/render/render.h): the triangles of every
// object as one Embree scene, a camera framing them, one ray stream per
// picture row, shading from the group each hit triangle belongs to.
#include <aam/aamio.h>
#include <aam/raytrace.h>
#include <aam/render/render.h>

#include "camera.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace aam::render {

const image::Image* TextureCache::get(const std::string& path, std::string* error) {
  auto found = entries_.find(path);
  if (found == entries_.end()) {
    Entry entry;
    std::string read_error;
    // A file larger than decode would accept decoded is not read at all
    // (compressed pixels are smaller than decoded ones).
    std::error_code ec;
    const uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > image::kMaxDecodedBytes) {
      entry.error = path + ": " + std::to_string(size >> 20) + " MB, larger than a texture aamopt reads";
    } else if (std::optional<std::string> bytes = read_bytes(path, &read_error)) {
      Status s = image::decode(*bytes, path, &entry.image);
      if (!s.ok()) entry.error = s.message;
    } else {
      entry.error = path + ": " + (read_error.empty() ? "cannot be read" : read_error);
    }
    found = entries_.emplace(path, std::move(entry)).first;
  }
  if (!found->second.error.empty()) {
    if (error) *error = found->second.error;
    return nullptr;
  }
  return &found->second.image;
}

namespace {

/// What shading needs of one group, looked up once instead of per hit.
struct GroupShade {
  uint32_t first = 0; ///< its first triangle in the scene
  const Object* object = nullptr;
  const Group* group = nullptr;
  int uv0 = -1, uv1 = -1; ///< the TI: streams of UV layers 0 and 1, -1 = none
  const image::Image* albedo_map = nullptr;
  const image::Image* light_map = nullptr;
  float base[3] = {1, 1, 1}; ///< linear colour without a texture
  bool normals = false;
};

struct Setup {
  std::unique_ptr<raytrace::Scene> scene;
  std::vector<GroupShade> groups;
  std::vector<uint32_t> group_of; ///< scene triangle -> index in groups
  float to_eye[3] = {0, 0, 0};    ///< the head light's direction
};

float lin(float srgb) {
  return static_cast<float>(image::srgb_to_linear(srgb));
}

/// The labels texture_references uses ("Mat# 0", "Mat# 0 Sub 2"), by material.
void label_materials(const std::vector<Material>& materials, const std::string& prefix,
                     std::map<const Material*, std::string>* out) {
  for (const Material& m : materials) {
    const std::string label =
        prefix.empty() ? "Mat# " + std::to_string(m.id) : prefix + " Sub " + std::to_string(m.id);
    (*out)[&m] = label;
    if (m.sub_materials) label_materials(*m.sub_materials, label, out);
  }
}

/// Resolves and decodes the texture files groups use, one note per FN:
/// name that cannot be used.
class TextureLoader {
public:
  TextureLoader(const Document& doc, const RenderOptions& options, TextureCache* cache, RenderReport* report)
      : options_(options), cache_(cache), report_(report) {
    label_materials(doc.materials, "", &labels_);
  }

  const image::Image* load(const Material& m, int layer) {
    const TextureSlot& slot = layer == 0 ? m.primary : m.secondary;
    if (slot.flag != Flag::Yes || !slot.texture.file || slot.texture.file->empty()) return nullptr;
    const std::string& name = *slot.texture.file;
    auto known = by_name_.find(name);
    if (known != by_name_.end()) return known->second;
    const image::Image* image = nullptr;
    std::string problem;
    if (std::optional<std::string> path = find_texture(options_.texture_directory, name))
      image = cache_->get(*path, &problem);
    else
      problem = "not found in " + (options_.texture_directory.empty() ? "." : options_.texture_directory);
    if (!image) {
      TextureNote note;
      note.file = name;
      note.material = labels_[&m];
      note.layer = layer;
      note.position = slot.texture.file_position;
      note.problem = problem;
      report_->notes.push_back(std::move(note));
    }
    by_name_.emplace(name, image);
    return image;
  }

private:
  const RenderOptions& options_;
  TextureCache* cache_;
  RenderReport* report_;
  std::map<const Material*, std::string> labels_;
  std::map<std::string, const image::Image*> by_name_;
};

Status check_options(const RenderOptions& o) {
  if (o.width < 1 || o.height < 1 || o.width > RenderOptions::kMaxSide ||
      o.height > RenderOptions::kMaxSide ||
      static_cast<long long>(o.width) * o.height > RenderOptions::kMaxPixels)
    return Status::invalid("render: a picture of " + std::to_string(o.width) + "x" +
                           std::to_string(o.height) + " pixels; each side must be 1.." +
                           std::to_string(RenderOptions::kMaxSide) + ", at most " +
                           std::to_string(RenderOptions::kMaxPixels >> 20) + " Mpixels");
  if (!std::isfinite(o.azimuth) || !std::isfinite(o.elevation) || o.elevation < -90 || o.elevation > 90)
    return Status::invalid("render: the view needs a finite azimuth and an elevation in -90..90");
  return Status::success();
}

/// The scene, the shading records and the camera's light; every index the
/// shading reads is checked here, so that shading needs no checks.
Status prepare(const Document& doc, const RenderOptions& options, TextureCache* cache, RenderReport* report,
               Setup* setup, Box* box) {
  raytrace::TriangleSoup soup;
  TextureLoader textures(doc, options, cache, report);
  std::set<const image::Image*> albedo_used, light_used;
  size_t vertex_base = 0;
  for (size_t oi = 0; oi < doc.objects.size(); ++oi) {
    const Object& o = doc.objects[oi];
    const size_t nv = o.positions.size();
    if (vertex_base + nv > std::numeric_limits<uint32_t>::max())
      return Status::unsupported("render: more than 2^32 vertices");
    for (size_t gi = 0; gi < o.groups.size(); ++gi) {
      const Group& g = o.groups[gi];
      if (g.triangles.empty()) continue;
      const std::string where = "render: object " + std::to_string(oi) + " group " + std::to_string(gi);
      GroupShade s;
      s.first = static_cast<uint32_t>(soup.triangle_count());
      s.object = &o;
      s.group = &g;
      const Material* m = group_material(doc, o, g);
      const Color di = m && m->diffuse ? *m->diffuse : Color{kDefaultGrey, kDefaultGrey, kDefaultGrey};
      s.base[0] = lin(di.r), s.base[1] = lin(di.g), s.base[2] = lin(di.b);
      if (options.lightmap == Lightmap::Only) s.base[0] = s.base[1] = s.base[2] = 1;
      s.uv0 = layer_stream(doc, o, g, 0);
      s.uv1 = layer_stream(doc, o, g, 1);
      for (int k = 0; k < 2; ++k) {
        if (g.tex[k].empty()) continue;
        if (g.tex[k].size() != g.triangles.size())
          return Status::invalid(where + ": a TI: stream not sized like its triangles");
        for (const TexTriangle& t : g.tex[k])
          for (uint32_t i : t)
            if (i >= o.tex_coords.size()) return Status::invalid(where + ": a TI: index beyond TV_List");
      }
      if (s.uv0 >= 0 && g.tex[s.uv0].empty()) s.uv0 = -1;
      if (s.uv1 >= 0 && g.tex[s.uv1].empty()) s.uv1 = -1;
      if (m && s.uv0 >= 0 && options.lightmap != Lightmap::Only) s.albedo_map = textures.load(*m, 0);
      if (m && s.uv1 >= 0 && options.lightmap != Lightmap::Off) s.light_map = textures.load(*m, 1);
      if (s.albedo_map) albedo_used.insert(s.albedo_map);
      if (s.light_map) light_used.insert(s.light_map);
      s.normals = !g.normal_indices.empty();
      if (s.normals) {
        if (g.normal_indices.size() != g.triangles.size())
          return Status::invalid(where + ": normal indices not sized like its triangles");
        for (const auto& t : g.normal_indices)
          for (uint32_t i : t)
            if (i >= o.normals.size()) return Status::invalid(where + ": a normal index beyond the normals");
      } else {
        ++report->flat_groups;
      }
      for (const Triangle& t : g.triangles)
        for (uint32_t i : t.v) {
          if (i >= nv) return Status::invalid(where + ": a vertex index beyond V_List");
          soup.indices.push_back(static_cast<uint32_t>(vertex_base + i));
          box->add(o.positions[i]);
        }
      setup->group_of.resize(soup.triangle_count(), static_cast<uint32_t>(setup->groups.size()));
      setup->groups.push_back(s);
    }
    soup.positions.reserve(soup.positions.size() + 3 * nv);
    for (const Vec3& p : o.positions) {
      soup.positions.push_back(p.x);
      soup.positions.push_back(p.y);
      soup.positions.push_back(p.z);
    }
    vertex_base += nv;
  }
  if (soup.triangle_count() > std::numeric_limits<uint32_t>::max())
    return Status::unsupported("render: more than 2^32 triangles");
  // Notes in file order (of their FN: tags), not in the order groups use them.
  std::stable_sort(
      report->notes.begin(), report->notes.end(),
      [](const TextureNote& a, const TextureNote& b) { return a.position.offset < b.position.offset; });
  report->triangles = soup.triangle_count();
  report->textures = albedo_used.size();
  report->lighting_maps = light_used.size();
  std::string error;
  setup->scene = raytrace::Scene::build(soup, &error);
  if (!setup->scene) return Status::unsupported("render: " + error);
  return Status::success();
}

/// Bilinear sample of `image` at (u, v), wrapping (repeat) at the edges, as
/// linear RGB. v = 0 is the image's bottom row (the 3ds Max and OpenGL
/// convention AAM UVs follow), texel centres at half-integers.
void sample(const image::Image& image, float u, float v, float out[3]) {
  const int w = image.width, h = image.height, c = image.channels;
  const double fu = u - std::floor(static_cast<double>(u)), fv = v - std::floor(static_cast<double>(v));
  const double x = fu * w - 0.5, y = (1 - fv) * h - 0.5;
  const double x0f = std::floor(x), y0f = std::floor(y);
  const float ax = static_cast<float>(x - x0f), ay = static_cast<float>(y - y0f);
  const int x0 = (static_cast<int>(x0f) % w + w) % w, y0 = (static_cast<int>(y0f) % h + h) % h;
  const int x1 = (x0 + 1) % w, y1 = (y0 + 1) % h;
  const float* p00 = image.at(x0, y0);
  const float* p10 = image.at(x1, y0);
  const float* p01 = image.at(x0, y1);
  const float* p11 = image.at(x1, y1);
  const float w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay, w11 = ax * ay;
  for (int k = 0; k < 3; ++k) {
    const int ch = c >= 3 ? k : 0; // grey (and grey + alpha) for all three
    out[k] = w00 * p00[ch] + w10 * p10[ch] + w01 * p01[ch] + w11 * p11[ch];
  }
}

/// The linear colour seen along `ray` at `hit`.
void shade(const Setup& setup, const raytrace::Ray& ray, const raytrace::Hit& hit, float out[3]) {
  const GroupShade& s = setup.groups[setup.group_of[hit.triangle]];
  const uint32_t k = hit.triangle - s.first;
  const float b0 = 1 - hit.u - hit.v, b1 = hit.u, b2 = hit.v;

  float albedo[3] = {s.base[0], s.base[1], s.base[2]};
  if (s.albedo_map) {
    const TexTriangle& t = s.group->tex[s.uv0][k];
    const std::vector<Vec2>& tv = s.object->tex_coords;
    sample(*s.albedo_map, b0 * tv[t[0]].x + b1 * tv[t[1]].x + b2 * tv[t[2]].x,
           b0 * tv[t[0]].y + b1 * tv[t[1]].y + b2 * tv[t[2]].y, albedo);
  }
  if (s.light_map) {
    const TexTriangle& t = s.group->tex[s.uv1][k];
    const std::vector<Vec2>& tv = s.object->tex_coords;
    float light[3];
    sample(*s.light_map, b0 * tv[t[0]].x + b1 * tv[t[1]].x + b2 * tv[t[2]].x,
           b0 * tv[t[0]].y + b1 * tv[t[1]].y + b2 * tv[t[2]].y, light);
    for (int c = 0; c < 3; ++c)
      out[c] = albedo[c] * light[c];
    return;
  }

  // Both sides are lit: the normal is turned to the side the ray came from
  // (by the geometric normal, which knows the side for certain).
  const float* ng = hit.ng;
  const float side = ng[0] * ray.dir[0] + ng[1] * ray.dir[1] + ng[2] * ray.dir[2] > 0 ? -1.0f : 1.0f;
  float n[3] = {ng[0], ng[1], ng[2]};
  if (s.normals) {
    const std::array<uint32_t, 3>& t = s.group->normal_indices[k];
    const std::vector<Vec3>& nv = s.object->normals;
    float m[3] = {b0 * nv[t[0]].x + b1 * nv[t[1]].x + b2 * nv[t[2]].x,
                  b0 * nv[t[0]].y + b1 * nv[t[1]].y + b2 * nv[t[2]].y,
                  b0 * nv[t[0]].z + b1 * nv[t[1]].z + b2 * nv[t[2]].z};
    if (m[0] * m[0] + m[1] * m[1] + m[2] * m[2] > 0) n[0] = m[0], n[1] = m[1], n[2] = m[2];
  }
  const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  float ndl = 0;
  if (len > 0) ndl = side * (n[0] * setup.to_eye[0] + n[1] * setup.to_eye[1] + n[2] * setup.to_eye[2]) / len;
  const float light = kAmbient + (1 - kAmbient) * std::max(0.0f, ndl);
  for (int c = 0; c < 3; ++c)
    out[c] = albedo[c] * light;
}

} // namespace

Status render(const Document& doc, const RenderOptions& options, image::Image* out, RenderReport* report) {
  if (Status s = check_options(options); !s.ok()) return s;
  RenderReport local_report;
  RenderReport* rep = report ? report : &local_report;
  *rep = RenderReport{};
  TextureCache local_cache;
  TextureCache* cache = options.textures ? options.textures : &local_cache;

  Setup setup;
  Box box;
  if (Status s = prepare(doc, options, cache, rep, &setup, &box); !s.ok()) return s;
  const Camera cam = frame_box(box, options);
  for (int k = 0; k < 3; ++k)
    setup.to_eye[k] = static_cast<float>(-cam.forward[k]);

  const int w = options.width, h = options.height;
  const float background[3] = {lin(options.background.r), lin(options.background.g),
                               lin(options.background.b)};
  // Samples per pixel side: 1, or 2 at the quarter points.
  const int n = options.supersample ? 2 : 1;
  const float weight = 1.0f / static_cast<float>(n * n);
  image::Image picture(w, h, 3);
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    // One stream per row (n sub-rows of n * w rays, sub-row after
    // sub-row): neighbouring rays are coherent, and a row's stream is the
    // same whichever thread traces it.
    std::vector<raytrace::Ray> rays(static_cast<size_t>(n) * n * w);
    std::vector<raytrace::Hit> hits(rays.size());
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int sy = 0; sy < n; ++sy)
        for (int x = 0; x < w * n; ++x)
          rays[static_cast<size_t>(sy) * w * n + x] = cam.ray((x + 0.5) / n, y + (sy + 0.5) / n, w, h);
      setup.scene->intersect(rays.data(), rays.size(), hits.data());
      float* row = picture.at(0, y);
      for (int x = 0; x < w; ++x) {
        float sum[3] = {0, 0, 0};
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx) {
            const size_t i = static_cast<size_t>(sy) * w * n + static_cast<size_t>(x) * n + sx;
            float c[3] = {background[0], background[1], background[2]};
            if (hits[i].hit) shade(setup, rays[i], hits[i], c);
            sum[0] += c[0], sum[1] += c[1], sum[2] += c[2];
          }
        for (int k = 0; k < 3; ++k)
          row[3 * x + k] = n == 1 ? sum[k] : sum[k] * weight;
      }
    }
  });
  *out = std::move(picture);
  return Status::success();
}

} // namespace aam::render
