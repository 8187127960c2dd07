// bake/chart_param — the CGAL part of the atlas, behind a plain interface:
// one chart's free-boundary parameterization (CGAL's
// Surface_mesh_parameterization: LSCM or ARAP, with the MVC post-processor
// for fold-overs) and an exact 2D orientation predicate. Internal to
// filters/bake/atlas.cpp; CGAL is included by chart_param.cpp only (a
// translation unit with it costs about 40 s to compile).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace aam::filters::baker::detail {

/// One chart as an indexed triangle mesh: connected, consistently oriented,
/// every edge used by at most two triangles (in opposite directions) and the
/// triangles around each point forming one fan (atlas.cpp duplicates the
/// points where a chart touches itself at a vertex), with at least one
/// border. Points are in world units.
struct ChartMesh {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<uint32_t, 3>> triangles;
};

enum class ParamMethod : uint8_t {
  Lscm, ///< least-squares conformal maps, two pinned vertices (one sparse solve)
  Arap, ///< as-rigid-as-possible (local/global iterations from an LSCM start)
};

enum class ParamOutcome : uint8_t {
  Ok,            ///< the method's result, every triangle positively oriented
  PostProcessed, ///< it had fold-overs; the MVC post-processor's result
  NotBuilt,      ///< CGAL's Surface_mesh refused a triangle (not a manifold)
  Failed,        ///< the method failed (no border, solver), or folds remain
};

struct ParamResult {
  ParamOutcome outcome = ParamOutcome::Failed;
  /// Per point of the chart (when Ok or PostProcessed): finite, in the
  /// method's units (arbitrary scale); every triangle has positive signed
  /// area, computed in double.
  std::vector<std::array<double, 2>> uv;
};

/// Parameterizes `mesh` with `method`, pinning nothing but what the method
/// needs, on the longest border loop. Deterministic (single-threaded).
ParamResult parameterize_chart(const ChartMesh& mesh, ParamMethod method);

/// The exact sign of the orientation of (a, b, c): +1 counter-clockwise,
/// -1 clockwise, 0 collinear (CGAL's filtered exact predicate on doubles).
int orientation(double ax, double ay, double bx, double by, double cx, double cy);

} // namespace aam::filters::baker::detail
