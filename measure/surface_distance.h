// aam_measure — how far apart two surfaces are: Hausdorff, mean and RMS
// surface distance between two triangle soups, in both directions.
//
// The measure `aamopt compare`, the simplification tests and the benchmarks
// use. CGAL's polygon-mesh-processing and AABB trees do the geometry behind
// this plain interface (no CGAL type here), in one translation unit
// (surface_distance.cpp), because CGAL's Hausdorff code takes about 40 s and
// 1.5 GB to compile.
#pragma once

#include <aam/diagnostics.h>
#include <aam/document.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aam::measure {

/// Triangles as a vertex list and an index list, three indices per triangle.
///
/// Anything goes: non-manifold edges and vertices, repeated, overlapping,
/// disconnected and inconsistently oriented triangles (AAM files have all of
/// these), unused vertices. The Hausdorff distance depends only on the
/// point set of the triangles; mean and RMS weigh each triangle by its area,
/// so a triangle listed twice counts twice.
struct TriangleSoup {
  std::vector<Vec3> positions;
  std::vector<uint32_t> indices; ///< 3 per triangle; must be below positions.size()

  size_t triangle_count() const { return indices.size() / 3; }
};

/// Frame 0 of every object of `doc` as one soup, the objects' positions as
/// stored (no TM: the objects of a character stay in their local frames, as
/// `aamopt info` reports their boxes), every group's triangles.
/// Cost: one copy of the positions and indices.
TriangleSoup soup_from_document(const Document& doc);

/// Default of DistanceOptions::samples.
inline constexpr size_t kDefaultSamples = 200000;
/// Default of DistanceOptions::hausdorff_error.
inline constexpr double kDefaultHausdorffError = 1e-5;

/// The defaults of a measure made beside other work (`optimize --compare`,
/// one per LOD level): CGAL's bounded Hausdorff search costs far more with a
/// tight bound on meshes of a few hundred thousand triangles, so these bound
/// the cost, within 0.1 % of the diagonal and 20,000 quadrature points.
inline constexpr size_t kQuickSamples = 20000;
inline constexpr double kQuickHausdorffError = 1e-3;

struct DistanceOptions {
  /// About how many quadrature points each surface gets for the mean and
  /// RMS (see surface_distance); every triangle gets at least one, so a
  /// surface with more triangles gets that many. More points, smaller error
  /// bounds. Must be at least 1. Default: kDefaultSamples.
  size_t samples = kDefaultSamples;
  /// How far the Hausdorff distances may be from the true ones, as a
  /// fraction of A's bounding-box diagonal (CGAL's bounded-error
  /// Hausdorff). Must be > 0. Default: kDefaultHausdorffError (1e-5).
  double hausdorff_error = kDefaultHausdorffError;
  /// Measure the two directions on two threads at once (the results do not
  /// depend on it). Default: true.
  bool parallel = true;
  /// The length the fractions and hausdorff_error refer to. 0 (default): the
  /// diagonal of A's box (SurfaceStats::diagonal). The commands pass A's
  /// document_diagonal (aam/queries.h), the one diagonal every percentage
  /// and fraction in aamopt refers to.
  double diagonal = 0;
};

/// Distances from every point of one surface to the other surface.
struct DirectedDistance {
  double hausdorff = 0;        ///< the largest distance (within SurfaceDistance::hausdorff_error_bound)
  double mean = 0;             ///< area-weighted mean distance
  double rms = 0;              ///< area-weighted root mean square distance
  size_t sample_count = 0;     ///< quadrature points used for mean and rms
  double mean_error_bound = 0; ///< |mean - the true mean| <= this (see surface_distance)
  double rms_error_bound = 0;  ///< |rms - the true RMS| <= this
  /// The largest distance at a quadrature point: found independently of
  /// `hausdorff`, a lower bound of the true one-sided Hausdorff distance.
  double sampled_max = 0;
};

struct Distances {
  double hausdorff = 0, mean = 0, rms = 0;
};

/// What one surface is: counts, area, box.
struct SurfaceStats {
  size_t triangle_count = 0;   ///< every triangle of the soup
  size_t degenerate_count = 0; ///< of those, with exactly collinear corners (no area): left out
  double area = 0;             ///< total area of the others
  Vec3 box_min{}, box_max{};   ///< box of the positions the triangles use (all 0 without triangles)
  double diagonal = 0;         ///< length of that box's diagonal
};

struct SurfaceDistance {
  DirectedDistance a_to_b; ///< from every point of A to B
  DirectedDistance b_to_a; ///< from every point of B to A
  /// The larger of the two directions, per measure: the symmetric
  /// Hausdorff distance, and the mean and RMS of the worse direction.
  Distances symmetric;
  SurfaceStats a, b;
  /// The unit of fraction(): DistanceOptions::diagonal, or A's box diagonal
  /// (a.diagonal).
  double diagonal = 0;
  /// The bound on each Hausdorff value's error: hausdorff_error * diagonal.
  double hausdorff_error_bound = 0;

  /// `d` with every value divided by `diagonal` (0 when the diagonal is 0).
  Distances fraction(const Distances& d) const;
  /// The measures of one direction alone.
  static Distances of(const DirectedDistance& d) { return {d.hausdorff, d.mean, d.rms}; }
};

struct DistanceResult {
  /// Invalid when exactly one of the soups has no triangle with an area
  /// (the other surface is at no finite distance from nothing), when an
  /// index is out of range or a position is not finite, or when the
  /// options are out of range. Two soups without area are at distance 0.
  Status status;
  SurfaceDistance distance;
};

/// Measures how far soups `a` and `b` are apart, in both directions.
///
/// Triangles with exactly collinear corners (repeated indices included) have
/// no area and are left out of both surfaces (counted in
/// SurfaceStats::degenerate_count).
///
/// Hausdorff: CGAL's bounded_error_Hausdorff_distance from each surface to
/// the other (Sequential_tag), on surface meshes made from the soups with
/// three vertices of their own per triangle, so no soup is ever rejected as
/// non-manifold; the value is within hausdorff_error_bound of the true
/// one-sided Hausdorff distance. Triangles present in both surfaces with the
/// same corners are recognised exactly and skipped (CGAL's match_faces).
///
/// Mean and RMS: a midpoint rule over the surface. Each triangle with area
/// is cut into m * m congruent sub-triangles, m = max(1, round(sqrt(samples
/// * area / total area))); each sub-triangle's centroid is a quadrature
/// point with weight area / m^2, and its distance to the other surface comes
/// from an AABB-tree closest-point query (0 without a query when the other
/// surface has a triangle with the same corners). The distance function is
/// 1-Lipschitz, so the mean's error is at most the weighted mean of the
/// sub-triangles' circumradii about their centroids (mean_error_bound), and
/// the RMS's at most their weighted RMS (rms_error_bound, Minkowski's
/// inequality). No randomness anywhere: the same soups and options give the
/// same numbers, bit for bit, on every run.
///
/// Cost: O((F + samples) log F) queries per direction after building the
/// trees, plus CGAL's Hausdorff refinement, which dominates: measured on the
/// Stanford bunny (69k triangles) against a 6.9k-triangle simplification,
/// 0.6 s from the fine mesh to the coarse one, 2.6 s back, about 4 s in all
/// with the defaults; more when the surfaces are close everywhere (a 50 %
/// simplification: about 10 s). Memory: a few hundred bytes per triangle.
/// Thread safety: nothing shared; calls on different soups may run in
/// parallel.
DistanceResult surface_distance(const TriangleSoup& a, const TriangleSoup& b,
                                const DistanceOptions& options = {});

} // namespace aam::measure
