// AAM objects <-> OpenMesh meshes. Both directions are written once over
// OpenMesh's BaseImporter / BaseExporter (openmesh_detail.h); the public
// functions at the end bind them to aam::Mesh with ImporterT / ExporterT.
#include "openmesh_detail.h"

#include <OpenMesh/Core/IO/exporter/ExporterT.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>

#include <algorithm>
#include <cstring>
#include <string>
#include <unordered_map>
#include <utility>

namespace aam {
namespace detail {

namespace {

using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::Vec2f;
using OpenMesh::Vec3f;
using OpenMesh::VertexHandle;

constexpr const char* kUv1 = "aam:uv1";
constexpr const char* kTvIndex[2] = {"aam:tv0", "aam:tv1"};
constexpr const char* kSmoothing = "aam:smoothing";
constexpr const char* kGroup = "aam:group";
constexpr const char* kObject = "aam:object";
constexpr const char* kVertex = "aam:vertex";
constexpr const char* kGroups = "aam:groups";
constexpr const char* kTexCoords = "aam:tex_coords";

std::string frame_property_name(size_t k) {
  return "aam:frame" + std::to_string(k);
}

template <class Handle>
void add_missing(OpenMesh::BaseKernel& kernel, Handle& handle, const std::string& name) {
  if (!kernel.get_property_handle(handle, name)) kernel.add_property(handle, name);
}

bool same_bits(const Vec2f& a, const Vec2f& b) {
  return std::memcmp(a.data(), b.data(), sizeof(float) * 2) == 0;
}
bool same_bits(const Vec3f& a, const Vec3f& b) {
  return std::memcmp(a.data(), b.data(), sizeof(float) * 3) == 0;
}

/// The exact bits of a UV, for deduplicating by value (0.0 and -0.0 differ,
/// as Document equality says).
uint64_t uv_key(const Vec2f& uv) {
  uint32_t x, y;
  std::memcpy(&x, &uv[0], 4);
  std::memcpy(&y, &uv[1], 4);
  return (static_cast<uint64_t>(x) << 32) | y;
}

/// Whether PolyConnectivity::add_face would accept the triangle: its tests in
/// its order (OpenMesh 9.0, PolyConnectivity.cc), read-only. Its patch
/// re-linking only queues link changes until every test has passed, so these
/// tests see the same mesh it does.
/// note: letting OpenMesh refuse the face would work too, but it logs every
/// refusal on omerr(), and the library must not print.
bool accepts_face(const OpenMesh::PolyConnectivity& mesh, const VertexHandle (&v)[3]) {
  if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) return false;
  HalfedgeHandle edge[3];
  for (int i = 0; i < 3; ++i) {
    if (!mesh.is_boundary(v[i])) return false; // complex vertex
    edge[i] = mesh.find_halfedge(v[i], v[(i + 1) % 3]);
    if (edge[i].is_valid() && !mesh.is_boundary(edge[i])) return false; // complex edge
  }
  for (int i = 0; i < 3; ++i) {
    const HalfedgeHandle inner_prev = edge[i], inner_next = edge[(i + 1) % 3];
    if (!inner_prev.is_valid() || !inner_next.is_valid()) continue;
    if (mesh.next_halfedge_handle(inner_prev) == inner_next) continue;
    // The faces between the two edges must move to another gap around the
    // shared vertex; with no other gap, OpenMesh gives up.
    HalfedgeHandle boundary_prev = mesh.opposite_halfedge_handle(inner_next);
    do
      boundary_prev = mesh.opposite_halfedge_handle(mesh.next_halfedge_handle(boundary_prev));
    while (!mesh.is_boundary(boundary_prev));
    if (boundary_prev == inner_prev) return false;
  }
  return true;
}

} // namespace

MeshProperties find_properties(const OpenMesh::BaseKernel& kernel) {
  MeshProperties p;
  kernel.get_property_handle(p.uv1, kUv1);
  for (int layer = 0; layer < 2; ++layer)
    kernel.get_property_handle(p.tv_index[layer], kTvIndex[layer]);
  kernel.get_property_handle(p.smoothing, kSmoothing);
  kernel.get_property_handle(p.group, kGroup);
  kernel.get_property_handle(p.object, kObject);
  kernel.get_property_handle(p.source_vertex, kVertex);
  for (size_t k = 1;; ++k) {
    OpenMesh::VPropHandleT<Vec3f> frame;
    if (!kernel.get_property_handle(frame, frame_property_name(k))) break;
    p.frames.push_back(frame);
  }
  kernel.get_property_handle(p.groups, kGroups);
  kernel.get_property_handle(p.tex_coords, kTexCoords);
  return p;
}

MeshProperties attach_properties(OpenMesh::BaseKernel& kernel, size_t frame_count) {
  MeshProperties p;
  add_missing(kernel, p.uv1, kUv1);
  for (int layer = 0; layer < 2; ++layer)
    add_missing(kernel, p.tv_index[layer], kTvIndex[layer]);
  add_missing(kernel, p.smoothing, kSmoothing);
  add_missing(kernel, p.group, kGroup);
  add_missing(kernel, p.object, kObject);
  add_missing(kernel, p.source_vertex, kVertex);
  for (size_t k = 1; k < frame_count; ++k) {
    OpenMesh::VPropHandleT<Vec3f> frame;
    add_missing(kernel, frame, frame_property_name(k));
  }
  add_missing(kernel, p.groups, kGroups);
  add_missing(kernel, p.tex_coords, kTexCoords);
  return find_properties(kernel);
}

// ---- Document -> mesh ---------------------------------------------------------

ImportResult import_objects(const Document& doc, const std::vector<const Object*>& objects,
                            OpenMesh::IO::BaseImporter& importer, const ImportSettings& settings,
                            BridgeStats* stats) {
  ImportResult result;
  OpenMesh::BaseKernel* kernel = importer.kernel();
  // Connectivity lets us predict OpenMesh's refusals and walk a face's
  // halfedges; every OpenMesh mesh type has it, a custom importer may not.
  auto* topology = dynamic_cast<OpenMesh::PolyConnectivity*>(kernel);
  const bool with_properties = settings.properties && kernel;

  size_t frame_count = 1, vertex_total = importer.n_vertices(), face_total = importer.n_faces();
  for (const Object* o : objects) {
    if (settings.frames) frame_count = std::max(frame_count, 1 + o->frame_positions.size());
    vertex_total += o->positions.size();
    face_total += o->triangle_count();
  }
  importer.reserve(static_cast<unsigned>(vertex_total), static_cast<unsigned>(face_total * 3 / 2 + 3),
                   static_cast<unsigned>(face_total));

  MeshProperties p;
  std::vector<GroupInfo>* group_list = nullptr;
  std::vector<Vec2f>* tex_list = nullptr;
  int32_t object_base = 0;
  if (with_properties) {
    p = attach_properties(*kernel, frame_count);
    group_list = &kernel->mproperty(p.groups)[0];
    tex_list = &kernel->mproperty(p.tex_coords)[0];
    // A second read into the same mesh (read_mesh with _clear = false)
    // appends: its objects get new numbers.
    const auto& object_of = kernel->property(p.object);
    for (size_t f = 0; f < importer.n_faces(); ++f)
      object_base = std::max(object_base, object_of[static_cast<int>(f)] + 1);
  }
  if (!settings.frames) p.frames.clear();

  int64_t source_base = static_cast<int64_t>(importer.n_vertices());
  const size_t first_new_halfedge = topology ? topology->n_halfedges() : 0;
  std::vector<VertexHandle> handles;
  OpenMesh::IO::BaseImporter::VHandles face(3);
  std::vector<Vec2f> corner_uv(3);

  for (size_t oi = 0; oi < objects.size(); ++oi) {
    const Object& o = *objects[oi];
    const int64_t source_offset = source_base;
    source_base += static_cast<int64_t>(o.positions.size());
    const size_t tv_offset = tex_list ? tex_list->size() : 0;
    const size_t group_offset = group_list ? group_list->size() : 0;

    auto link_vertex = [&](VertexHandle vh, uint32_t index) {
      if (!with_properties) return;
      kernel->property(p.source_vertex)[vh.idx()] = static_cast<int32_t>(source_offset + index);
      for (size_t k = 0; k < p.frames.size(); ++k) {
        const Vec3& f = k < o.frame_positions.size() ? o.frame_positions[k][index] : o.positions[index];
        kernel->property(p.frames[k])[vh.idx()] = Vec3f(f.x, f.y, f.z);
      }
    };

    handles.resize(o.positions.size());
    for (size_t i = 0; i < o.positions.size(); ++i) {
      const Vec3& v = o.positions[i];
      handles[i] = importer.add_vertex(Vec3f(v.x, v.y, v.z));
      link_vertex(handles[i], static_cast<uint32_t>(i));
    }
    if (tex_list)
      for (const Vec2& t : o.tex_coords)
        tex_list->push_back(Vec2f(t.x, t.y));

    for (size_t gi = 0; gi < o.groups.size(); ++gi) {
      const Group& g = o.groups[gi];
      const Material* material = group_material(doc, o, g);
      const int streams = g.tex_stream_count();
      int stream_of_layer[2] = {-1, -1};
      for (int s = 0; s < streams; ++s) {
        const int layer = texture_layer_of_stream(material, streams, s);
        if (layer == 0 || layer == 1) stream_of_layer[layer] = s;
      }
      if (group_list)
        group_list->push_back(GroupInfo{g.id, {stream_of_layer[0] >= 0, stream_of_layer[1] >= 0}});

      for (size_t j = 0; j < g.triangles.size(); ++j) {
        const Triangle& t = g.triangles[j];
        VertexHandle use[3] = {handles[t.v[0]], handles[t.v[1]], handles[t.v[2]]};
        FaceHandle fh;
        const bool distinct = use[0] != use[1] && use[1] != use[2] && use[0] != use[2];
        if (distinct && (!topology || accepts_face(*topology, use))) {
          face.assign(use, use + 3);
          fh = importer.add_face(face);
        }
        if (!fh.is_valid()) {
          // Fresh copies of the three vertices always take the face, so the
          // triangle is kept; "aam:vertex" links them back to the originals.
          for (int k = 0; k < 3; ++k) {
            const Vec3& v = o.positions[t.v[k]];
            use[k] = importer.add_vertex(Vec3f(v.x, v.y, v.z));
            link_vertex(use[k], t.v[k]);
          }
          face.assign(use, use + 3);
          fh = importer.add_face(face);
          if (stats) {
            stats->refused_faces += 1;
            stats->duplicated_vertices += 3;
          }
        }
        if (stats) stats->faces += 1;

        Vec2f uv[2][3];
        int32_t tv[2][3];
        for (int layer = 0; layer < 2; ++layer)
          for (int k = 0; k < 3; ++k) {
            const int s = stream_of_layer[layer];
            if (s < 0) {
              uv[layer][k] = Vec2f(0, 0);
              tv[layer][k] = -1;
              continue;
            }
            const uint32_t index = g.tex[static_cast<size_t>(s)][j][k];
            uv[layer][k] = Vec2f(o.tex_coords[index].x, o.tex_coords[index].y);
            tv[layer][k] = static_cast<int32_t>(tv_offset + index);
          }
        if (settings.face_texcoords) {
          corner_uv.assign(uv[0], uv[0] + 3);
          importer.add_face_texcoords(fh, use[0], corner_uv);
          result.face_texcoords = result.face_texcoords || stream_of_layer[0] >= 0;
        }
        if (settings.vertex_texcoords && stream_of_layer[0] >= 0) {
          for (int k = 0; k < 3; ++k)
            importer.set_texcoord(use[k], uv[0][k]);
          result.vertex_texcoords = true;
        }
        if (topology) {
          // The face's halfedge points to the first corner (OpenMesh's
          // add_face does so already; setting it makes it our rule).
          HalfedgeHandle h = topology->halfedge_handle(fh);
          for (int n = 0; n < 3 && topology->to_vertex_handle(h) != use[0]; ++n)
            h = topology->next_halfedge_handle(h);
          topology->set_halfedge_handle(fh, h);
          if (with_properties)
            for (int k = 0; k < 3; ++k, h = topology->next_halfedge_handle(h)) {
              kernel->property(p.uv1)[h.idx()] = uv[1][k];
              kernel->property(p.tv_index[0])[h.idx()] = tv[0][k];
              kernel->property(p.tv_index[1])[h.idx()] = tv[1][k];
            }
        }
        if (with_properties) {
          kernel->property(p.smoothing)[fh.idx()] = t.smoothing;
          kernel->property(p.group)[fh.idx()] = static_cast<int32_t>(group_offset + gi);
          kernel->property(p.object)[fh.idx()] = object_base + static_cast<int32_t>(oi);
        }
      }
    }
  }

  // Halfedges without a face hold no corner; OpenMesh leaves their texcoords
  // uninitialized (VectorT has no default value) and "aam:tv<k>" at 0, which
  // would name TV entry 0 if a filter turned one into a corner.
  if (topology)
    for (size_t i = first_new_halfedge; i < topology->n_halfedges(); ++i) {
      const HalfedgeHandle h(static_cast<int>(i));
      if (!topology->is_boundary(h)) continue;
      if (settings.face_texcoords) importer.set_texcoord(h, Vec2f(0, 0));
      if (with_properties) {
        kernel->property(p.uv1)[h.idx()] = Vec2f(0, 0);
        kernel->property(p.tv_index[0])[h.idx()] = -1;
        kernel->property(p.tv_index[1])[h.idx()] = -1;
      }
    }
  return result;
}

// ---- mesh -> Document ---------------------------------------------------------

std::vector<int32_t> object_values(OpenMesh::IO::BaseExporter& exporter) {
  std::vector<int32_t> values;
  const OpenMesh::BaseKernel* kernel = exporter.kernel();
  OpenMesh::FPropHandleT<int32_t> handle;
  if (!kernel || !kernel->get_property_handle(handle, kObject)) return values;
  const auto& object_of = kernel->property(handle);
  const bool status = exporter.has_face_status();
  for (size_t f = 0; f < exporter.n_faces(); ++f) {
    const FaceHandle fh(static_cast<int>(f));
    if (!status || !exporter.status(fh).deleted()) values.push_back(object_of[fh.idx()]);
  }
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

namespace {

/// One triangle of the mesh: its group index, mask, and per corner the mesh
/// vertex and the halfedge pointing to it (which holds the corner's UVs).
struct MeshTriangle {
  int32_t group;
  uint32_t smoothing;
  int vertex[3];
  int halfedge[3];
};

/// Maps a source index ("aam:vertex") to the first vertex linked to it:
/// a flat table when the indices are dense, as they are for meshes made by
/// to_openmesh, else a hash map.
class SourceTable {
public:
  SourceTable(int32_t max_source, size_t vertices) {
    dense_ = max_source >= 0 && static_cast<size_t>(max_source) <= 4 * vertices + 1024;
    if (dense_) flat_.assign(static_cast<size_t>(max_source) + 1, -1);
  }
  int32_t& operator[](int32_t source) {
    if (dense_) return flat_[static_cast<size_t>(source)];
    return sparse_.try_emplace(source, -1).first->second;
  }

private:
  bool dense_ = false;
  std::vector<int32_t> flat_;
  std::unordered_map<int32_t, int32_t> sparse_;
};

/// The UV layer each TI stream of a group holds, given the layers the group
/// has: the material's order (texture_layer_of_stream) when it names exactly
/// those layers, else the layers in order, as for a lighting-map-only group
/// whose material is gone.
std::array<int, 2> layers_of_streams(const Material* material, const std::array<bool, 2>& has_uv,
                                     int* count) {
  std::array<int, 2> present{-1, -1};
  int n = 0;
  for (int layer = 0; layer < 2; ++layer)
    if (has_uv[static_cast<size_t>(layer)]) present[static_cast<size_t>(n++)] = layer;
  *count = n;
  std::array<int, 2> mapped{-1, -1};
  std::array<bool, 2> seen{false, false};
  for (int s = 0; s < n; ++s) {
    const int layer = texture_layer_of_stream(material, n, s);
    if (layer != 0 && layer != 1) return present;
    mapped[static_cast<size_t>(s)] = layer;
    seen[static_cast<size_t>(layer)] = true;
  }
  return seen == has_uv ? mapped : present;
}

} // namespace

void export_object(OpenMesh::IO::BaseExporter& exporter, const ExportSettings& settings, const Document& doc,
                   Object& object) {
  const OpenMesh::BaseKernel* kernel = exporter.kernel();
  const MeshProperties p = kernel ? find_properties(*kernel) : MeshProperties();
  const bool whole = settings.object < 0;
  const int n_vertices = static_cast<int>(exporter.n_vertices());
  const int n_faces = static_cast<int>(exporter.n_faces());
  const bool vertex_status = exporter.has_vertex_status(), face_status = exporter.has_face_status();

  std::vector<GroupInfo> infos;
  if (p.groups.is_valid()) infos = kernel->mproperty(p.groups)[0];
  if (infos.empty()) infos.push_back(GroupInfo{0, {settings.default_uv0, false}});

  // 1. The live faces, split into triangles (fans from the first corner).
  std::vector<MeshTriangle> triangles;
  triangles.reserve(static_cast<size_t>(n_faces));
  std::vector<int> ring;
  const size_t max_ring = 2 * exporter.n_edges() + 1;
  for (int f = 0; f < n_faces; ++f) {
    const FaceHandle fh(f);
    if (face_status && exporter.status(fh).deleted()) continue;
    if (!whole && (!p.object.is_valid() || kernel->property(p.object)[f] != settings.object)) continue;
    ring.clear();
    const int first = exporter.get_halfedge_id(fh);
    for (int h = first; h >= 0 && ring.size() < max_ring;) {
      ring.push_back(h);
      h = exporter.get_next_halfedge_id(HalfedgeHandle(h));
      if (h == first) break;
    }
    int32_t group = p.group.is_valid() ? kernel->property(p.group)[f] : 0;
    if (group < 0 || static_cast<size_t>(group) >= infos.size()) group = 0;
    const uint32_t smoothing = p.smoothing.is_valid() ? kernel->property(p.smoothing)[f] : 0;
    auto to_vertex = [&](int h) { return exporter.get_to_vertex_id(HalfedgeHandle(h)); };
    for (size_t i = 1; i + 1 < ring.size(); ++i)
      triangles.push_back(MeshTriangle{group,
                                       smoothing,
                                       {to_vertex(ring[0]), to_vertex(ring[i]), to_vertex(ring[i + 1])},
                                       {ring[0], ring[i], ring[i + 1]}});
  }

  // 2. Vertices: linked ones back to their index (in index order, so an
  // unedited mesh keeps its numbering), identical duplicates merged, the
  // rest appended in mesh order.
  std::vector<char> used(static_cast<size_t>(n_vertices), whole ? 1 : 0);
  if (!whole)
    for (const MeshTriangle& t : triangles)
      for (int v : t.vertex)
        used[static_cast<size_t>(v)] = 1;
  if (vertex_status)
    for (int v = 0; v < n_vertices; ++v)
      if (exporter.status(VertexHandle(v)).deleted()) used[static_cast<size_t>(v)] = 0;

  const OpenMesh::PropertyT<int32_t>* source =
      p.source_vertex.is_valid() ? &kernel->property(p.source_vertex) : nullptr;
  std::vector<const OpenMesh::PropertyT<Vec3f>*> frames;
  for (const auto& h : p.frames)
    frames.push_back(&kernel->property(h));
  auto source_of = [&](int v) { return source ? (*source)[v] : -1; };
  auto same_vertex = [&](int a, int b) {
    if (!same_bits(exporter.point(VertexHandle(a)), exporter.point(VertexHandle(b)))) return false;
    for (const auto* f : frames)
      if (!same_bits((*f)[a], (*f)[b])) return false;
    return true;
  };

  int32_t max_source = -1;
  for (int v = 0; v < n_vertices; ++v)
    if (used[static_cast<size_t>(v)]) max_source = std::max(max_source, source_of(v));
  SourceTable first_linked(max_source, static_cast<size_t>(n_vertices));
  std::vector<std::pair<int32_t, int>> linked; // (source index, vertex)
  std::vector<int> fresh;
  std::vector<int> merged_into(static_cast<size_t>(n_vertices), -1);
  for (int v = 0; v < n_vertices; ++v) {
    if (!used[static_cast<size_t>(v)]) continue;
    const int32_t s = source_of(v);
    if (s < 0) {
      fresh.push_back(v);
      continue;
    }
    int32_t& first = first_linked[s];
    if (first < 0) {
      first = v;
      linked.emplace_back(s, v);
    } else if (same_vertex(v, first)) {
      merged_into[static_cast<size_t>(v)] = first;
    } else {
      fresh.push_back(v); // a moved duplicate: merging would move it back
    }
  }
  std::sort(linked.begin(), linked.end());

  size_t frame_total = 0;
  if (doc.animation_mode == AnimationMode::Full && !doc.frame_labels.empty())
    frame_total = doc.frame_labels.size() - 1;
  const size_t out_vertices = linked.size() + fresh.size();
  std::vector<Vec3> positions(out_vertices);
  std::vector<std::vector<Vec3>> frame_positions(frame_total, std::vector<Vec3>(out_vertices));
  std::vector<int32_t> out_source(out_vertices);
  std::vector<int32_t> out_index(static_cast<size_t>(n_vertices), -1);
  auto emit_vertex = [&](size_t i, int v) {
    out_index[static_cast<size_t>(v)] = static_cast<int32_t>(i);
    out_source[i] = source_of(v);
    const Vec3f pt = exporter.point(VertexHandle(v));
    positions[i] = Vec3{pt[0], pt[1], pt[2]};
    for (size_t k = 0; k < frame_total; ++k) {
      if (k < frames.size()) {
        const Vec3f& f = (*frames[k])[v];
        frame_positions[k][i] = Vec3{f[0], f[1], f[2]};
      } else {
        frame_positions[k][i] = positions[i]; // a mesh without frames holds still
      }
    }
  };
  size_t next = 0;
  for (const auto& [s, v] : linked)
    emit_vertex(next++, v);
  for (int v : fresh)
    emit_vertex(next++, v);
  for (int v = 0; v < n_vertices; ++v)
    if (merged_into[static_cast<size_t>(v)] >= 0)
      out_index[static_cast<size_t>(v)] = out_index[static_cast<size_t>(merged_into[static_cast<size_t>(v)])];

  if (object.colors && object.colors->size() == object.positions.size()) {
    std::vector<Color> colors(out_vertices);
    for (size_t i = 0; i < out_vertices; ++i)
      if (out_source[i] >= 0 && static_cast<size_t>(out_source[i]) < object.colors->size())
        colors[i] = (*object.colors)[static_cast<size_t>(out_source[i])];
    object.colors = std::move(colors);
  }

  // 3. Texture vertices: a corner keeps its TV index while that entry still
  // holds its UV; other UVs become entries, one per distinct value.
  const OpenMesh::PropertyT<Vec2f>* uv1 = p.uv1.is_valid() ? &kernel->property(p.uv1) : nullptr;
  const OpenMesh::PropertyT<int32_t>* tv_of[2] = {
      p.tv_index[0].is_valid() ? &kernel->property(p.tv_index[0]) : nullptr,
      p.tv_index[1].is_valid() ? &kernel->property(p.tv_index[1]) : nullptr};
  static const std::vector<Vec2f> kNoTexCoords;
  const std::vector<Vec2f>& initial =
      p.tex_coords.is_valid() ? kernel->mproperty(p.tex_coords)[0] : kNoTexCoords;
  auto corner_uv = [&](const MeshTriangle& t, int k, int layer) {
    if (layer == 1) return uv1 ? (*uv1)[t.halfedge[k]] : Vec2f(0, 0);
    return settings.uv0_from_vertices ? exporter.texcoord(VertexHandle(t.vertex[k]))
                                      : exporter.texcoord(HalfedgeHandle(t.halfedge[k]));
  };
  auto kept_index = [&](const MeshTriangle& t, int k, int layer, const Vec2f& uv) -> int32_t {
    if (!tv_of[layer]) return -1;
    const int32_t i = (*tv_of[layer])[t.halfedge[k]];
    return i >= 0 && static_cast<size_t>(i) < initial.size() && same_bits(initial[static_cast<size_t>(i)], uv)
               ? i
               : -1;
  };

  std::vector<Vec2> tex_coords;
  std::vector<int32_t> kept_to_out; // index in `initial` -> output index (one object only)
  if (whole) {
    tex_coords.reserve(initial.size());
    for (const Vec2f& t : initial)
      tex_coords.push_back(Vec2{t[0], t[1]});
  } else {
    // One object of a scene: keep only the entries its corners use.
    kept_to_out.assign(initial.size(), -1);
    for (const MeshTriangle& t : triangles)
      for (int layer = 0; layer < 2; ++layer)
        if (infos[static_cast<size_t>(t.group)].has_uv[static_cast<size_t>(layer)])
          for (int k = 0; k < 3; ++k) {
            const int32_t i = kept_index(t, k, layer, corner_uv(t, k, layer));
            if (i >= 0) kept_to_out[static_cast<size_t>(i)] = 0;
          }
    for (size_t i = 0; i < initial.size(); ++i)
      if (kept_to_out[i] == 0) {
        kept_to_out[i] = static_cast<int32_t>(tex_coords.size());
        tex_coords.push_back(Vec2{initial[i][0], initial[i][1]});
      }
  }
  std::unordered_map<uint64_t, uint32_t> by_value; // built at the first UV that needs an entry
  bool by_value_built = false;
  auto tex_index = [&](const MeshTriangle& t, int k, int layer) -> uint32_t {
    const Vec2f uv = corner_uv(t, k, layer);
    const int32_t kept = kept_index(t, k, layer, uv);
    if (kept >= 0) return static_cast<uint32_t>(whole ? kept : kept_to_out[static_cast<size_t>(kept)]);
    if (!by_value_built) {
      for (size_t i = 0; i < tex_coords.size(); ++i)
        by_value.try_emplace(uv_key(Vec2f(tex_coords[i].x, tex_coords[i].y)), static_cast<uint32_t>(i));
      by_value_built = true;
    }
    auto [it, added] = by_value.try_emplace(uv_key(uv), static_cast<uint32_t>(tex_coords.size()));
    if (added) tex_coords.push_back(Vec2{uv[0], uv[1]});
    return it->second;
  };

  // 4. Groups, in "aam:groups" order, triangles in face order; each UV layer
  // goes back to the TI stream the material gives it.
  std::vector<Group> groups(infos.size());
  std::vector<std::array<int, 2>> layer_of_stream(infos.size(), {-1, -1});
  std::vector<int> stream_count(infos.size(), 0);
  for (size_t g = 0; g < infos.size(); ++g) {
    groups[g].id = infos[g].id;
    layer_of_stream[g] =
        layers_of_streams(group_material(doc, object, groups[g]), infos[g].has_uv, &stream_count[g]);
  }
  for (const MeshTriangle& t : triangles) {
    const size_t g = static_cast<size_t>(t.group);
    Group& group = groups[g];
    Triangle out;
    for (int k = 0; k < 3; ++k)
      out.v[static_cast<size_t>(k)] = static_cast<uint32_t>(out_index[static_cast<size_t>(t.vertex[k])]);
    out.smoothing = t.smoothing;
    group.triangles.push_back(out);
    for (int s = 0; s < stream_count[g]; ++s) {
      TexTriangle tt;
      for (int k = 0; k < 3; ++k)
        tt[static_cast<size_t>(k)] = tex_index(t, k, layer_of_stream[g][static_cast<size_t>(s)]);
      group.tex[static_cast<size_t>(s)].push_back(tt);
    }
  }
  if (!whole) // a scene's groups do not say which object they came from
    groups.erase(
        std::remove_if(groups.begin(), groups.end(), [](const Group& g) { return g.triangles.empty(); }),
        groups.end());

  object.positions = std::move(positions);
  object.frame_positions = std::move(frame_positions);
  object.tex_coords = std::move(tex_coords);
  object.groups = std::move(groups);
  // The mesh carries no normals (the groups above have no normal_indices),
  // and the old ones would name corners that may be gone: clear them.
  object.normals.clear();
}

} // namespace detail

// ---- public API ------------------------------------------------------------------

MeshProperties MeshProperties::attach(Mesh& mesh, size_t frame_count) {
  if (!mesh.has_halfedge_texcoords2D()) mesh.request_halfedge_texcoords2D();
  return detail::attach_properties(mesh, frame_count);
}

MeshProperties MeshProperties::find(const Mesh& mesh) {
  return detail::find_properties(mesh);
}

Mesh to_openmesh(const Document& doc, const Object& object, BridgeStats* stats) {
  if (stats) *stats = BridgeStats{};
  Mesh mesh;
  MeshProperties::attach(mesh, 1 + object.frame_positions.size());
  OpenMesh::IO::ImporterT<Mesh> importer(mesh);
  detail::ImportSettings settings;
  settings.frames = true;
  detail::import_objects(doc, {&object}, importer, settings, stats);
  return mesh;
}

Mesh scene_to_openmesh(const Document& doc, BridgeStats* stats) {
  if (stats) *stats = BridgeStats{};
  Mesh mesh;
  MeshProperties::attach(mesh);
  OpenMesh::IO::ImporterT<Mesh> importer(mesh);
  std::vector<const Object*> objects;
  for (const Object& o : doc.objects)
    objects.push_back(&o);
  detail::import_objects(doc, objects, importer, detail::ImportSettings{}, stats);
  return mesh;
}

void from_openmesh(const Mesh& mesh, const Document& doc, Object& object) {
  OpenMesh::IO::ExporterT<Mesh> exporter(mesh);
  detail::ExportSettings settings;
  settings.default_uv0 = mesh.has_halfedge_texcoords2D();
  detail::export_object(exporter, settings, doc, object);
}

Document document_from_openmesh(const Mesh& mesh, const std::string& object_name) {
  Document doc;
  doc.header = Header::Mesh;
  Object object;
  object.id = 0;
  object.name = object_name;
  object.parent = -1;
  object.material_id = -1;
  from_openmesh(mesh, doc, object);
  doc.objects.push_back(std::move(object));
  return doc;
}

} // namespace aam
