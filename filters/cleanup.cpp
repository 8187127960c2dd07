// cleanup — see cleanup.h for the contract. This file keeps the reasons.
//
// Why these rules:
// - Exporters leave groups without triangles (a sub-material assigned to no
//   face), helper objects without geometry, duplicated materials (one per
//   object that used "the same" material) and multi-materials with
//   sub-materials no face uses. Each costs XVR a draw call, a state change
//   or a texture load for nothing.
// - An object without triangles draws nothing, but it can still be a node
//   of the scene graph: a bone (Piv:/TM:, tracks), a parent of others, an
//   attachment point an application finds by its UserProp. Only an object
//   that is none of these is removed. SKIN: Y weights and avatar data are
//   kept as opaque lines and may name objects by number, so documents that
//   hold them keep every object.
// - Object ids: every exporter writes Obj: 0..n-1 in file order and a loader
//   may use the id as an index into its NObj-sized array, so gaps left by a
//   removal could make it read past the end; renumbering keeps the
//   exporters' invariant and Par: references are remapped, so the hierarchy
//   is unchanged. Ids that were not 0..n-1 to begin with are a layout we do
//   not know the reason for, so they are kept.
// - Material identity ignores names by default: XVR renders colors,
//   transparency, shininess and textures, never names; a name is a label
//   from the modelling tool. Everything else the writer writes must be equal
//   (including fields XVR ignores, like Fi:, and opaque lines we cannot
//   interpret), so a merge never loses information about the rendering.
// - Sub-materials are pruned before the top-level materials are merged: two
//   multi-materials that differ only in sub-materials nobody selects become
//   identical after pruning and then merge. Group ids become plain indices
//   into the pruned list, which also removes the wrapping (id mod NSubs)
//   some files rely on.
// - A multi-material none of whose sub-materials is selected (its objects
//   have no triangles, or only negative group ids) keeps them all: with
//   NSubs 0 the material itself would render instead of no material.
#include "cleanup.h"

#include "core_filters.h"

#include <aam/core_filter_names.h>
#include <aam/filter_binding.h>

#include <string>
#include <vector>

namespace aam::filters {

namespace {

constexpr size_t kNoMaterial = SIZE_MAX;

template <class T> bool same_optional(const std::optional<T>& a, const std::optional<T>& b) {
  return a.has_value() == b.has_value() && (!a || *a == *b);
}

bool same_color(const std::optional<Color>& a, const std::optional<Color>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || (a->r == b->r && a->g == b->g && a->b == b->b);
}

bool same_extras(const std::vector<ExtraLine>& a, const std::vector<ExtraLine>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].after != b[i].after || a[i].text != b[i].text) return false;
  return true;
}

bool same_slot(const TextureSlot& a, const TextureSlot& b) {
  if (a.flag != b.flag) return false;
  if (a.flag != Flag::Yes) return true;
  const Texture &x = a.texture, &y = b.texture;
  return same_optional(x.file, y.file) && same_optional(x.filtering, y.filtering) &&
         same_optional(x.channel, y.channel) && same_optional(x.intensity, y.intensity) &&
         same_optional(x.u_angle, y.u_angle) && same_optional(x.v_angle, y.v_angle) &&
         same_optional(x.w_angle, y.w_angle) && same_optional(x.u_offset, y.u_offset) &&
         same_optional(x.v_offset, y.v_offset) && same_optional(x.u_tiling, y.u_tiling) &&
         same_optional(x.v_tiling, y.v_tiling) && same_extras(x.extras, y.extras);
}

/// The identity of cleanup.h: every written field but the number (and the
/// name unless match_names).
bool same_material(const Material& a, const Material& b, bool match_names) {
  if (match_names && !same_optional(a.name, b.name)) return false;
  if (!same_optional(a.class_name, b.class_name) || !same_color(a.ambient, b.ambient) ||
      !same_color(a.diffuse, b.diffuse) || !same_color(a.specular, b.specular) ||
      !same_optional(a.transparency, b.transparency) || !same_optional(a.shininess, b.shininess) ||
      !same_optional(a.wire_size, b.wire_size) || !same_optional(a.shading, b.shading) ||
      !same_slot(a.primary, b.primary) || !same_slot(a.secondary, b.secondary) ||
      !same_extras(a.extras, b.extras))
    return false;
  if (a.sub_materials.has_value() != b.sub_materials.has_value()) return false;
  if (!a.sub_materials) return true;
  if (a.sub_materials->size() != b.sub_materials->size()) return false;
  for (size_t i = 0; i < a.sub_materials->size(); ++i)
    if (!same_material((*a.sub_materials)[i], (*b.sub_materials)[i], match_names)) return false;
  return true;
}

