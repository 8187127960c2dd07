// compact — see compact.h for the contract. This file keeps the reasons.
//
// Why: `split` writes one vertex per distinct (position, normal, uv0, uv1)
// in the pre-split layout (TV_List as long as V_List, or twice as long with
// two layers; each TI: equal to its I:, or I: + V), which XVR loads without
// splitting but which repeats every position and texture vertex once per
// seam or smoothing break. compact is its inverse: AAM keeps positions,
// texture vertices and normals in separate lists with separate index
// streams, so each list can be made minimal on its own, and nothing about
// the rendered surface changes. It therefore merges only exact equality
// (the same rule as weld's default, without weld's triangle removal: a
// merge can give a triangle a repeated index, and compact leaves it so that
// it never changes the triangle count; weld drops those).
//
// The merging core is shared with weld (filters/common/merge.h over remap.h's
// vertex_classes / value_classes): classes by a flat hash table on the value
// bits (-0.0 as 0.0), the lowest-index used item of each class as its
// representative, one remap per list that merges and drops at once.
//
// note: vertices merge only if equal in every Full frame, so a document's
// animation is untouched; per-vertex colors must be equal too, since C_List
// has no index stream of its own. SKIN: Y objects keep their vertex list
// (their per-vertex weights are opaque lines).
#include "compact.h"

#include "common/merge.h"
#include "core_filters.h"

#include <string>

namespace aam::filters {

namespace {

void compact_object(Object& o, const CompactOptions& options, CompactReport& r) {
  r.vertices_before += o.positions.size();
  r.tex_coords_before += o.tex_coords.size();
  r.normals_before += o.normals.size();
  if (vertex_list_editable(o)) {
    const MergeCounts v = merge_equal_vertices(o);
    r.vertices_merged += v.merged;
    r.vertices_unused += v.unused;
  } else {
    ++r.objects_vertices_kept;
  }
  const MergeCounts t = merge_equal_tex_coords(o, true);
  r.tex_coords_merged += t.merged;
  r.tex_coords_unused += t.unused;
  if (options.normals) {
    const MergeCounts n = merge_equal_normals(o, true);
    r.normals_merged += n.merged;
    r.normals_unused += n.unused;
  }
  r.vertices_after += o.positions.size();
  r.tex_coords_after += o.tex_coords.size();
  r.normals_after += o.normals.size();
}

} // namespace

Status compact(Document& doc, const CompactOptions& options, CompactReport* report, Progress* progress) {
  const std::string problem = check_document(doc);
  if (!problem.empty()) return Status::invalid("compact: " + problem);
  CompactReport r;
  const size_t total = doc.vertex_count();
  size_t done = 0;
  Status status;
  for (Object& o : doc.objects) {
    if (progress && !progress->update(total ? double(done) / double(total) : 0.0)) {
      status = Status::cancelled("compact: cancelled");
      break;
    }
    done += o.positions.size();
    compact_object(o, options, r);
  }
  if (status.ok() && progress) progress->update(1.0);
  if (report) *report = r;
  return status;
}

namespace {

FilterInfo make_info() {
  FilterInfo info;
  info.id = std::string(kCompactName);
  info.name = "Compact vertex lists";
  info.description =
      "The inverse of split: merges vertices equal in every Full frame (and in their per-vertex color), "
      "equal texture vertices and equal normals, and drops those no triangle uses, so positions, "
      "texture vertices and normals are separate minimal lists again. Triangles are never added, "
      "dropped or reordered; only their indices change.";
  info.category = FilterCategory::Cleaning;

  ParamSpec normals;
  normals.name = "normals";
  normals.type = ParamType::Bool;
  normals.label = "Compact normals";
  normals.help = "Merge equal normals and drop unused ones as well.";
  normals.default_value = kCompactDefaults.normals;
  info.params.push_back(normals);
  return info;
}

class CompactFilter final : public Filter {
public:
  const FilterInfo& info() const override {
    static const FilterInfo info = make_info();
    return info;
  }

  FilterResult apply(Document& doc, const ParamSet& params, Progress& progress) const override {
    CompactOptions options;
    options.normals = params.get_bool("normals");
    CompactReport r;
    FilterResult result;
    result.status = compact(doc, options, &r, &progress);
    if (result.status.code == Status::Code::InvalidInput) return result;
    result.add("vertices_before", static_cast<int64_t>(r.vertices_before));
    result.add("vertices_after", static_cast<int64_t>(r.vertices_after));
    result.add("vertices_merged", static_cast<int64_t>(r.vertices_merged));
    result.add("vertices_unused", static_cast<int64_t>(r.vertices_unused));
    result.add("tex_coords_before", static_cast<int64_t>(r.tex_coords_before));
    result.add("tex_coords_after", static_cast<int64_t>(r.tex_coords_after));
    result.add("tex_coords_merged", static_cast<int64_t>(r.tex_coords_merged));
    result.add("tex_coords_unused", static_cast<int64_t>(r.tex_coords_unused));
    result.add("normals_before", static_cast<int64_t>(r.normals_before));
    result.add("normals_after", static_cast<int64_t>(r.normals_after));
    result.add("normals_merged", static_cast<int64_t>(r.normals_merged));
    result.add("normals_unused", static_cast<int64_t>(r.normals_unused));
    result.add("objects_vertices_kept", static_cast<int64_t>(r.objects_vertices_kept));
    result.summary = "vertices " + std::to_string(r.vertices_before) + " -> " +
                     std::to_string(r.vertices_after) + ", texture vertices " +
                     std::to_string(r.tex_coords_before) + " -> " + std::to_string(r.tex_coords_after) +
                     ", normals " + std::to_string(r.normals_before) + " -> " +
                     std::to_string(r.normals_after);
    if (r.objects_vertices_kept > 0)
      result.summary += "; vertex list kept in " + std::to_string(r.objects_vertices_kept) +
                        " object(s) (SKIN: Y or C_List)";
    return result;
  }
};

} // namespace

const Filter& compact_filter() {
  static const CompactFilter filter;
  return filter;
}

} // namespace aam::filters
