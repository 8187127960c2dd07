// AAM -> glTF 2.0 (see gltf.h and docs/gltf.md): the document's JSON and
// its binary container. The parts: gltf_write_geometry (primitives),
// gltf_write_buffers (views, accessors, meshopt), gltf_write_materials,
// gltf_write_draco.
#include <aam/gltf.h>

#include "gltf_write_buffers.h"
#include "gltf_write_draco.h"
#include "gltf_write_geometry.h"
#include "gltf_write_materials.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>

namespace aam {

namespace {

using json = nlohmann::ordered_json;
using namespace gltf_write;

/// The quantization grid of an object's positions: q = round((p - origin) /
/// step), one step for all three axes so that the node's dequantization
/// scale is uniform and normals need no correction.
struct Grid {
  double origin[3] = {0, 0, 0};
  double step = 1;
};

Grid position_grid(const Mesh& mesh, int bits) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const Primitive& p : mesh.primitives)
    for (size_t i = 0; i < p.position.size(); ++i) {
      lo[i % 3] = std::min(lo[i % 3], double(p.position[i]));
      hi[i % 3] = std::max(hi[i % 3], double(p.position[i]));
    }
  Grid g;
  double extent = 0;
  for (int a = 0; a < 3; ++a) {
    g.origin[a] = lo[a] <= hi[a] ? double(float(lo[a])) : 0.0;
    extent = std::max(extent, hi[a] - lo[a]);
  }
  g.step = extent > 0 ? extent / double((1 << bits) - 1) : 1.0;
  return g;
}

/// A position's grid coordinate on one axis (what the accessor stores).
uint16_t quantize(float p, const Grid& grid, int axis, int bits) {
  const double top = double((1 << bits) - 1);
  return uint16_t(std::clamp(std::round((double(p) - grid.origin[axis]) / grid.step), 0.0, top));
}

template <typename T> void put(std::string& bytes, size_t offset, T value) {
  std::memcpy(&bytes[offset], &value, sizeof value);
}

json float_bounds(const std::vector<float>& v, int components, bool max) {
  json out = json::array();
  for (int c = 0; c < components; ++c) {
    float b = max ? -HUGE_VALF : HUGE_VALF;
    for (size_t i = size_t(c); i < v.size(); i += size_t(components))
      b = max ? std::max(b, v[i]) : std::min(b, v[i]);
    out.push_back(double(b)); // exact: the validator compares with the data
  }
  return out;
}

template <size_t N> json float_list(const std::array<float, N>& values) {
  json out = json::array();
  for (float v : values)
    out.push_back(short_float(v));
  return out;
}

std::string float_bytes(const std::vector<float>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}

/// u16 components `per` to a vertex, padded to a 4-byte stride.
std::string u16_bytes(const std::vector<uint16_t>& v, size_t per, size_t* stride) {
  *stride = (per * 2 + 3) & ~size_t(3);
  const size_t n = v.size() / per;
  std::string bytes(n * *stride, '\0');
  for (size_t i = 0; i < n; ++i)
    for (size_t c = 0; c < per; ++c)
      put(bytes, i * *stride + c * 2, v[i * per + c]);
  return bytes;
}

/// Writes the attributes and indices of one primitive into `buffers` and
/// returns the primitive's JSON (without material).
class PrimitiveWriter {
public:
  PrimitiveWriter(const GltfWriteOptions& o, const GltfBits& bits, Buffers& b) : o_(o), bits_(bits), b_(b) {}

