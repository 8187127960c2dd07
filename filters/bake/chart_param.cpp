// The CGAL part of the atlas (see chart_param.h): one chart's
// parameterization, and the exact orientation predicate.
//
// Why these methods: the lightmap needs one texel density everywhere, so a
// fixed-border method (Tutte, discrete conformal or authalic with the border
// on a circle or square) is out: it squeezes the chart into the border's
// shape. LSCM and ARAP leave the border free. LSCM is one sparse
// least-squares solve; ARAP starts from it and iterates local rotations and
// a global solve (slower, less area distortion on curved charts). Both can
// fold on a chart that is far from developable; the MVC post-processor
// (Kami et al. 2005) then re-solves inside the convex hull of the border,
// which gives an embedding when the border itself does not cross.
#include "chart_param.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/ARAP_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/MVC_post_processor_3.h>
#include <CGAL/Surface_mesh_parameterization/Two_vertices_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <cmath>

namespace aam::filters::baker::detail {

namespace {

using K = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using VD = Mesh::Vertex_index;
using HD = Mesh::Halfedge_index;
using FD = Mesh::Face_index;
namespace SMP = CGAL::Surface_mesh_parameterization;

/// The border halfedge of the longest border loop (by length; the first
/// such loop in halfedge order on ties), or a null halfedge.
HD longest_border(const Mesh& mesh) {
  HD best = Mesh::null_halfedge();
  double best_length = -1;
  std::vector<char> seen(mesh.number_of_halfedges(), 0);
  for (HD h : mesh.halfedges()) {
    if (!mesh.is_border(h) || seen[h.idx()]) continue;
    double length = 0;
    HD g = h;
    do {
      seen[g.idx()] = 1;
      length += std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(g)), mesh.point(mesh.target(g))));
      g = mesh.next(g);
    } while (g != h);
    if (length > best_length) {
      best_length = length;
      best = h;
    }
  }
  return best;
}

/// Whether every triangle is positively oriented in `uv`, after mirroring
/// the whole map (u -> -u) when most are negative (a mirrored chart is as
/// good as any). false also for a non-finite coordinate.
template <class UvMap> bool orient_all_positive(const Mesh& mesh, UvMap& uv) {
  size_t positive = 0, negative = 0, other = 0;
  for (VD v : mesh.vertices())
    if (!std::isfinite(uv[v].x()) || !std::isfinite(uv[v].y())) return false;
  for (FD f : mesh.faces()) {
    HD h = mesh.halfedge(f);
    const K::Point_2 a = uv[mesh.source(h)], b = uv[mesh.target(h)], c = uv[mesh.target(mesh.next(h))];
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (det > 0)
      ++positive;
    else if (det < 0)
      ++negative;
    else
      ++other;
  }
  if (negative > positive) {
    for (VD v : mesh.vertices())
      uv[v] = K::Point_2(-uv[v].x(), uv[v].y());
    std::swap(positive, negative);
  }
  return negative == 0 && other == 0;
}

} // namespace

ParamResult parameterize_chart(const ChartMesh& in, ParamMethod method) {
  ParamResult result;
  Mesh mesh;
  mesh.reserve(in.points.size(), in.triangles.size() * 3 / 2 + 3, in.triangles.size());
  for (const auto& p : in.points)
    mesh.add_vertex(K::Point_3(p[0], p[1], p[2]));
  for (const auto& t : in.triangles) {
    if (mesh.add_face(VD(t[0]), VD(t[1]), VD(t[2])) == Mesh::null_face()) {
      result.outcome = ParamOutcome::NotBuilt;
      return result;
    }
  }
  const HD border = longest_border(mesh);
  if (border == Mesh::null_halfedge()) return result; // closed: no free border to start from

  auto uvmap = mesh.add_property_map<VD, K::Point_2>("v:uv", K::Point_2(0, 0)).first;
  SMP::Error_code error = SMP::ERROR_WRONG_PARAMETER;
  if (method == ParamMethod::Lscm) {
    error = SMP::parameterize(mesh, SMP::LSCM_parameterizer_3<Mesh>(), border, uvmap);
  } else {
    // note: ARAP post-processes fold-overs with MVC itself.
    error = SMP::parameterize(mesh, SMP::ARAP_parameterizer_3<Mesh>(), border, uvmap);
  }
  if (error != SMP::OK) return result;
  result.outcome = ParamOutcome::Ok;
  if (!orient_all_positive(mesh, uvmap)) {
    for (VD v : mesh.vertices())
      if (!std::isfinite(uvmap[v].x()) || !std::isfinite(uvmap[v].y())) {
        result.outcome = ParamOutcome::Failed;
        return result;
      }
    SMP::MVC_post_processor_3<Mesh> mvc;
    error = mvc.parameterize(mesh, border, uvmap, get(boost::vertex_index, mesh));
    if (error != SMP::OK || !orient_all_positive(mesh, uvmap)) {
      result.outcome = ParamOutcome::Failed;
      return result;
    }
    result.outcome = ParamOutcome::PostProcessed;
  }
  result.uv.resize(in.points.size());
  for (VD v : mesh.vertices())
    result.uv[v.idx()] = {uvmap[v].x(), uvmap[v].y()};
  return result;
}

int orientation(double ax, double ay, double bx, double by, double cx, double cy) {
  using E = CGAL::Exact_predicates_inexact_constructions_kernel;
  const CGAL::Orientation o = CGAL::orientation(E::Point_2(ax, ay), E::Point_2(bx, by), E::Point_2(cx, cy));
  return o == CGAL::LEFT_TURN ? 1 : o == CGAL::RIGHT_TURN ? -1 : 0;
}

} // namespace aam::filters::baker::detail
