// glTF 2.0 -> AAM (see gltf.h): the scene's nodes with meshes become
// objects in world space; primitives become groups. The parts:
// gltf_read_container (GLB, JSON, buffers), gltf_read_accessors (views,
// accessors, meshopt), gltf_read_draco, gltf_read_primitive,
// gltf_read_materials, gltf_read_smoothing.
#include <aam/aamio.h>
#include <aam/gltf.h>

#include "gltf_read_accessors.h"
#include "gltf_read_container.h"
#include "gltf_read_materials.h"
#include "gltf_read_primitive.h"
#include "gltf_read_smoothing.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace aam {

namespace {

using namespace gltf_read;

/// Column-major 4x4, as glTF stores matrices.
using Mat4 = std::array<double, 16>;

constexpr Mat4 kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k)
        s += a[size_t(k * 4 + row)] * b[size_t(c * 4 + k)];
      r[size_t(c * 4 + row)] = s;
    }
  return r;
}

std::vector<double> numbers(const Where& w, const Json& node, const char* key, const std::string& path,
                            size_t count) {
  const Json* a = array_member(w, node, key, path);
  if (!a) return {};
  if (a->size() != count) w.expected(path, std::to_string(count) + " numbers", std::to_string(a->size()));
  std::vector<double> out;
  for (size_t i = 0; i < count; ++i) {
    const Json& x = (*a)[i];
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      w.expected(path + "[" + std::to_string(i) + "]", "a number", describe(x));
    out.push_back(x.get<double>());
  }
  return out;
}

/// A node's local transform: `matrix`, or T * R * S.
Mat4 local_transform(const Where& w, const Json& node, const std::string& path) {
  std::vector<double> m = numbers(w, node, "matrix", path + ".matrix", 16);
  if (!m.empty()) {
    Mat4 r;
    std::copy(m.begin(), m.end(), r.begin());
    return r;
  }
  std::vector<double> t = numbers(w, node, "translation", path + ".translation", 3);
  std::vector<double> q = numbers(w, node, "rotation", path + ".rotation", 4);
  std::vector<double> s = numbers(w, node, "scale", path + ".scale", 3);
  if (t.empty()) t = {0, 0, 0};
  if (q.empty()) q = {0, 0, 0, 1};
  if (s.empty()) s = {1, 1, 1};
  double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (len == 0) w.expected(path + ".rotation", "a unit quaternion", "0, 0, 0, 0");
  const double x = q[0] / len, y = q[1] / len, z = q[2] / len, qw = q[3] / len;
  // Rotation matrix of the unit quaternion (x, y, z, w), columns scaled.
  const double rot[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * qw), 2 * (x * z + y * qw)},
                            {2 * (x * y + z * qw), 1 - 2 * (x * x + z * z), 2 * (y * z - x * qw)},
                            {2 * (x * z - y * qw), 2 * (y * z + x * qw), 1 - 2 * (x * x + y * y)}};
  Mat4 r{};
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row)
      r[size_t(c * 4 + row)] = rot[row][c] * s[size_t(c)];
  r[12] = t[0], r[13] = t[1], r[14] = t[2], r[15] = 1;
  return r;
}

struct MeshNode {
  size_t node = 0;
  size_t mesh = 0;
  Mat4 world = kIdentity;
};