  /// `frames`: the object's positions of Full frames 1.. (empty when none),
  /// written as morph targets.
  Status write(const Primitive& p, const Grid& grid, const std::vector<std::vector<Vec3>>& frames,
               json* out) {
    json attributes;
    const bool quantized =
        o_.compression == GltfCompression::Quantize || o_.compression == GltfCompression::Meshopt;
    const size_t n = p.vertex_count();
    const bool draco = o_.compression == GltfCompression::Draco;
    DracoStream stream;
    if (draco) {
      // Morph targets and a fallback are uncompressed views that must match
      // the decoded vertices one for one: sequential encoding keeps them.
      const bool keep = o_.draco_fallback || !frames.empty();
      if (Status s = draco_encode({&p}, bits_, keep, &stream); !s.ok()) return s;
      if (keep && (stream.points != n || stream.faces * 3 != p.indices.size()))
        return Status::invalid("Draco changed a primitive's vertex count; its morph targets or fallback "
                               "cannot share its accessors");
    }
    const bool views = !draco || o_.draco_fallback; // uncompressed data in bufferViews
    const size_t count = draco && !views ? stream.points : n;
    if (quantized) {
      attributes["POSITION"] = quantized_positions(p, grid);
    } else {
      attributes["POSITION"] = b_.add_accessor(
          views ? b_.add_vertex_view(float_bytes(p.position), n, 12) : -1, kFloat, false, count, "VEC3",
          float_bounds(p.position, 3, false), float_bounds(p.position, 3, true));
    }
    if (p.has_normal)
      attributes["NORMAL"] =
          quantized ? quantized_normals(p)
                    : b_.add_accessor(views ? b_.add_vertex_view(float_bytes(p.normal), n, 12) : -1, kFloat,
                                      false, count, "VEC3");
    const std::vector<float>* uvs[2] = {p.has_uv0 ? &p.uv0 : nullptr, p.has_uv1 ? &p.uv1 : nullptr};
    for (int layer = 0; layer < 2; ++layer) {
      if (!uvs[layer]) continue;
      const std::string name = "TEXCOORD_" + std::to_string(layer);
      attributes[name] =
          quantized ? quantized_uvs(*uvs[layer])
                    : b_.add_accessor(views ? b_.add_vertex_view(float_bytes(*uvs[layer]), n, 8) : -1, kFloat,
                                      false, count, "VEC2");
    }
    size_t stride = 0;
    const std::string smoothing = u16_bytes(p.smoothing, 2, &stride);
    attributes["_AAM_SMOOTHING"] = b_.add_accessor(views ? b_.add_vertex_view(smoothing, n, stride) : -1,
                                                   kUnsignedShort, false, count, "VEC2");
    const std::string group = u16_bytes(p.group, 1, &stride);
    attributes["_AAM_GROUP"] = b_.add_accessor(views ? b_.add_vertex_view(group, n, stride) : -1,
                                               kUnsignedShort, false, count, "SCALAR");

    // 65535 is the primitive restart value glTF forbids in 16-bit indices.
    const bool wide = count >= 65535;
    const size_t index_count = draco && !views ? stream.faces * 3 : p.indices.size();
    const int index_view = views ? b_.add_index_view(p.indices, wide) : -1;
    (*out)["indices"] =
        b_.add_accessor(index_view, wide ? kUnsignedInt : kUnsignedShort, false, index_count, "SCALAR");
    (*out)["attributes"] = attributes;
    if (!frames.empty()) (*out)["targets"] = targets(p, grid, frames, quantized);
    (*out)["mode"] = 4;
    if (p.uv0_is_copy) (*out)["extras"]["AAM_uv0_absent"] = true;
    if (draco)
      (*out)["extensions"]["KHR_draco_mesh_compression"] =
          json{{"bufferView", b_.add_raw_view(stream.bytes)}, {"attributes", stream.attributes}};
    return Status::success();
  }

private:
  /// One POSITION target per frame: the displacement from frame 0, in the
  /// mesh's own units (grid steps when quantized, so that the node's
  /// dequantization transform applies to it too); floats.
  json targets(const Primitive& p, const Grid& grid, const std::vector<std::vector<Vec3>>& frames,
               bool quantized) {
    json out = json::array();
    const size_t n = p.vertex_count();
    for (const std::vector<Vec3>& frame : frames) {
      std::vector<float> delta(n * 3);
      for (size_t i = 0; i < n; ++i) {
        const Vec3& f = frame[p.source[i]];
        const float xyz[3] = {f.x, f.y, f.z};
        for (int a = 0; a < 3; ++a) {
          const size_t k = i * 3 + size_t(a);
          delta[k] = quantized ? float((double(xyz[a]) - grid.origin[a]) / grid.step -
                                       quantize(p.position[k], grid, a, bits_.position))
                               : xyz[a] - p.position[k];
        }
      }
      out.push_back(json{{"POSITION", b_.add_accessor(b_.add_vertex_view(float_bytes(delta), n, 12), kFloat,
                                                      false, n, "VEC3", float_bounds(delta, 3, false),
                                                      float_bounds(delta, 3, true))}});
    }
    return out;
  }

