// split — unified render vertices (contract in split.h).
//
// Why the algorithm is what it is:
// - A GPU vertex is one (position, normal, UV 0, UV 1) tuple; AAM keeps
//   positions (V_List) and texture vertices (TV_List) in separate lists with
//   separate indices, and XVR splits them at load time unless the file is
//   already "pre-split" (AAM.md, "What real files show": newer 3ds Max
//   exports write TV_List as long as V_List with each TI: equal to its I:).
//   Writing that layout moves the work from every load to one offline pass.
// - Two UV layers share one TV_List, so a render vertex cannot find both of
//   its UVs at its own index. Decision: layer 0 at TV[0..V), layer 1 at
//   TV[V..2V), the layer-1 TI: being I: + V. Layer 0 keeps the plain
//   pre-split form (TI: == I:), layer 1 differs by one constant per object,
//   and the list is exactly 2V long with no holes. Interleaving (TV[2i],
//   TV[2i+1]) was the other candidate; it breaks TI: == I: for layer 0 too.
//   (Whether XVR's loader skips its own split for such a two-layer file is
//   not documented anywhere we know of; the file is valid either way.)
// - Which layer a TI: stream holds depends on the material (Tx: N + TS: Y
//   gives one stream that is layer 1), so streams are mapped with the same
//   texture_layer_of_stream(group_material(...)) the reader and the OpenMesh
//   bridge use, and written back to the same streams.
// - Identity is by value, not by index: a corner's vertex class comes from
//   vertex_classes (positions in every Full frame, so two vertices that meet
//   in frame 0 but move apart later stay apart, and per-vertex colors), and
//   the render vertices of one class sit in a short list (usually 1 to 4
//   entries: the seams and creases through that position), walked per
//   corner. No hash map on the corners at all: the class numbering already
//   did the hashing, once per vertex.
// - Normals are per-vertex after the split (normal_indices == I), so later
//   filters and exports can treat them as a vertex attribute.
// - One pass over the corners, rewriting every index in place (a corner
//   reads its old indices, then writes its new ones), then the lists are
//   rebuilt from the first corner of each render vertex: no per-corner
//   scratch at all. A render vertex remembers the normal and TV indices it
//   came from (16 bytes), compared before the values they name.
//
// note: timing, make_large_mesh(1'000'000, 1) after normals (1M triangles,
// 0.5M -> 1.19M vertices, two layers), one core of the project's shared
// 2-core VM, Release: about 48 ms when malloc is tuned so that nothing
// faults, 75 to 100 ms as is (about 19000 page faults: the three new lists
// alone are 47 MB). Cancelling stops between objects, never inside one.
#include "split.h"

#include "common/remap.h"
#include "core_filters.h"

#include <aam/core_filter_names.h>
#include <aam/filter_binding.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace aam::filters {

