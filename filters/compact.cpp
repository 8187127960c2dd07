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

#include <aam/core_filter_names.h>
#include <aam/filter_binding.h>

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

std::string summary(const CompactOptions&, const CompactReport& r) {
  std::string s = "vertices " + std::to_string(r.vertices_before) + " -> " +
                  std::to_string(r.vertices_after) + ", texture vertices " +
                  std::to_string(r.tex_coords_before) + " -> " + std::to_string(r.tex_coords_after) +
                  ", normals " + std::to_string(r.normals_before) + " -> " + std::to_string(r.normals_after);
  if (r.objects_vertices_kept > 0)
    s +=
        "; vertex list kept in " + std::to_string(r.objects_vertices_kept) + " object(s) (SKIN: Y or C_List)";
  return s;
}

} // namespace

const Filter& compact_filter() {
  static const FilterBinding<CompactOptions, CompactReport> filter{
      {core_filters::kCompact, "Compact vertex lists", FilterCategory::Cleaning,
       "The inverse of split: merges vertices equal in every Full frame (and in their per-vertex color), "
       "equal texture vertices and equal normals, and drops those no triangle uses, so positions, "
       "texture vertices and normals are separate minimal lists again. Triangles are never added, "
       "dropped or reordered; only their indices change."},
      ParamTable<CompactOptions>().flag("normals", &CompactOptions::normals, "Compact normals",
                                        "Merge equal normals and drop unused ones as well."),
      OutputTable<CompactReport>()
          .count("vertices_before", &CompactReport::vertices_before, "V_List entries before, all objects.")
          .count("vertices_after", &CompactReport::vertices_after, "V_List entries after.")
          .count("vertices_merged", &CompactReport::vertices_merged, "Vertices equal to an earlier used one.")
          .count("vertices_unused", &CompactReport::vertices_unused, "Vertices no triangle uses, dropped.")
          .count("tex_coords_before", &CompactReport::tex_coords_before, "TV_List entries before.")
          .count("tex_coords_after", &CompactReport::tex_coords_after, "TV_List entries after.")
          .count("tex_coords_merged", &CompactReport::tex_coords_merged,
                 "Texture vertices equal to an earlier one.")
          .count("tex_coords_unused", &CompactReport::tex_coords_unused, "Texture vertices no triangle uses.")
          .count("normals_before", &CompactReport::normals_before, "Normals before.")
          .count("normals_after", &CompactReport::normals_after, "Normals after.")
          .count("normals_merged", &CompactReport::normals_merged, "Normals equal to an earlier one.")
          .count("normals_unused", &CompactReport::normals_unused, "Normals no triangle uses.")
          .count("objects_vertices_kept", &CompactReport::objects_vertices_kept,
                 "Objects whose vertex list was kept (SKIN: Y, or a C_List not one color per vertex)."),
      compact,
      summary};
  return filter;
}

} // namespace aam::filters