  int quantized_positions(const Primitive& p, const Grid& grid) {
    const size_t n = p.vertex_count();
    std::string bytes(n * 8, '\0');
    json lo = {65535, 65535, 65535}, hi = {0, 0, 0};
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        const uint16_t v = quantize(p.position[i * 3 + a], grid, a, bits_.position);
        put(bytes, i * 8 + size_t(a) * 2, v);
        lo[a] = std::min(lo[a].get<int>(), int(v));
        hi[a] = std::max(hi[a].get<int>(), int(v));
      }
    return b_.add_accessor(b_.add_vertex_view(bytes, n, 8), kUnsignedShort, false, n, "VEC3", lo, hi);
  }

  int quantized_normals(const Primitive& p) {
    const size_t n = p.vertex_count();
    const bool small = bits_.normal <= 8;
    const size_t stride = small ? 4 : 8;
    const double q = double((1 << (bits_.normal - 1)) - 1), full = small ? 127.0 : 32767.0;
    std::string bytes(n * stride, '\0');
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        const double v = std::round(std::round(double(p.normal[i * 3 + a]) * q) * full / q);
        if (small)
          put(bytes, i * stride + size_t(a), int8_t(v));
        else
          put(bytes, i * stride + size_t(a) * 2, int16_t(v));
      }
    // meshopt: the octahedral filter's input (x, y on a K-bit grid, z = 1,
    // w = 0) compresses better; it decodes to unit normals in the same
    // 8- or 16-bit layout, which the accessor reads. (The filter needs K >= 4.)
    if (b_.meshopt() && bits_.normal >= 4) {
      std::vector<float> xyzw(n * 4, 0.0f);
      for (size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a)
          xyzw[i * 4 + size_t(a)] = p.normal[i * 3 + size_t(a)];
      std::string oct(n * stride, '\0');
      meshopt_encodeFilterOct(oct.data(), n, stride, bits_.normal, xyzw.data());
      return b_.add_accessor(b_.add_vertex_view(bytes, n, stride, "OCTAHEDRAL", &oct), small ? kByte : kShort,
                             true, n, "VEC3");
    }
    return b_.add_accessor(b_.add_vertex_view(bytes, n, stride), small ? kByte : kShort, true, n, "VEC3");
  }

  /// Normalized 16-bit UVs on a grid of uv bits when the set lies in 0..1;
  /// else (tiling UVs) floats, which KHR_mesh_quantization also allows.
  int quantized_uvs(const std::vector<float>& uv) {
    const size_t n = uv.size() / 2;
    const bool unit = std::all_of(uv.begin(), uv.end(), [](float u) { return u >= 0.0f && u <= 1.0f; });
    if (!unit) return b_.add_accessor(b_.add_vertex_view(float_bytes(uv), n, 8), kFloat, false, n, "VEC2");
    const double top = double((1 << bits_.uv) - 1);
    std::string bytes(n * 4, '\0');
    for (size_t i = 0; i < uv.size(); ++i)
      put(bytes, i * 2, uint16_t(std::round(std::round(double(uv[i]) * top) * 65535.0 / top)));
    return b_.add_accessor(b_.add_vertex_view(bytes, n, 4), kUnsignedShort, true, n, "VEC2");
  }

  const GltfWriteOptions& o_;
  const GltfBits& bits_;
  Buffers& b_;
};

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 2]));
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? digits[v & 63] : '=';
  }
  return out;
}