/// The nodes with a mesh, in depth-first order of the scene (`scene`, else
/// scenes[0], else every root node), with their world transforms.
std::vector<MeshNode> mesh_nodes(const Where& w, const Json& root) {
  const size_t n = top_count(root, "nodes");
  std::vector<size_t> roots;
  const size_t nscenes = top_count(root, "scenes");
  if (nscenes > 0) {
    size_t s = member(root, "scene") ? index_member(w, root, "scene", "scene", "scene", nscenes) : 0;
    const std::string p = "scenes[" + std::to_string(s) + "]";
    const Json& scene = root["scenes"][s];
    if (!scene.is_object()) w.expected(p, "an object", describe(scene));
    if (const Json* list = array_member(w, scene, "nodes", p + ".nodes"))
      for (size_t i = 0; i < list->size(); ++i) {
        const std::string ip = p + ".nodes[" + std::to_string(i) + "]";
        const Json holder{{"i", (*list)[i]}};
        roots.push_back(index_member(w, holder, "i", ip, "node", n));
      }
  } else {
    std::vector<bool> child(n, false);
    for (size_t i = 0; i < n; ++i)
      if (const Json* c = member(root["nodes"][i], "children"); c && c->is_array())
        for (const Json& x : *c)
          if (x.is_number_unsigned() && x.get<uint64_t>() < n) child[x.get<size_t>()] = true;
    for (size_t i = 0; i < n; ++i)
      if (!child[i]) roots.push_back(i);
  }
  std::vector<MeshNode> out;
  std::vector<bool> seen(n, false);
  // Explicit stack: a deep hierarchy must not exhaust the call stack.
  std::vector<std::pair<size_t, Mat4>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it)
    stack.emplace_back(*it, kIdentity);
  while (!stack.empty()) {
    auto [i, parent] = stack.back();
    stack.pop_back();
    const std::string p = "nodes[" + std::to_string(i) + "]";
    if (seen[i]) w.fail(p + ": the node is reached twice (a cycle or a shared child)");
    seen[i] = true;
    const Json& node = root["nodes"][i];
    if (!node.is_object()) w.expected(p, "an object", describe(node));
    const Mat4 world = multiply(parent, local_transform(w, node, p));
    if (member(node, "mesh"))
      out.push_back(
          {i, index_member(w, node, "mesh", p + ".mesh", "mesh", top_count(root, "meshes")), world});
    if (const Json* c = array_member(w, node, "children", p + ".children"))
      for (size_t k = c->size(); k-- > 0;) {
        const Json holder{{"i", (*c)[k]}};
        stack.emplace_back(
            index_member(w, holder, "i", p + ".children[" + std::to_string(k) + "]", "node", n), world);
      }
  }
  return out;
}

Vec3 transform_point(const Mat4& m, const Vec3& p) {
  return {float(m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12]),
          float(m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13]),
          float(m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14])};
}

/// The inverse transpose of the upper 3x3 (normals), row-major, and the
/// determinant.
std::array<double, 9> normal_matrix(const Mat4& m, double* det) {
  const double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
  *det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  // Cofactor matrix = det * inverse transpose; the scale does not matter
  // for normals (they are normalized after), only its sign.
  const double s = *det < 0 ? -1.0 : 1.0;
  return {s * (e * i - f * h),  s * -(d * i - f * g), s * (d * h - e * g),
          s * -(b * i - c * h), s * (a * i - c * g),  s * -(a * h - b * g),
          s * (b * f - c * e),  s * -(a * f - c * d), s * (a * e - b * d)};
}

Vec3 transform_normal(const std::array<double, 9>& n, const Vec3& v) {
  double x = n[0] * v.x + n[1] * v.y + n[2] * v.z, y = n[3] * v.x + n[4] * v.y + n[5] * v.z,
         z = n[6] * v.x + n[7] * v.y + n[8] * v.z;
  double l = std::sqrt(x * x + y * y + z * z);
  if (l == 0 || !std::isfinite(l)) return {0, 0, 0};
  return {float(x / l), float(y / l), float(z / l)};
}

/// _AAM_GROUP holds the id as 16-bit two's complement (AAM files have
/// group -1 on objects without a material; the writer's convention).
int32_t group_id(uint32_t stored) {
  return int32_t(int16_t(uint16_t(stored)));
}

/// A glTF texture coordinate through its KHR_texture_transform, then with
/// AAM's origin (bottom left): v_aam = 1 - v_gltf.
Vec2 to_aam(const std::array<double, 6>& t, const Vec2& uv) {
  const double u = t[0] * uv.x + t[1] * uv.y + t[2], v = t[3] * uv.x + t[4] * uv.y + t[5];
  return {float(u), float(1.0 - v)};
}

std::string one_line(std::string s) {
  std::replace_if(
      s.begin(), s.end(), [](char c) { return c == '\r' || c == '\n'; }, ' ');
  return s;
}

class Builder {
public:
  Builder(const Where& w, const Json& root, BufferData& data, std::vector<GltfSideFile>* images)
      : w_(w), root_(root), data_(data), materials_(w, root, data, images) {}