namespace {

constexpr uint32_t kNone = UINT32_MAX;

/// A render vertex: where its normal and UVs come from (the first corner
/// that made it: indices into the object's lists, kNone for none), and the
/// render vertex made before it in its vertex class.
struct Record {
  uint32_t normal;
  std::array<uint32_t, 2> uv; ///< TV_List index of layer 0, layer 1
  uint32_t next;
};

bool has_normals(const Object& o) {
  if (o.normals.empty()) return false;
  for (const Group& g : o.groups)
    if (!g.triangles.empty() && g.normal_indices.size() != g.triangles.size()) return false;
  return true;
}

/// Compares list entries by value (0.0 equals -0.0); kNone reads as zero.
class Values {
public:
  explicit Values(const Object& o) : o_(o) {}
  bool same_normal(uint32_t a, uint32_t b) const {
    if (a == b) return true;
    const Vec3 x = normal(a), y = normal(b);
    return x.x == y.x && x.y == y.y && x.z == y.z;
  }
  bool same_uv(uint32_t a, uint32_t b) const {
    if (a == b) return true;
    const Vec2 x = uv(a), y = uv(b);
    return x.x == y.x && x.y == y.y;
  }
  Vec3 normal(uint32_t i) const { return i == kNone ? Vec3{} : o_.normals[i]; }
  Vec2 uv(uint32_t i) const { return i == kNone ? Vec2{} : o_.tex_coords[i]; }

private:
  const Object& o_;
};

/// What split_object did to one object.
struct ObjectStats {
  bool two_layers = false;
};

/// Splits one object in place: the indices are rewritten as the render
/// vertices are found (each corner reads its old indices, then writes its
/// new ones), and the lists are rebuilt at the end from the old ones.
void split_object(const Document& doc, Object& o, const SplitOptions& options, ObjectStats* stats) {
  size_t class_count = 0;
  const std::vector<uint32_t> cls = vertex_classes(o, true, true, &class_count);
  const bool normals = has_normals(o);
  const Values values(o);       // reads the old normals and TV_List until the end
  std::vector<uint32_t> source; // render vertex -> old vertex
  std::vector<Record> records;  // per render vertex
  // Reserved for three render vertices per vertex (a flat-shaded closed
  // mesh has about six corners per vertex, UV-split ones two to three) so
  // they seldom move: reserving touches no memory, growing copies it.
  // note: not for one per corner: 16 bytes per corner of a 1M-triangle
  // mesh is 48 MB, above glibc's largest mmap threshold (32 MB), so such a
  // block is mapped afresh, and page-faulted, on every run.
  size_t corners = 0;
  for (const Group& g : o.groups)
    corners += 3 * g.triangles.size();
  const size_t expected = std::min(corners, 3 * o.positions.size() + 16);
  source.reserve(expected);
  records.reserve(expected);
  std::array<bool, 2> layer_used{false, false};

  // note: the corner's indices are compared first: corners of one render
  // vertex almost always use the same normal and TV entries, so the values
  // (scattered in memory) are read only when the indices differ.
  std::vector<uint32_t> head(class_count, kNone); // newest render vertex of each class
  for (Group& g : o.groups) {
    const std::array<int, 2> layer = stream_layers(doc, o, g);
    std::vector<TexTriangle>* stream_of_layer[2] = {nullptr, nullptr};
    if (options.uv && !g.triangles.empty())
      for (size_t s = 0; s < 2; ++s)
        if (layer[s] == 0 || layer[s] == 1) {
          stream_of_layer[layer[s]] = &g.tex[s];
          layer_used[static_cast<size_t>(layer[s])] = true;
        }
    if (!normals) g.normal_indices.clear();
    for (size_t t = 0; t < g.triangles.size(); ++t) {
      Triangle& tri = g.triangles[t];
      for (size_t k = 0; k < 3; ++k) {
        const uint32_t c = cls[tri.v[k]];
        const uint32_t n = normals ? g.normal_indices[t][k] : kNone;
        uint32_t* ti[2] = {stream_of_layer[0] ? &(*stream_of_layer[0])[t][k] : nullptr,
                           stream_of_layer[1] ? &(*stream_of_layer[1])[t][k] : nullptr};
        const uint32_t uv0 = ti[0] ? *ti[0] : kNone, uv1 = ti[1] ? *ti[1] : kNone;
        uint32_t r = head[c];
        while (r != kNone) {
          const Record& e = records[r];
          if ((e.normal == n && e.uv[0] == uv0 && e.uv[1] == uv1) ||
              (values.same_normal(e.normal, n) && values.same_uv(e.uv[0], uv0) &&
               values.same_uv(e.uv[1], uv1)))
            break;
          r = e.next;
        }
        if (r == kNone) {
          r = static_cast<uint32_t>(source.size());
          source.push_back(tri.v[k]);
          records.push_back(Record{n, {uv0, uv1}, head[c]});
          head[c] = r;
        }
        tri.v[k] = r;
        if (normals) g.normal_indices[t][k] = r;
        if (ti[0]) *ti[0] = r;
        if (ti[1]) *ti[1] = r; // + V below when the object uses both layers
      }
    }
  }

  // The lists, from the first corner of each render vertex.
  const size_t count = source.size();
  const bool two = layer_used[0] && layer_used[1];
  stats->two_layers = options.uv && two;
  if (options.uv) {
    std::vector<Vec2> tex;
    if (layer_used[0] || layer_used[1]) {
      tex.resize(two ? 2 * count : count);
      Vec2* out = tex.data();
      for (size_t l = 0; l < 2; ++l)
        if (layer_used[l])
          for (size_t i = 0; i < count; ++i)
            *out++ = values.uv(records[i].uv[l]);
    }
    if (two) {
      const uint32_t offset = static_cast<uint32_t>(count);
      for (Group& g : o.groups) {
        const std::array<int, 2> layer = stream_layers(doc, o, g);
        for (size_t s = 0; s < 2; ++s)
          if (layer[s] == 1)
            for (TexTriangle& t : g.tex[s])
              for (uint32_t& i : t)
                i += offset;
      }
    }
    o.tex_coords = std::move(tex);
  }
  if (normals) {
    std::vector<Vec3> list(count);
    for (size_t i = 0; i < count; ++i)
      list[i] = values.normal(records[i].normal);
    o.normals = std::move(list);
  } else {
    o.normals.clear();
  }
  gather_vertices(o, source);
}

} // namespace