bool has_user_data(const Object& o) {
  return o.user_prop && !o.user_prop->empty() && *o.user_prop != "(null)";
}

/// Whether `o` holds nothing but (maybe) vertices: no triangle, no node data.
bool empty_object(const Object& o) {
  return o.triangle_count() == 0 && o.anim_ctrl != Flag::Yes && o.tracks.empty() && !o.pivot && !o.mirror &&
         !o.transform && o.skin.flag != Flag::Yes && !has_user_data(o) && o.extras.empty();
}

void remove_empty_groups(Document& doc, CleanupReport& r) {
  for (Object& o : doc.objects) {
    size_t out = 0;
    for (size_t g = 0; g < o.groups.size(); ++g) {
      if (o.groups[g].triangles.empty()) {
        ++r.groups_removed;
        continue;
      }
      if (out != g) o.groups[out] = std::move(o.groups[g]);
      ++out;
    }
    o.groups.resize(out);
  }
}

void remove_empty_objects(Document& doc, CleanupReport& r) {
  bool opaque_references = doc.header == Header::Avatar;
  for (const Object& o : doc.objects)
    opaque_references = opaque_references || o.skin.flag == Flag::Yes;

  const size_t n = doc.objects.size();
  bool sequential = true;
  for (size_t i = 0; i < n; ++i)
    sequential = sequential && doc.objects[i].id == static_cast<int32_t>(i);
  for (const Object& o : doc.objects)
    sequential = sequential && o.parent >= -1 && o.parent < static_cast<int32_t>(n);

  std::vector<char> keep(n, 1);
  if (!opaque_references) {
    // Removing a child can empty its parent: repeat until nothing changes.
    for (bool changed = true; changed;) {
      changed = false;
      for (size_t i = 0; i < n; ++i) {
        if (!keep[i] || !empty_object(doc.objects[i])) continue;
        bool parent = false;
        for (size_t j = 0; j < n && !parent; ++j)
          parent = keep[j] && j != i && doc.objects[j].parent == doc.objects[i].id;
        if (parent) continue;
        keep[i] = 0;
        changed = true;
      }
    }
  }
  std::vector<int32_t> new_id(n, -1);
  size_t out = 0;
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) new_id[i] = static_cast<int32_t>(out++);
  for (size_t i = 0; i < n; ++i)
    if (keep[i] && doc.objects[i].triangle_count() == 0) ++r.empty_objects_kept;
  r.objects_removed = n - out;
  if (out == n) return;

  std::vector<Object> kept;
  kept.reserve(out);
  for (size_t i = 0; i < n; ++i) {
    if (!keep[i]) continue;
    Object& o = doc.objects[i];
    if (sequential) {
      if (o.parent >= 0) o.parent = new_id[static_cast<size_t>(o.parent)];
      if (o.id != new_id[i]) ++r.object_ids_changed;
      o.id = new_id[i];
    }
    kept.push_back(std::move(o));
  }
  doc.objects = std::move(kept);
}

/// Index into doc.materials of the material an object's MatID names.
size_t material_index(const Document& doc, const Object& o) {
  const Material* m = find_material(doc, o.material_id);
  return m ? static_cast<size_t>(m - doc.materials.data()) : kNoMaterial;
}

