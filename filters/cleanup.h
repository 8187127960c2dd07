// cleanup — remove empty groups and objects, merge identical materials, drop
// unused materials and sub-materials.
#pragma once

#include <aam/filter.h>

#include <cstddef>

namespace aam::filters {

struct CleanupOptions {
  /// Remove groups without triangles. Default: true.
  bool remove_empty_groups = true;
  /// Remove empty objects (see cleanup() for exactly which). Default: true.
  bool remove_empty_objects = true;
  /// Merge identical materials, and identical sub-materials of one
  /// multi-material, remapping MatIDs and group ids. Default: true.
  bool merge_materials = true;
  /// Materials merge only if their `Name:` lines are equal too (those of
  /// their sub-materials as well). XVR does not render names, so by default
  /// they do not matter (the first material's name is kept); set this when
  /// an application looks materials up by name. Default: false.
  bool match_names = false;
  /// Drop materials no object uses and sub-materials no group selects.
  /// Default: true.
  bool remove_unused_materials = true;
};

inline constexpr CleanupOptions kCleanupDefaults{};

/// What a run did.
struct CleanupReport {
  size_t groups_removed = 0;
  size_t objects_removed = 0;
  size_t empty_objects_kept = 0; ///< objects without triangles kept (parent, animation, character data, ...)
  size_t materials_merged = 0;   ///< top-level materials dropped as identical to an earlier one
  size_t materials_removed = 0;  ///< top-level materials no object used
  size_t sub_materials_merged =
      0; ///< sub-materials dropped as identical to another of the same multi-material
  size_t sub_materials_removed = 0; ///< sub-materials no group selected
  size_t material_ids_changed = 0;  ///< objects whose MatID changed
  size_t group_ids_changed = 0;     ///< groups whose NEWGROUP id changed
  size_t object_ids_changed = 0;    ///< objects whose Obj: id changed (Par: follows)
};

/// Cleans `doc` in place; fills `report` if given. No triangle is added,
/// dropped or changed, and each keeps the (sub-)material it renders with.
///
/// Empty groups: groups with no triangle.
///
/// Empty objects: an object is removed when it has no triangle and holds
/// nothing else a scene or character needs: no Anim_Ctrl: Y or track, no
/// Piv:, Mir: or TM:, no SKIN: Y, no UserProp other than "(null)" or empty,
/// no opaque (unknown) lines, and no remaining object names it in Par:
/// (removing a child may make its parent empty in turn). Its vertices do not
/// matter: without triangles nothing is drawn. No object is removed from a
/// document with SKIN: Y data or an AAM_AVATAR header: that opaque data may
/// name objects by number. After removals, object ids are renumbered
/// 0..n-1 in file order when they were exactly 0..n-1 before (every exporter
/// writes them so, and a loader may index its object array by them), with
/// every Par: remapped; otherwise ids are kept as they were.
///
/// Identical materials: every field the writer writes is equal (colors,
/// transparency, shininess, WS:, shading, class, both texture slots with
/// every texture field, opaque lines, and sub-materials recursively, in
/// order), except the Mat#/Sub numbers and, unless match_names, the names.
/// Numbers compare as values (0.0 equals -0.0). The first of equal materials
/// stays.
///
/// Used: a top-level material is used when a remaining object's MatID names
/// it. A sub-material of a multi-material is used when a group with id g >=
/// 0 of an object using that multi-material selects it, g mod NSubs (XVR's
/// rule, so wrapped ids count). Nested multi-materials are kept whole below
/// the first level (the selection rule for deeper levels is not known). A
/// multi-material none of whose sub-materials is selected keeps them all.
///
/// Renumbering: materials are numbered Mat# 0..n-1 in order and every MatID
/// follows; the sub-materials of a changed multi-material are numbered Sub
/// 0..k-1 and every group id of its objects becomes the new index of the
/// sub-material it selected (so no id wraps any more); groups of an object
/// with a plain material whose id equalled its old MatID (the exporters'
/// convention) get the new MatID. Negative group ids are left alone. Texture
/// blocks are never touched: a kept material keeps all of its own, and a
/// merged one had identical blocks.
///
/// Returns InvalidInput (document unchanged) for a document check_document
/// rejects; Cancelled (document unchanged) when `progress` asks before the
/// start.
///
/// Cost: linear in objects and groups; material merging compares each
/// material with the kept ones before it (quadratic in the material count,
/// which is small in practice). Deterministic.
///
/// report can be null.
/// progress can be null.
Status cleanup(Document& doc, const CleanupOptions& options, CleanupReport* report = nullptr,
               Progress* progress = nullptr);

} // namespace aam::filters