  void build(Document* doc) {
    doc_ = doc;
    doc->header = Header::Mesh;
    doc->smoothing_groups_enabled = true;
    std::set<std::string> names;
    const std::vector<MeshNode> nodes = mesh_nodes(w_, root_);
    for (const MeshNode& mn : nodes) {
      const Json& node = root_["nodes"][mn.node];
      const Json& mesh = root_["meshes"][mn.mesh];
      const std::string mp = "meshes[" + std::to_string(mn.mesh) + "]";
      if (!mesh.is_object()) w_.expected(mp, "an object", describe(mesh));
      std::string base = string_member(w_, node, "name", "nodes[" + std::to_string(mn.node) + "].name", "");
      if (base.empty()) base = string_member(w_, mesh, "name", mp + ".name", "");
      if (base.empty()) base = "object" + std::to_string(doc->objects.size());
      base = one_line(base);
      std::string name = base;
      for (int k = 2; names.count(name); ++k)
        name = base + "_" + std::to_string(k);
      names.insert(name);
      object(mn, mesh, mp, name);
    }
    // Morph targets -> a Full animation: every object needs as many frames;
    // one without targets stays where it is in each.
    size_t frames = 0;
    for (const Object& o : doc->objects)
      frames = std::max(frames, o.frame_positions.size());
    if (frames > 0) {
      for (Object& o : doc->objects) {
        if (o.frame_positions.empty()) o.frame_positions.assign(frames, o.positions);
        if (o.frame_positions.size() != frames)
          w_.unsupported("object " + o.name + ": " + std::to_string(o.frame_positions.size()) +
                         " morph targets where another mesh has " + std::to_string(frames) +
                         " (AAM frames are per document)");
      }
      doc->header = Header::MeshMultiframe;
      doc->animation_mode = AnimationMode::Full;
      doc->frame_count = int32_t(frames + 1);
      doc->frame_labels.resize(frames + 1);
      for (size_t k = 0; k <= frames; ++k)
        doc->frame_labels[k] = int32_t(k);
    }
  }

private:
  /// The document's material for glTF material `m` used alone by an object.
  int32_t single_material(long m) {
    auto found = single_.find(m);
    if (found != single_.end()) return found->second;
    Material mat = materials_.material(size_t(m));
    mat.id = int32_t(doc_->materials.size());
    doc_->materials.push_back(mat);
    return single_[m] = mat.id;
  }

  Material sub_material(long m) {
    if (m >= 0) return materials_.material(size_t(m));
    Material d;
    d.name = "default";
    d.class_name = "Standard";
    d.diffuse = Color{1, 1, 1};
    return d;
  }

  /// A Multi material whose sub-material at index i is glTF material
  /// subs[i] (-1: a plain default); shared by objects with the same list.
  int32_t multi_material(const std::vector<long>& subs, const std::string& object_name) {
    auto found = multi_.find(subs);
    if (found != multi_.end()) return found->second;
    Material multi;
    multi.id = int32_t(doc_->materials.size());
    multi.name = object_name + " (multi)";
    multi.class_name = "Multi";
    multi.sub_materials.emplace();
    for (size_t i = 0; i < subs.size(); ++i) {
      Material s = sub_material(subs[i]);
      s.id = int32_t(i);
      multi.sub_materials->push_back(std::move(s));
    }
    doc_->materials.push_back(multi);
    return multi_[subs] = multi.id;
  }

