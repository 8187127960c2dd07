// simplify core — quadric edge collapse on plain arrays, with a
// meshoptimizer-like interface: render vertices (positions per frame and
// attributes), triangles, optional per-triangle smoothing masks and region
// ids. The `simplify` filter (filters/simplify.h) converts AAM objects to
// this and back; the benchmark times it on the same arrays meshoptimizer
// gets. The algorithm and its reasons are in simplify_core.cpp.
#pragma once

#include "quadric.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aam::filters::simplify_core {

/// The input: render vertices ("wedges") and triangles.
///
/// Vertices with equal positions in every frame (compared as numbers, so
/// 0.0 equals -0.0) are one topological vertex: its wedges are its distinct
/// attribute sets, as an exporter that splits vertices along UV seams writes
/// them. An edge is a feature line, which the simplifier keeps, when it is
/// an open border (one triangle), an attribute seam (the wedges of its two
/// triangles differ at either end), a smoothing border (the masks of its two
/// triangles share no bit, or one is 0 — but not two coplanar mask-0
/// triangles, flat-shaded alike) or a region border (different region
/// ids); an edge of more than two triangles locks its vertices.
struct CoreMesh {
  size_t vertex_count = 0;
  /// Frames of a Full animation (1 for a static mesh). Must be >= 1.
  size_t frame_count = 1;
  /// frame_count * vertex_count * 3 floats, frame after frame. Must be finite.
  const float* positions = nullptr;
  /// Floats per vertex, 0..kMaxAttributes (UVs: 2 per layer).
  size_t attribute_count = 0;
  /// vertex_count * attribute_count floats; can be null when attribute_count is 0.
  const float* attributes = nullptr;
  const uint32_t* indices = nullptr;
  /// Must be a multiple of 3; every index < vertex_count.
  size_t index_count = 0;
  /// One smoothing-group mask per triangle (3ds Max semantics); can be null (no smoothing borders).
  const uint32_t* face_smoothing = nullptr;
  /// One region id per triangle (group, material, object); can be null (one region).
  const uint32_t* face_region = nullptr;
  /// One component id per vertex; can be null (one component). Vertices of
  /// different components are never one topological vertex, even at equal
  /// positions: the filter simplifies the objects of a scene in one call
  /// (one error order for the whole scene) without joining them.
  const uint32_t* vertex_component = nullptr;
};

/// Progress callback: fraction done (0..1); return false to cancel.
using CoreProgress = bool (*)(void* context, double fraction);

struct CoreOptions {
  /// Stop when the mesh has at most this many triangles. 0: only the error stops.
  size_t target_triangles = 0;
  /// Skip every collapse whose error (CoreResult::error) exceeds this (a fraction of the
  /// diagonal below). 1 or more: no limit.
  double max_error = 1.0;
  /// Lock every vertex on an open border.
  bool lock_borders = false;
  /// attribute_count weights; can be null (all 1). Must be >= 0.
  const float* attribute_weights = nullptr;
  /// The length errors are measured against; 0 = the diagonal of the
  /// bounding box of every position of every frame.
  double diagonal = 0;
  CoreProgress progress = nullptr;
  void* progress_context = nullptr;
};

/// Counts of the classification, for reports and tests.
struct CoreStats {
  size_t topological_vertices = 0;
  size_t interior_vertices = 0;    ///< no feature edge: free to move
  size_t feature_vertices = 0;     ///< on a feature line (2 feature edges): moves along it
  size_t locked_vertices = 0;      ///< never move (corners of feature lines, non-manifold, locked borders)
  size_t degenerate_triangles = 0; ///< dropped at the start: two corners at one position
  size_t collapses = 0;
  size_t passes = 0;
  /// Feature edges by what makes them one (an edge can count under several):
  /// what keeps the mesh from its target when it stops early.
  size_t smoothing_edges = 0;    ///< between faces whose masks share no bit (not two flat faces)
  size_t region_edges = 0;       ///< between groups (sub-materials) or objects
  size_t seam_edges = 0;         ///< UV seams: the corners' attributes differ across the edge
  size_t border_edges = 0;       ///< open borders
  size_t non_manifold_edges = 0; ///< face sides on edges of three or more faces (their ends never move)
  /// The target was not reached and collapses were left that max_error
  /// refused: the error limit stopped it, not the feature lines.
  bool error_limited = false;
};

struct CoreResult {
  /// Triangles: 3 indices into the output vertices per triangle.
  std::vector<uint32_t> indices;
  /// Per output triangle, the input triangle it continues (its smoothing
  /// mask, region and corner order come from there).
  std::vector<uint32_t> face_source;
  size_t vertex_count = 0;
  /// Per output vertex, the input vertex it continues.
  std::vector<uint32_t> vertex_source;
  /// frame_count * vertex_count * 3: the input position, bit for bit, for
  /// vertices that did not move.
  std::vector<float> positions;
  /// vertex_count * attribute_count: the input values, bit for bit, for
  /// wedges whose attributes were not recomputed.
  std::vector<float> attributes;
  /// The largest error of a collapse done, as a fraction of the diagonal:
  /// the square root of its quadric error (planes plus weighted attributes)
  /// per unit of the area merged, which max_error limits. (The collapses
  /// are ordered by a related rank, see Cost in simplify_core.cpp.)
  double error = 0;
  /// The same for the plane quadrics alone: an estimate of the distance
  /// the surface moved (the RMS distance to the planes of the faces merged).
  double geometric_error = 0;
  double diagonal = 0;
  bool cancelled = false; ///< the progress callback asked to stop; the result is the mesh so far
  CoreStats stats;
};

/// Simplifies the mesh until the triangle target or the error limit is
/// reached, or no valid collapse is left.
/// Deterministic: the same input and options give the same output.
CoreResult simplify_mesh(const CoreMesh& mesh, const CoreOptions& options);

} // namespace aam::filters::simplify_core