void put_u32(std::string& out, uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  out.append(b, 4);
}

/// The object each object's Par names (by Obj id), or -1: a missing parent,
/// itself, or a cycle make an object a root.
std::vector<int> parents(const Document& doc) {
  const size_t n = doc.objects.size();
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      if (j != i && doc.objects[j].id == doc.objects[i].parent) {
        parent[i] = int(j);
        break;
      }
  for (size_t i = 0; i < n; ++i) {
    int at = parent[i];
    for (size_t steps = 0; at >= 0 && steps <= n; ++steps)
      at = parent[size_t(at)];
    if (at >= 0) parent[i] = -1; // still climbing after n steps: a cycle
  }
  return parent;
}

/// The .drc file of an object: its name with every byte but [A-Za-z0-9._-]
/// as `_` ("object" when empty), `_2`, `_3`, ... when taken already.
std::string drc_name(const std::string& object, const std::vector<GltfSideFile>& taken) {
  std::string stem;
  for (unsigned char c : object)
    stem += std::isalnum(c) || c == '.' || c == '_' || c == '-' ? char(c) : '_';
  if (stem.empty() || stem[0] == '.') stem = "object" + stem;
  std::string name = stem + ".drc";
  for (int k = 2;
       std::any_of(taken.begin(), taken.end(), [&](const GltfSideFile& f) { return f.name == name; }); ++k)
    name = stem + "_" + std::to_string(k) + ".drc";
  return name;
}

