// glTF reader, internal: primitives (see gltf_read_primitive.h).
#include "gltf_read_primitive.h"

#include "gltf_read_draco.h"

#include <cmath>

namespace aam::gltf_read {

namespace {

/// The values of one attribute: from Draco when the extension lists it,
/// else from its accessor. Empty when the primitive lacks it.
std::vector<float> attribute(const Where& w, BufferData& data, const std::map<std::string, size_t>& accessors,
                             DracoPrimitive* draco, const std::string& name, int components,
                             const std::string& path) {
  auto acc = accessors.find(name);
  if (acc == accessors.end()) return {};
  const std::string ap = path + ".attributes." + name;
  if (draco) {
    auto d = draco->attributes.find(name);
    if (d != draco->attributes.end()) {
      if (d->second.components != components)
        w.expected(ap, std::to_string(components) + " components", std::to_string(d->second.components));
      return std::move(d->second.values);
    }
  }
  return data.floats(acc->second, ap, components);
}

std::vector<Vec3> vec3s(const std::vector<float>& f) {
  std::vector<Vec3> out(f.size() / 3);
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = {f[3 * i], f[3 * i + 1], f[3 * i + 2]};
  return out;
}

} // namespace

PrimitiveData read_primitive(const Where& w, BufferData& data, const Json& root, const Json& prim,
                             const std::string& path) {
  if (!prim.is_object()) w.expected(path, "an object", describe(prim));
  PrimitiveData out;
  const int mode = static_cast<int>(uint_member(w, prim, "mode", path + ".mode", 4));
  if (mode < 4 || mode > 6)
    w.unsupported(path + ".mode: " + std::to_string(mode) +
                  " (points or lines) is not supported: AAM holds triangles (modes 4, 5, 6)");
  if (member(prim, "material"))
    out.material =
        long(index_member(w, prim, "material", path + ".material", "material", top_count(root, "materials")));

  const Json* attrs = object_member(w, prim, "attributes", path + ".attributes");
  if (!attrs) w.expected(path + ".attributes", "an object", "nothing");
  std::map<std::string, size_t> accessors;
  for (auto it = attrs->begin(); it != attrs->end(); ++it)
    accessors[it.key()] = index_member(w, *attrs, it.key().c_str(), path + ".attributes." + it.key(),
                                       "accessor", top_count(root, "accessors"));
  if (!accessors.count("POSITION")) w.expected(path + ".attributes.POSITION", "an accessor", "nothing");

  std::unique_ptr<DracoPrimitive> draco;
  const Json* exts = object_member(w, prim, "extensions", path + ".extensions");
  if (exts)
    if (const Json* ext = object_member(w, *exts, "KHR_draco_mesh_compression",
                                        path + ".extensions.KHR_draco_mesh_compression"))
      draco = std::make_unique<DracoPrimitive>(
          decode_draco(w, data, root, *ext, path + ".extensions.KHR_draco_mesh_compression", accessors));
  if (draco && mode != 4) w.expected(path + ".mode", "4 (TRIANGLES) with Draco", std::to_string(mode));

  out.positions = vec3s(attribute(w, data, accessors, draco.get(), "POSITION", 3, path));
  const size_t n = out.positions.size();
  auto check_count = [&](size_t values, const char* name) {
    if (values != n)
      w.fail(path + ".attributes." + name + ": " + std::to_string(values) + " values, POSITION has " +
             std::to_string(n));
  };
  out.normals = vec3s(attribute(w, data, accessors, draco.get(), "NORMAL", 3, path));
  if (!out.normals.empty() || accessors.count("NORMAL")) check_count(out.normals.size(), "NORMAL");
  for (int layer = 0; layer < 2; ++layer) {
    const std::string name = "TEXCOORD_" + std::to_string(layer);
    if (!accessors.count(name)) continue;
    std::vector<float> f = attribute(w, data, accessors, draco.get(), name, 2, path);
    check_count(f.size() / 2, name.c_str());
    out.uv[size_t(layer)].resize(n);
    for (size_t i = 0; i < n; ++i)
      out.uv[size_t(layer)][i] = {f[2 * i], f[2 * i + 1]};
  }
  if (accessors.count("_AAM_SMOOTHING")) {
    std::vector<float> f = attribute(w, data, accessors, draco.get(), "_AAM_SMOOTHING", 2, path);
    check_count(f.size() / 2, "_AAM_SMOOTHING");
    out.smoothing.resize(n);
    for (size_t i = 0; i < n; ++i) {
      // The writer stores integers 0..65535; anything else is not a mask half.
      float lo = f[2 * i], hi = f[2 * i + 1];
      if (!(lo >= 0 && lo <= 65535 && hi >= 0 && hi <= 65535) || std::floor(lo) != lo || std::floor(hi) != hi)
        w.fail(path + ".attributes._AAM_SMOOTHING: vertex " + std::to_string(i) +
               " holds no 16-bit integers (UNSIGNED_SHORT, not normalized)");
      out.smoothing[i] = uint32_t(lo) | uint32_t(hi) << 16;
    }
  }
  if (accessors.count("_AAM_GROUP")) {
    std::vector<float> f = attribute(w, data, accessors, draco.get(), "_AAM_GROUP", 1, path);
    check_count(f.size(), "_AAM_GROUP");
    out.group.resize(n);
    for (size_t i = 0; i < n; ++i) {
      if (!(f[i] >= 0 && f[i] <= 65535) || std::floor(f[i]) != f[i])
        w.fail(path + ".attributes._AAM_GROUP: vertex " + std::to_string(i) + " holds no 16-bit integer");
      out.group[i] = uint32_t(f[i]);
    }
  }
  for (const std::vector<Vec3>* v : {&out.positions, &out.normals})
    for (const Vec3& p : *v)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        w.fail(path + ": a position or normal is not finite");
  for (const auto& layer : out.uv)
    for (const Vec2& t : layer)
      if (!std::isfinite(t.x) || !std::isfinite(t.y)) w.fail(path + ": a texture coordinate is not finite");

  if (const Json* targets = array_member(w, prim, "targets", path + ".targets")) {
    if (draco) w.unsupported(path + ".targets: morph targets on a Draco primitive are not supported");
    for (size_t k = 0; k < targets->size(); ++k) {
      const std::string tp = path + ".targets[" + std::to_string(k) + "]";
      const Json& t = (*targets)[k];
      if (!t.is_object()) w.expected(tp, "an object", describe(t));
      std::vector<Vec3> d(n);
      if (member(t, "POSITION")) {
        d = vec3s(data.floats(
            index_member(w, t, "POSITION", tp + ".POSITION", "accessor", top_count(root, "accessors")),
            tp + ".POSITION", 3));
        if (d.size() != n)
          w.fail(tp + ".POSITION: " + std::to_string(d.size()) + " values, POSITION has " +
                 std::to_string(n));
        for (const Vec3& p : d)
          if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            w.fail(tp + ".POSITION: a displacement is not finite");
      }
      out.target_deltas.push_back(std::move(d));
    }
  }

  std::vector<uint32_t> idx;
  std::string index_path = path + ".indices";
  if (draco) {
    idx = std::move(draco->indices);
    index_path = path + ".extensions.KHR_draco_mesh_compression";
  } else if (member(prim, "indices")) {
    idx = data.indices(index_member(w, prim, "indices", index_path, "accessor", top_count(root, "accessors")),
                       index_path);
  } else {
    idx.resize(n);
    for (size_t i = 0; i < n; ++i)
      idx[i] = uint32_t(i);
  }
  for (size_t i = 0; i < idx.size(); ++i)
    if (idx[i] >= n)
      w.fail(index_path + ": index " + std::to_string(idx[i]) + " (entry " + std::to_string(i) + ") >= the " +
             std::to_string(n) + " vertices of POSITION");
  if (mode == 4) {
    if (idx.size() % 3 != 0)
      w.expected(index_path, "a multiple of 3 indices (TRIANGLES)", std::to_string(idx.size()));
    out.triangles.resize(idx.size() / 3);
    for (size_t t = 0; t < out.triangles.size(); ++t)
      out.triangles[t] = {idx[3 * t], idx[3 * t + 1], idx[3 * t + 2]};
  } else {
    // Strips alternate winding; fans turn around the first vertex. Triangles
    // with a repeated vertex are the strips' joins: left out.
    for (size_t i = 2; i < idx.size(); ++i) {
      std::array<uint32_t, 3> t = mode == 5
                                      ? (i % 2 == 0 ? std::array<uint32_t, 3>{idx[i - 2], idx[i - 1], idx[i]}
                                                    : std::array<uint32_t, 3>{idx[i - 1], idx[i - 2], idx[i]})
                                      : std::array<uint32_t, 3>{idx[0], idx[i - 1], idx[i]};
      if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) out.triangles.push_back(t);
    }
  }
  return out;
}

} // namespace aam::gltf_read