  void object(const MeshNode& mn, const Json& mesh, const std::string& mp, const std::string& name) {
    const Json* prims = array_member(w_, mesh, "primitives", mp + ".primitives");
    if (!prims || prims->empty()) w_.expected(mp + ".primitives", "at least one primitive", "none");
    std::vector<PrimitiveData> ps;
    for (size_t i = 0; i < prims->size(); ++i)
      ps.push_back(
          read_primitive(w_, data_, root_, (*prims)[i], mp + ".primitives[" + std::to_string(i) + "]"));

    Object o;
    o.id = int32_t(doc_->objects.size());
    o.name = name;
    double det = 1;
    const std::array<double, 9> nm = normal_matrix(mn.world, &det);
    const bool flip = det < 0; // a mirroring transform turns the winding around

    bool has_uv[2] = {false, false}, all_normals = true, all_smoothing = true, all_groups = true;
    size_t nv = 0;
    const size_t targets = ps[0].target_deltas.size();
    for (const PrimitiveData& p : ps) {
      if (p.target_deltas.size() != targets)
        w_.fail(mp + ".primitives: the primitives have different numbers of morph targets");
      for (int l = 0; l < 2; ++l)
        has_uv[l] |= !p.uv[size_t(l)].empty();
      all_normals &= !p.normals.empty();
      all_smoothing &= !p.smoothing.empty();
      all_groups &= !p.group.empty();
      nv += p.positions.size();
    }
    if (nv > UINT32_MAX / 2) w_.fail(mp + ": more vertices than AAM indices address");
    // Pre-split layout (as the split filter writes it): one texture vertex
    // per vertex and layer; layer 0 at TV[0..V), layer 1 after it.
    const uint32_t base1 = has_uv[0] ? uint32_t(nv) : 0;
    o.tex_coords.resize(nv * size_t(has_uv[0] + has_uv[1]));

    // Materials: one glTF material -> that material; several -> a Multi.
    std::vector<long> used;
    for (const PrimitiveData& p : ps)
      if (std::find(used.begin(), used.end(), p.material) == used.end()) used.push_back(p.material);
    std::vector<long> subs; // Multi: sub-material index -> glTF material
    bool ids_from_file = all_groups;
    if (used.size() > 1 && all_groups) {
      // Keep the file's group ids when a sub-material list makes each id
      // select its primitive's material (XVR: sub = id mod NSubs).
      int32_t max_id = 0, min_id = 0;
      for (const PrimitiveData& p : ps)
        for (uint32_t g : p.group)
          max_id = std::max(max_id, group_id(g)), min_id = std::min(min_id, group_id(g));
      if (min_id >= 0 && max_id < 1024) {
        std::vector<long> slot(size_t(max_id) + 1, -2);
        for (const PrimitiveData& p : ps)
          for (const auto& t : p.triangles) {
            long& s = slot[size_t(group_id(p.group[t[0]]))];
            if (s != -2 && s != p.material) ids_from_file = false;
            s = p.material;
          }
        if (ids_from_file) {
          for (long& s : slot)
            if (s == -2) s = used[0]; // ids no triangle uses: any material
          subs = slot;
        }
      } else {
        ids_from_file = false;
      }
    }
    if (used.size() > 1 && subs.empty()) subs = used;
    if (used.size() > 1)
      o.material_id = multi_material(subs, name);
    else if (used[0] >= 0)
      o.material_id = single_material(used[0]);

    std::vector<std::array<uint32_t, 3>> all_tris;
    std::vector<Vec3> corner_normals;
    std::vector<std::pair<size_t, size_t>> group_ranges; // groups made from each primitive
    std::vector<bool> ts_only;                        // per group: Tx not Yes, TS Yes (one stream = layer 1)
    std::vector<std::pair<size_t, size_t>> tri_place; // (group, triangle) of each triangle in all_tris order
    uint32_t base = 0;
    for (size_t pi = 0; pi < ps.size(); ++pi) {
      const PrimitiveData& p = ps[pi];
      for (const Vec3& v : p.positions)
        o.positions.push_back(transform_point(mn.world, v));
      // Full frames: frame k + 1 is the base moved by target k (weight 1).
      o.frame_positions.resize(targets);
      for (size_t k = 0; k < targets; ++k)
        for (size_t i = 0; i < p.positions.size(); ++i) {
          const Vec3& b = p.positions[i];
          const Vec3& d = p.target_deltas[k][i];
          o.frame_positions[k].push_back(transform_point(mn.world, Vec3{b.x + d.x, b.y + d.y, b.z + d.z}));
        }
      if (all_normals)
        for (const Vec3& v : p.normals)
          o.normals.push_back(transform_normal(nm, v));
      const std::array<std::array<double, 6>, 2> uvt =
          p.material >= 0 ? materials_.uv_transforms(size_t(p.material))
                          : std::array<std::array<double, 6>, 2>{{{1, 0, 0, 0, 1, 0}, {1, 0, 0, 0, 1, 0}}};
      for (size_t i = 0; i < p.positions.size(); ++i) {
        // glTF's UV origin is the top left: v_aam = 1 - v_gltf. A missing
        // set falls back to the other one (both index the same TV layout).
        const std::vector<Vec2>& l0 = !p.uv[0].empty() ? p.uv[0] : p.uv[1];
        const std::vector<Vec2>& l1 = !p.uv[1].empty() ? p.uv[1] : p.uv[0];
        if (has_uv[0] && !l0.empty()) o.tex_coords[base + i] = to_aam(uvt[0], l0[i]);
        if (has_uv[1] && !l1.empty()) o.tex_coords[base1 + base + i] = to_aam(uvt[1], l1[i]);
      }
      const long mat_index = long(std::find(subs.begin(), subs.end(), p.material) - subs.begin());
      std::map<int32_t, size_t> group_of_id;
      const size_t first_group = o.groups.size();
      for (const auto& t0 : p.triangles) {
        std::array<uint32_t, 3> t = t0;
        if (flip) std::swap(t[1], t[2]);
        int32_t id = 0;
        if (ids_from_file)
          id = group_id(p.group[t[0]]);
        else if (used.size() > 1)
          id = int32_t(mat_index);
        auto [it, added] = group_of_id.emplace(id, o.groups.size());
        if (added) {
          Group g;
          g.id = id;
          const Material* gm = group_material(*doc_, o, g);
          ts_only.push_back(gm && gm->primary.flag != Flag::Yes && gm->secondary.flag == Flag::Yes);
          o.groups.push_back(g);
        }
        Group& g = o.groups[it->second];
        Triangle tri;
        tri.v = {base + t[0], base + t[1], base + t[2]};
        tri.smoothing = all_smoothing ? p.smoothing[t[0]] : 0;
        g.triangles.push_back(tri);
        // Texture streams: both layers -> two; one layer -> one, addressing
        // the layer texture_layer_of_stream gives it for this material.
        if (has_uv[0] && has_uv[1]) {
          g.tex[0].push_back({tri.v[0], tri.v[1], tri.v[2]});
          g.tex[1].push_back({base1 + tri.v[0], base1 + tri.v[1], base1 + tri.v[2]});
        } else if (has_uv[0] || has_uv[1]) {
          g.tex[0].push_back({tri.v[0], tri.v[1], tri.v[2]});
          if (has_uv[1] && !ts_only[it->second]) g.tex[1].push_back({tri.v[0], tri.v[1], tri.v[2]});
        }
        if (all_normals) g.normal_indices.push_back(tri.v);
        all_tris.push_back(tri.v);
        tri_place.emplace_back(it->second, g.triangles.size() - 1);
        if (all_normals && !all_smoothing)
          for (uint32_t v : tri.v)
            corner_normals.push_back(o.normals[v]);
      }
      base += uint32_t(p.positions.size());
      group_ranges.emplace_back(first_group, o.groups.size());
    }
    if (!all_smoothing && all_normals) {
      const std::vector<uint32_t> masks = smoothing_from_normals(o.positions, all_tris, corner_normals);
      for (size_t t = 0; t < masks.size(); ++t)
        o.groups[tri_place[t].first].triangles[tri_place[t].second].smoothing = masks[t];
    }
    // A primitive's groups by id: the same glTF gives the same document
    // whether or not Draco or meshopt reordered its triangles.
    for (const auto& [from, to] : group_ranges)
      std::stable_sort(o.groups.begin() + long(from), o.groups.begin() + long(to),
                       [](const Group& x, const Group& y) { return x.id < y.id; });
    doc_->objects.push_back(std::move(o));
  }