/// Full frames as a STEP animation of the morph weights: at frame k's time
/// (its label / frames_per_second; its index when the labels do not
/// increase) target k-1 has weight 1, the others 0 (frame 0: all 0).
json frame_animation(const Document& doc, const GltfWriteOptions& options, Buffers& buffers,
                     const std::vector<size_t>& nodes) {
  const size_t frames = doc.frame_labels.size();
  bool increasing = true;
  for (size_t k = 1; k < frames; ++k)
    increasing = increasing && doc.frame_labels[k] > doc.frame_labels[k - 1];
  const double fps = options.frames_per_second > 0 ? options.frames_per_second : 30.0;
  std::vector<float> times(frames), weights(frames * (frames - 1), 0.0f);
  for (size_t k = 0; k < frames; ++k) {
    times[k] = float((increasing ? double(doc.frame_labels[k]) - doc.frame_labels[0] : double(k)) / fps);
    if (k > 0) weights[k * (frames - 1) + (k - 1)] = 1.0f;
  }
  const int input =
      buffers.add_accessor(buffers.add_raw_view(float_bytes(times)), kFloat, false, frames, "SCALAR",
                           json::array({double(times.front())}), json::array({double(times.back())}));
  const int output = buffers.add_accessor(buffers.add_raw_view(float_bytes(weights)), kFloat, false,
                                          weights.size(), "SCALAR");
  json samplers = json::array(), channels = json::array();
  for (size_t node : nodes) {
    samplers.push_back(json{{"input", input}, {"output", output}, {"interpolation", "STEP"}});
    channels.push_back(
        json{{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", "weights"}}}});
  }
  return json{{"name", "frames"}, {"samplers", samplers}, {"channels", channels}};
}

Status check_bits(const GltfBits& b) {
  if (b.position < 1 || b.position > 16) return Status::invalid("position bits must be 1..16");
  if (b.uv < 1 || b.uv > 16) return Status::invalid("uv bits must be 1..16");
  if (b.normal < 2 || b.normal > 16) return Status::invalid("normal bits must be 2..16");
  return Status::success();
}

} // namespace

Status write_gltf(const Document& doc, const GltfWriteOptions& options, std::string* out,
                  std::vector<GltfSideFile>* drc_files, std::vector<std::string>* notes) {
  GltfBits bits = options.bits;
  if (Status s = check_bits(bits); !s.ok()) return s;
  if (options.lightmap_resolution > 1)
    bits.uv =
        std::min(16, std::max(bits.uv, int(std::ceil(std::log2(double(options.lightmap_resolution)))) + 2));
  const bool quantized =
      options.compression == GltfCompression::Quantize || options.compression == GltfCompression::Meshopt;

  Buffers buffers(options.compression == GltfCompression::Meshopt);
  Materials materials(options.texture_directory, buffers, notes);
  PrimitiveWriter writer(options, bits, buffers);
  json nodes = json::array(), meshes = json::array();
  const std::vector<int> parent = parents(doc);
  std::vector<json> extra_nodes; // mesh nodes of quantized objects with children
  const bool animated = doc.animation_mode == AnimationMode::Full && doc.frame_labels.size() > 1;
  std::vector<size_t> morph_nodes; // the nodes whose mesh has a target per frame

  for (size_t i = 0; i < doc.objects.size(); ++i) {
    const Object& object = doc.objects[i];
    json node{{"name", object.name}};
    // AAM.md: positions are in the object's frame or the world's, as
    // exported, and the file does not say which; so TM and pivot are not
    // applied (positions are written as stored) but kept, for the way back.
    if (object.transform) node["extras"]["AAM_TM"] = float_list(*object.transform);
    if (object.pivot) node["extras"]["AAM_pivot"] = float_list(*object.pivot);
    if (object.mirror) node["extras"]["AAM_mirror"] = *object.mirror;
    Mesh mesh;
    if (Status s = build_mesh(doc, object, &mesh); !s.ok()) return s;
    if (!mesh.primitives.empty()) {
      const Grid grid = quantized ? position_grid(mesh, bits.position) : Grid{};
      static const std::vector<std::vector<Vec3>> none;
      const bool morph = animated && object.frame_positions.size() + 1 == doc.frame_labels.size();
      const std::vector<std::vector<Vec3>>& frames = morph ? object.frame_positions : none;
      for (const std::vector<Vec3>& f : frames)
        if (f.size() != object.positions.size())
          return Status::invalid("object '" + object.name + "': a frame has " + std::to_string(f.size()) +
                                 " positions, frame 0 " + std::to_string(object.positions.size()));
      json primitives = json::array();
      for (const Primitive& p : mesh.primitives) {
        json prim;
        if (Status s = writer.write(p, grid, frames, &prim); !s.ok())
          return Status::invalid("object '" + object.name + "': " + s.message);
        if (p.material) prim["material"] = materials.index_of(*p.material);
        primitives.push_back(prim);
      }
      json m{{"name", object.name}, {"primitives", primitives}};
      if (morph) m["weights"] = std::vector<double>(frames.size(), 0.0);
      meshes.push_back(m);
      json mesh_node = quantized ? json{{"name", object.name}} : json();
      json& holder = quantized ? mesh_node : node;
      holder["mesh"] = meshes.size() - 1;
      const bool own_mesh_node = quantized && std::find(parent.begin(), parent.end(), int(i)) != parent.end();
      if (morph) morph_nodes.push_back(own_mesh_node ? doc.objects.size() + extra_nodes.size() : i);
      if (quantized) {
        holder["translation"] = {grid.origin[0], grid.origin[1], grid.origin[2]};
        holder["scale"] = {grid.step, grid.step, grid.step};
        // The dequantization transform must not reach the child objects:
        // an object with children carries its mesh on a child node of its own.
        const bool has_children = std::find(parent.begin(), parent.end(), int(i)) != parent.end();
        if (!has_children) {
          for (const char* key : {"mesh", "translation", "scale"})
            node[key] = mesh_node[key];
        } else {
          node["children"].push_back(doc.objects.size() + extra_nodes.size());
          extra_nodes.push_back(mesh_node);
        }
      }
    }
    if (drc_files && options.compression == GltfCompression::Draco && !mesh.primitives.empty()) {
      std::vector<const Primitive*> all;
      for (const Primitive& p : mesh.primitives)
        all.push_back(&p);
      DracoStream stream;
      if (Status s = draco_encode(all, bits, false, &stream); !s.ok()) return s;
      drc_files->push_back({drc_name(object.name, *drc_files), std::move(stream.bytes)});
    }
    nodes.push_back(node);
  }
  json roots = json::array();
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    if (parent[i] < 0)
      roots.push_back(i);
    else
      nodes[size_t(parent[i])]["children"].push_back(i);
  }
  for (json& n : extra_nodes)
    nodes.push_back(n);

  json animations = json::array();
  if (!morph_nodes.empty()) animations.push_back(frame_animation(doc, options, buffers, morph_nodes));

  json root;
  root["asset"] = json{{"version", "2.0"}, {"generator", "aamopt " + options.generator_version}};
  json scene = json::object();
  if (!roots.empty()) scene["nodes"] = roots;
  root["scenes"] = json::array({scene});
  root["scene"] = 0;
  if (!nodes.empty()) root["nodes"] = nodes;
  if (!meshes.empty()) root["meshes"] = meshes;
  if (!animations.empty()) root["animations"] = animations;
  if (!buffers.accessors().empty()) root["accessors"] = buffers.accessors();
  if (!buffers.buffer_views().empty()) root["bufferViews"] = buffers.buffer_views();
  if (!materials.materials().empty()) root["materials"] = materials.materials();
  if (!materials.textures().empty()) {
    root["textures"] = materials.textures();
    root["images"] = materials.images();
  }
  std::string data = buffers.data();
  data.resize((data.size() + 3) & ~size_t(3), '\0');
  json buffer_list = json::array();
  if (!data.empty()) {
    json b{{"byteLength", data.size()}};
    if (!options.binary) b["uri"] = "data:application/octet-stream;base64," + base64(data);
    buffer_list.push_back(b);
  }
  if (buffers.fallback_length() > 0)
    buffer_list.push_back(json{{"byteLength", (buffers.fallback_length() + 3) & ~size_t(3)},
                               {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
  if (!buffer_list.empty()) root["buffers"] = buffer_list;

  json used = json::array(), required = json::array();
  // note: a document without triangles uses no compression extension.
  const bool compressed = !meshes.empty();
  if (compressed && options.compression == GltfCompression::Draco) {
    used.push_back("KHR_draco_mesh_compression");
    if (!options.draco_fallback) required.push_back("KHR_draco_mesh_compression");
  }
  if (compressed && options.compression == GltfCompression::Meshopt) {
    used.push_back("EXT_meshopt_compression");
    required.push_back("EXT_meshopt_compression");
  }
  if (compressed && quantized) {
    used.push_back("KHR_mesh_quantization");
    required.push_back("KHR_mesh_quantization");
  }
  if (materials.lightmap_used()) used.push_back("MOZ_lightmap");
  if (!used.empty()) root["extensionsUsed"] = used;
  if (!required.empty()) root["extensionsRequired"] = required;

  std::string text = root.dump();
  if (!options.binary) {
    *out = std::move(text);
    return Status::success();
  }
  text.resize((text.size() + 3) & ~size_t(3), ' ');
  std::string glb;
  put_u32(glb, 0x46546C67); // "glTF"
  put_u32(glb, 2);
  put_u32(glb, uint32_t(12 + 8 + text.size() + (data.empty() ? 0 : 8 + data.size())));
  put_u32(glb, uint32_t(text.size()));
  put_u32(glb, 0x4E4F534A); // "JSON"
  glb += text;
  if (!data.empty()) {
    put_u32(glb, uint32_t(data.size()));
    put_u32(glb, 0x004E4942); // "BIN\0"
    glb += data;
  }
  *out = std::move(glb);
  return Status::success();
}

} // namespace aam
