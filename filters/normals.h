// normals — per-corner render normals from 3ds Max smoothing groups (or a
// crease angle), into Object::normals and Group::normal_indices.
#pragma once

#include <aam/filter.h>

#include <cstddef>
#include <cstdint>

namespace aam::filters {

/// How the faces averaged at a corner are weighted.
enum class NormalWeighting : uint8_t {
  Angle, ///< by the face's angle at that corner (3ds Max, and independent of how a surface is triangulated)
  Area,  ///< by the face's area
};

struct NormalsOptions {
  /// Weight of each face in the average. Default: Angle.
  NormalWeighting weighting = NormalWeighting::Angle;
  /// Used only when the document's smoothing groups are off (no
  /// `GEOMETRY SmGEnabled`): at a corner, the faces at that position whose
  /// normals are within this angle of the corner's face normal are averaged.
  /// Degrees, 0..180 (180 smooths everything). Default: 45.
  double crease_angle = 45.0;
};

inline constexpr NormalsOptions kNormalsDefaults{};

struct NormalsReport {
  size_t objects = 0;              ///< objects given normals (every object)
  size_t corners = 0;              ///< corners given a normal: 3 per triangle
  size_t normals = 0;              ///< entries in all Object::normals after the run
  size_t degenerate_triangles = 0; ///< zero-area triangles (they got a neighbour's normal, see below)
  bool smoothing_groups = true;    ///< true: smoothing groups decided; false: the crease angle did
};

/// Computes the normals of frame 0 of every object: replaces Object::normals
/// and gives every group normal_indices (one entry per triangle). Returns
/// success; InvalidInput for a crease angle outside 0..180 and Cancelled
/// (the document then is unchanged either way).
///
/// With `doc.smoothing_groups_enabled` (3ds Max semantics, AAM.md): at a
/// corner, the face averages the faces at the same position whose smoothing
/// masks share a bit with its own mask, and only those: the rule is not
/// transitive (masks 1, 1|2, 2 around a vertex: the 1 face averages itself
/// and the 1|2 face, the 2 face itself and the 1|2 face, the 1|2 face all
/// three). A face with mask 0 is flat. Without it, the crease angle decides.
/// Vertices at the same position (exactly equal coordinates) count as one,
/// so files pre-split along UV seams still smooth across them.
///
/// Normals are shared: corners at the same position with the same normal
/// (bit for bit) use one entry, and an entry is never used at two
/// positions. The order of the entries is deterministic (flat corners'
/// first, in corner order, then the others position by position).
///
/// A degenerate triangle (zero area: a repeated index, coincident or
/// collinear corners) has no normal and adds nothing to its neighbours.
/// Each of its corners takes the normal its smoothing set gives there (the
/// faces at that position sharing a bit with its mask: what a
/// non-degenerate face with that mask gets, so split makes no extra vertex
/// for it), or +Z (0, 0, 1) when that set has no non-degenerate face (mask
/// 0, or no neighbour sharing a bit). In crease-angle mode, where it has no
/// normal to compare, it takes the average of every non-degenerate face at
/// that position, or +Z. Faces whose normals cancel at a position (a
/// double-sided surface in one smoothing group, its two sides sharing
/// positions) leave no direction: each such corner takes its own face's
/// normal. Every normal is unit length.
///
/// Characters: positions are used in their local frame, as stored. Full
/// animation: normals are those of frame 0 (later frames are not lit by
/// them); vertices and triangles are not changed.
///
/// `report` and `progress` can be null. Must: check_document(doc) is empty.
/// Cost: linear in corners: on make_large_mesh(1'000'000, 1), one core, about
/// 55 ms of computing and 75 to 100 ms with the page faults of its memory
/// in the project's VM (see normals.cpp); about 50 bytes of scratch per
/// vertex and 8 per corner, plus 24 per corner at positions where masks mix.
/// A position shared by d faces with k distinct masks costs d * k; in
/// crease-angle mode d * d (about 2.5x the time in all).
Status normals(Document& doc, const NormalsOptions& options, NormalsReport* report = nullptr,
               Progress* progress = nullptr);

} // namespace aam::filters