Status split(Document& doc, const SplitOptions& options, SplitReport* report, Progress* progress) {
  SplitReport r;
  size_t total = 0;
  for (const Object& o : doc.objects)
    total += o.triangle_count();
  for (const Object& o : doc.objects) {
    r.vertices_before += o.positions.size();
    r.tex_coords_before += o.tex_coords.size();
  }

  size_t done = 0;
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    Object& o = doc.objects[i];
    if (progress && !progress->update(total ? static_cast<double>(done) / total : 0.0))
      return Status::cancelled("split: cancelled");
    done += o.triangle_count();
    if (o.skin.flag == Flag::Yes) {
      r.objects_skipped += 1;
      continue;
    }
    if (o.triangle_count() == 0) continue;
    ObjectStats stats;
    split_object(doc, o, options, &stats);
    r.objects_split += 1;
    r.two_layer_objects += stats.two_layers;
  }
  for (const Object& o : doc.objects) {
    r.vertices_after += o.positions.size();
    r.tex_coords_after += o.tex_coords.size();
  }
  if (progress) progress->update(1.0);
  if (report) *report = r;
  return Status::success();
}

namespace {

std::string objects(size_t n) {
  return std::to_string(n) + (n == 1 ? " object" : " objects");
}

std::string summary(const SplitOptions&, const SplitReport& r) {
  std::string s = std::to_string(r.vertices_before) + " -> " + std::to_string(r.vertices_after) +
                  " vertices, " + std::to_string(r.tex_coords_before) + " -> " +
                  std::to_string(r.tex_coords_after) + " texture vertices";
  if (r.two_layer_objects) s += ", " + objects(r.two_layer_objects) + " with two UV layers";
  if (r.objects_skipped) s += ", " + objects(r.objects_skipped) + " skipped (SKIN: Y)";
  return s;
}

} // namespace

const Filter& split_filter() {
  static const FilterBinding<SplitOptions, SplitReport> filter{
      {core_filters::kSplit, "Split into render vertices", FilterCategory::Remeshing,
       "Makes one vertex per distinct (position in every frame, normal, UV layer 0, UV layer 1) and "
       "writes the pre-split layout newer exporters use, which XVR loads without splitting: as many "
       "texture vertices as vertices, each TI: equal to its I:. An object using both UV layers gets "
       "layer 0 at TV[0..V) and layer 1 at TV[V..2V) (layer-1 TI: = I: + V), since one TV_List "
       "cannot hold both at the same index. Normals (from the normals filter) become one per vertex. "
       "Unused vertices are dropped; objects with SKIN: Y are skipped. The inverse is compact."},
      ParamTable<SplitOptions>().flag(
          core_filters::split::kUv, &SplitOptions::uv, "Split by UVs",
          "Split by the UV layers and write the pre-split texture layout; false "
          "splits by position and normal only and keeps TV_List and TI: as they are."),
      OutputTable<SplitReport>()
          .count("vertices_before", &SplitReport::vertices_before, "V_List entries before, all objects.")
          .count("vertices_after", &SplitReport::vertices_after, "V_List entries after.")
          .count("tex_coords_before", &SplitReport::tex_coords_before, "TV_List entries before.")
          .count("tex_coords_after", &SplitReport::tex_coords_after, "TV_List entries after.")
          .count("objects_split", &SplitReport::objects_split, "Objects whose vertices were rebuilt.")
          .count("objects_skipped", &SplitReport::objects_skipped, "Objects left alone: SKIN: Y.")
          .count("two_layer_objects", &SplitReport::two_layer_objects,
                 "Objects using both UV layers (TV_List twice as long as V_List)."),
      split,
      summary};
  return filter;
}

} // namespace aam::filters