/// Prunes and merges the sub-materials of one multi-material (index m) and
/// remaps the group ids of its objects.
void clean_sub_materials(Document& doc, size_t m, const std::vector<size_t>& object_material,
                         const CleanupOptions& options, CleanupReport& r) {
  Material& multi = doc.materials[m];
  std::vector<Material>& subs = *multi.sub_materials;
  const size_t k = subs.size();
  std::vector<char> used(k, 0);
  bool any_user = false;
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    if (object_material[i] != m) continue;
    any_user = true;
    for (const Group& g : doc.objects[i].groups)
      if (g.id >= 0) used[static_cast<size_t>(g.id) % k] = 1;
  }
  bool any_used = false;
  for (char u : used)
    any_used = any_used || u;
  if (!any_user || !any_used) return; // unused (dropped later, or kept whole), or nothing selected

  // Candidates: the used subs, or all of them when unused ones stay.
  std::vector<char> candidate(k);
  for (size_t s = 0; s < k; ++s)
    candidate[s] = used[s] || !options.remove_unused_materials;
  std::vector<size_t> canonical(k, kNoMaterial);
  for (size_t s = 0; s < k; ++s) {
    if (!candidate[s]) continue;
    canonical[s] = s;
    if (!options.merge_materials) continue;
    for (size_t t = 0; t < s; ++t)
      if (canonical[t] == t && same_material(subs[t], subs[s], options.match_names)) {
        canonical[s] = t;
        break;
      }
  }
  std::vector<size_t> new_index(k, kNoMaterial);
  size_t count = 0;
  for (size_t s = 0; s < k; ++s)
    if (canonical[s] == s) new_index[s] = count++;
  if (count == k) return; // nothing merged or dropped

  for (size_t s = 0; s < k; ++s) {
    if (canonical[s] == kNoMaterial)
      ++r.sub_materials_removed;
    else if (canonical[s] != s)
      ++r.sub_materials_merged;
  }
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    if (object_material[i] != m) continue;
    for (Group& g : doc.objects[i].groups) {
      if (g.id < 0) continue;
      const int32_t id = static_cast<int32_t>(new_index[canonical[static_cast<size_t>(g.id) % k]]);
      if (id != g.id) ++r.group_ids_changed;
      g.id = id;
    }
  }
  std::vector<Material> out;
  out.reserve(count);
  for (size_t s = 0; s < k; ++s) {
    if (canonical[s] != s) continue;
    out.push_back(std::move(subs[s]));
    out.back().id = static_cast<int32_t>(out.size() - 1);
  }
  subs = std::move(out);
}

void clean_materials(Document& doc, const CleanupOptions& options, CleanupReport& r) {
  const size_t nm = doc.materials.size();
  std::vector<size_t> object_material(doc.objects.size());
  for (size_t i = 0; i < doc.objects.size(); ++i)
    object_material[i] = material_index(doc, doc.objects[i]);

  if (options.merge_materials || options.remove_unused_materials)
    for (size_t m = 0; m < nm; ++m)
      if (doc.materials[m].is_multi() && !doc.materials[m].sub_materials->empty())
        clean_sub_materials(doc, m, object_material, options, r);

  std::vector<size_t> canonical(nm);
  for (size_t m = 0; m < nm; ++m) {
    canonical[m] = m;
    if (!options.merge_materials) continue;
    for (size_t t = 0; t < m; ++t)
      if (canonical[t] == t && same_material(doc.materials[t], doc.materials[m], options.match_names)) {
        canonical[m] = t;
        break;
      }
  }
  std::vector<char> used(nm, 0);
  for (size_t om : object_material)
    if (om != kNoMaterial) used[canonical[om]] = 1;
  std::vector<size_t> new_index(nm, kNoMaterial);
  size_t count = 0;
  for (size_t m = 0; m < nm; ++m) {
    if (canonical[m] != m) {
      ++r.materials_merged;
    } else if (!used[m] && options.remove_unused_materials) {
      ++r.materials_removed;
    } else {
      new_index[m] = count++;
    }
  }

  for (size_t i = 0; i < doc.objects.size(); ++i) {
    if (object_material[i] == kNoMaterial) continue;
    Object& o = doc.objects[i];
    const int32_t old_id = o.material_id;
    const int32_t id = static_cast<int32_t>(new_index[canonical[object_material[i]]]);
    if (id == old_id) continue;
    ++r.material_ids_changed;
    o.material_id = id;
    if (!doc.materials[object_material[i]].is_multi())
      for (Group& g : o.groups)
        if (g.id == old_id) {
          g.id = id;
          ++r.group_ids_changed;
        }
  }
  std::vector<Material> out;
  out.reserve(count);
  for (size_t m = 0; m < nm; ++m) {
    if (new_index[m] == kNoMaterial) continue;
    out.push_back(std::move(doc.materials[m]));
    out.back().id = static_cast<int32_t>(out.size() - 1);
  }
  doc.materials = std::move(out);
}

} // namespace