  const Where& w_;
  const Json& root_;
  BufferData& data_;
  MaterialReader materials_;
  Document* doc_ = nullptr;
  std::map<long, int32_t> single_;
  std::map<std::vector<long>, int32_t> multi_;
};

void check_extensions(const Where& w, const Json& root) {
  static const std::set<std::string> known{"KHR_draco_mesh_compression", "EXT_meshopt_compression",
                                           "KHR_mesh_quantization", "KHR_materials_unlit",
                                           "KHR_texture_transform"};
  if (const Json* req = array_member(w, root, "extensionsRequired", "extensionsRequired"))
    for (size_t i = 0; i < req->size(); ++i) {
      const Json& e = (*req)[i];
      const std::string p = "extensionsRequired[" + std::to_string(i) + "]";
      if (!e.is_string()) w.expected(p, "a string", describe(e));
      if (!known.count(e.get<std::string>()))
        w.unsupported(
            p + ": expected an extension the reader supports (Draco, meshopt, mesh quantization), found \"" +
            e.get<std::string>() + "\"");
    }
}

} // namespace

Status read_gltf(std::string_view bytes, const GltfReadOptions& options, Document* doc,
                 std::vector<GltfSideFile>* images) {
  const Where w{options.path.empty() ? std::string("<glTF>") : options.path};
  try {
    Container c = read_container(w, bytes, options.path);
    check_extensions(w, c.json);
    for (const char* key :
         {"nodes", "meshes", "accessors", "bufferViews", "materials", "textures", "images", "scenes"})
      array_member(w, c.json, key, key);
    BufferData data(w, c);
    Document out;
    std::vector<GltfSideFile> files;
    Builder(w, c.json, data, &files).build(&out);
    if (std::string problem = check_document(out); !problem.empty())
      return Status::invalid(w.file + ": the glTF gives an unsound document: " + problem);
    *doc = std::move(out);
    if (images) *images = std::move(files);
    return Status::success();
  } catch (const GltfUnsupportedError& e) {
    return Status::unsupported(e.what());
  } catch (const GltfReadError& e) {
    return Status::invalid(e.what());
  } catch (const std::bad_alloc&) {
    return Status::invalid(w.file + ": out of memory");
  } catch (const std::exception& e) {
    // nlohmann's type errors, out_of_range: a check missed above; still an
    // invalid input, not a crash.
    return Status::invalid(w.file + ": " + e.what());
  }
}

} // namespace aam