Status cleanup(Document& doc, const CleanupOptions& options, CleanupReport* report, Progress* progress) {
  const std::string problem = check_document(doc);
  if (!problem.empty()) return Status::invalid("cleanup: " + problem);
  if (progress && !progress->update(0.0)) return Status::cancelled("cleanup: cancelled");
  CleanupReport r;
  if (options.remove_empty_groups) remove_empty_groups(doc, r);
  if (options.remove_empty_objects) remove_empty_objects(doc, r);
  clean_materials(doc, options, r);
  if (progress) progress->update(1.0);
  if (report) *report = r;
  return Status::success();
}

namespace {

std::string summary(const CleanupOptions&, const CleanupReport& r) {
  std::string s = "removed " + std::to_string(r.groups_removed) + " empty groups and " +
                  std::to_string(r.objects_removed) +
                  " empty objects; materials: " + std::to_string(r.materials_merged) + " merged, " +
                  std::to_string(r.materials_removed) +
                  " unused removed; sub-materials: " + std::to_string(r.sub_materials_merged) + " merged, " +
                  std::to_string(r.sub_materials_removed) + " unused removed";
  if (r.empty_objects_kept > 0)
    s += "; kept " + std::to_string(r.empty_objects_kept) + " object(s) without triangles";
  return s;
}

} // namespace

const Filter& cleanup_filter() {
  static const FilterBinding<CleanupOptions, CleanupReport> filter{
      {core_filters::kCleanup, "Clean up groups, objects and materials", FilterCategory::Cleaning,
       "Removes groups without triangles and objects without triangles that are no parent, bone, "
       "animated node or holder of other data; merges materials equal in every rendering field (names "
       "ignored unless match_names) and identical sub-materials of a multi-material; drops materials no "
       "object uses and sub-materials no group selects (group id mod NSubs, as XVR does), renumbering "
       "Mat#, MatID, group ids and, when they were 0..n-1, object ids with their Par: references. "
       "Triangles and texture blocks of used materials are never touched."},
      ParamTable<CleanupOptions>()
          .flag("remove_empty_groups", &CleanupOptions::remove_empty_groups, "Remove empty groups",
                "Remove groups without triangles.")
          .flag("remove_empty_objects", &CleanupOptions::remove_empty_objects, "Remove empty objects",
                "Remove objects without triangles that hold nothing else (no children, animation, pivot, "
                "transform, skin or user properties).")
          .flag("merge_materials", &CleanupOptions::merge_materials, "Merge identical materials",
                "Merge materials, and sub-materials of one multi-material, that are equal in every field but "
                "their number.")
          .flag("match_names", &CleanupOptions::match_names, "Names must match",
                "Merge materials only if their names are equal too (XVR ignores names).")
          .flag("remove_unused_materials", &CleanupOptions::remove_unused_materials,
                "Remove unused materials",
                "Drop materials no object uses and sub-materials no group selects."),
      OutputTable<CleanupReport>()
          .count("groups_removed", &CleanupReport::groups_removed, "Groups without triangles removed.")
          .count("objects_removed", &CleanupReport::objects_removed, "Empty objects removed.")
          .count("empty_objects_kept", &CleanupReport::empty_objects_kept,
                 "Objects without triangles kept (a parent, animation, character data, ...).")
          .count("materials_merged", &CleanupReport::materials_merged,
                 "Top-level materials dropped as identical to an earlier one.")
          .count("materials_removed", &CleanupReport::materials_removed,
                 "Top-level materials no object used.")
          .count("sub_materials_merged", &CleanupReport::sub_materials_merged,
                 "Sub-materials dropped as identical to another of the same multi-material.")
          .count("sub_materials_removed", &CleanupReport::sub_materials_removed,
                 "Sub-materials no group selected.")
          .count("material_ids_changed", &CleanupReport::material_ids_changed, "Objects whose MatID changed.")
          .count("group_ids_changed", &CleanupReport::group_ids_changed, "Groups whose NEWGROUP id changed.")
          .count("object_ids_changed", &CleanupReport::object_ids_changed,
                 "Objects whose Obj: id changed (Par: follows)."),
      cleanup,
      summary};
  return filter;
}

} // namespace aam::filters
