// Surface distances with CGAL (see surface_distance.h for the contract).
//
// The only translation unit of aamopt that includes CGAL's distance code:
// keep it small and keep CGAL types out of every header.
//
// Based on:
//   Tang, Hemmer, Alliez, Sun, Wang: "Fast and Accurate Hausdorff Distance
//   Calculation between Meshes", 2009 -- CGAL's bounded_error_Hausdorff_distance.
//   Cignoni, Rocchini, Scopigno: "Metro: measuring error on simplified
//   surfaces", 1998 -- mean and RMS by integrating the point-to-surface
//   distance over the surface (here with a midpoint rule instead of Metro's
//   random or scan-line sampling, for exact reproducibility and a bound).
#include "surface_distance.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <thread>
#include <tuple>

namespace aam::measure {

Distances SurfaceDistance::fraction(const Distances& d) const {
  if (!(diagonal > 0)) return {};
  return {d.hausdorff / diagonal, d.mean / diagonal, d.rms / diagonal};
}

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
namespace PMP = CGAL::Polygon_mesh_processing;

/// A soup as CGAL sees it: every triangle with an area, with three vertices
/// of its own (so that no connectivity can be non-manifold), in soup order.
struct Surface {
  Mesh mesh;
  SurfaceStats stats;
};

bool finite(const Vec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

Point point(const Vec3& p) {
  return Point(p.x, p.y, p.z);
}

/// Builds the surface of `soup`; an error message names the first problem.
std::string make_surface(const TriangleSoup& soup, const char* name, Surface* out) {
  if (soup.indices.size() % 3 != 0)
    return std::string(name) + ": the index count " + std::to_string(soup.indices.size()) +
           " is not a multiple of 3";
  SurfaceStats& s = out->stats;
  s.triangle_count = soup.triangle_count();
  bool any = false;
  for (uint32_t i : soup.indices) {
    if (i >= soup.positions.size())
      return std::string(name) + ": index " + std::to_string(i) + " is not below the vertex count " +
             std::to_string(soup.positions.size());
    const Vec3& p = soup.positions[i];
    if (!finite(p)) return std::string(name) + ": vertex " + std::to_string(i) + " is not finite";
    if (!any) {
      s.box_min = s.box_max = p;
      any = true;
    }
    s.box_min = {std::min(s.box_min.x, p.x), std::min(s.box_min.y, p.y), std::min(s.box_min.z, p.z)};
    s.box_max = {std::max(s.box_max.x, p.x), std::max(s.box_max.y, p.y), std::max(s.box_max.z, p.z)};
  }
  const double dx = double(s.box_max.x) - s.box_min.x, dy = double(s.box_max.y) - s.box_min.y,
               dz = double(s.box_max.z) - s.box_min.z;
  s.diagonal = std::sqrt(dx * dx + dy * dy + dz * dz);

  Mesh& mesh = out->mesh;
  mesh.reserve(static_cast<Mesh::size_type>(3 * s.triangle_count), 0,
               static_cast<Mesh::size_type>(s.triangle_count));
  for (size_t t = 0; t < s.triangle_count; ++t) {
    const Point p[3] = {point(soup.positions[soup.indices[3 * t]]),
                        point(soup.positions[soup.indices[3 * t + 1]]),
                        point(soup.positions[soup.indices[3 * t + 2]])};
    // note: exact on the float inputs, so "no area" means exactly that and
    // matches what weld drops as zero-area.
    if (CGAL::collinear(p[0], p[1], p[2])) {
      ++s.degenerate_count;
      continue;
    }
    mesh.add_face(mesh.add_vertex(p[0]), mesh.add_vertex(p[1]), mesh.add_vertex(p[2]));
    s.area += std::sqrt(CGAL::to_double(CGAL::squared_area(p[0], p[1], p[2])));
  }
  return {};
}

/// The corners of face `f`.
std::array<Point, 3> corners(const Mesh& mesh, Mesh::Face_index f) {
  std::array<Point, 3> c;
  int k = 0;
  for (Mesh::Vertex_index v : mesh.vertices_around_face(mesh.halfedge(f)))
    c[k++] = mesh.point(v);
  return c;
}

/// A triangle's corners in a canonical order (sorted), so that two triangles
/// with the same corners compare equal whatever their orientation.
using TriangleKey = std::array<double, 9>;

TriangleKey key_of(const std::array<Point, 3>& c) {
  std::array<std::array<double, 3>, 3> p;
  for (int k = 0; k < 3; ++k)
    p[k] = {c[k].x(), c[k].y(), c[k].z()};
  std::sort(p.begin(), p.end());
  TriangleKey key;
  for (int k = 0; k < 9; ++k)
    key[k] = p[k / 3][k % 3];
  return key;
}

/// Mean, RMS and sampled maximum of the distance from `from` to the surface
/// `to` (in `tree`), by the midpoint rule described in surface_distance.h.
/// note: points on a triangle that `to` has too are at distance 0 exactly;
/// they are not queried, so identical surfaces measure 0 and not a rounding
/// error of 1e-17.
void integrate(const Surface& from, const Surface& to, const Tree& tree, size_t samples,
               DirectedDistance* out) {
  std::set<TriangleKey> shared;
  for (Mesh::Face_index f : to.mesh.faces())
    shared.insert(key_of(corners(to.mesh, f)));
  const double total_area = from.stats.area;
  double sum = 0, sum_sq = 0, bound = 0, bound_sq = 0, weight_sum = 0, max_d = 0;
  size_t count = 0;
  for (Mesh::Face_index f : from.mesh.faces()) {
    const std::array<Point, 3> c = corners(from.mesh, f);
    const double area = std::sqrt(CGAL::to_double(CGAL::squared_area(c[0], c[1], c[2])));
    const double want = static_cast<double>(samples) * area / total_area;
    const long m = std::max(1L, std::lround(std::sqrt(want)));
    const double md = static_cast<double>(m);
    const double w = area / (md * md);
    // The sub-triangles are copies of the triangle scaled by 1/m (half of
    // them also turned by 180 degrees): their circumradius about the
    // centroid is the triangle's divided by m.
    const Point g = CGAL::centroid(c[0], c[1], c[2]);
    double radius = 0;
    for (const Point& p : c)
      radius = std::max(radius, std::sqrt(CGAL::to_double(CGAL::squared_distance(g, p))));
    radius /= md;

    const Kernel::Vector_3 e1 = c[1] - c[0], e2 = c[2] - c[0];
    const bool on_both = shared.count(key_of(c)) > 0;
    auto sample = [&](double u, double v) {
      const Point p = c[0] + (u / md) * e1 + (v / md) * e2;
      const double d2 = on_both ? 0.0 : CGAL::to_double(tree.squared_distance(p));
      const double d = std::sqrt(d2);
      sum += w * d;
      sum_sq += w * d2;
      max_d = std::max(max_d, d);
      ++count;
    };
    // Upward sub-triangles (i, j), i + j <= m - 1: centroid (i + 1/3, j + 1/3) / m;
    // downward ones, i + j <= m - 2: (i + 2/3, j + 2/3) / m (barycentric along e1, e2).
    for (long i = 0; i < m; ++i)
      for (long j = 0; i + j < m; ++j) {
        sample(i + 1.0 / 3.0, j + 1.0 / 3.0);
        if (i + j + 2 <= m) sample(i + 2.0 / 3.0, j + 2.0 / 3.0);
      }
    weight_sum += area;
    bound += area * radius;
    bound_sq += area * radius * radius;
  }
  out->sample_count = count;
  out->sampled_max = max_d;
  if (weight_sum > 0) {
    out->mean = sum / weight_sum;
    out->rms = std::sqrt(sum_sq / weight_sum);
    out->mean_error_bound = bound / weight_sum;
    out->rms_error_bound = std::sqrt(bound_sq / weight_sum);
  }
}

} // namespace

DistanceResult surface_distance(const TriangleSoup& a, const TriangleSoup& b,
                                const DistanceOptions& options) {
  DistanceResult result;
  if (options.samples < 1) {
    result.status = Status::invalid("surface distance: samples must be at least 1");
    return result;
  }
  if (!(options.diagonal >= 0) || !std::isfinite(options.diagonal)) {
    result.status = Status::invalid("surface distance: diagonal must be a finite number >= 0, got " +
                                    std::to_string(options.diagonal));
    return result;
  }
  if (!(options.hausdorff_error > 0) || !std::isfinite(options.hausdorff_error)) {
    result.status = Status::invalid("surface distance: hausdorff_error must be a positive number, got " +
                                    std::to_string(options.hausdorff_error));
    return result;
  }
  Surface sa, sb;
  for (auto [soup, name, surface] : {std::tuple{&a, "A", &sa}, std::tuple{&b, "B", &sb}})
    if (std::string problem = make_surface(*soup, name, surface); !problem.empty()) {
      result.status = Status::invalid("surface distance: " + problem);
      return result;
    }
  SurfaceDistance& d = result.distance;
  d.a = sa.stats;
  d.b = sb.stats;
  d.diagonal = options.diagonal > 0 ? options.diagonal : sa.stats.diagonal;
  d.hausdorff_error_bound = options.hausdorff_error * d.diagonal;

  const bool a_empty = sa.mesh.number_of_faces() == 0, b_empty = sb.mesh.number_of_faces() == 0;
  if (a_empty && b_empty) return result; // nothing against nothing: 0
  if (a_empty || b_empty) {
    result.status =
        Status::invalid(std::string("surface distance: ") + (a_empty ? "A" : "B") +
                        " has no triangle with an area, so no finite distance to " + (a_empty ? "B" : "A"));
    return result;
  }

  // The two directions share nothing but the read-only meshes, so they can
  // run side by side; each gives the same numbers whichever way they run.
  auto direction = [&](const Surface& from, const Surface& to, DirectedDistance* out) {
    Tree tree(to.mesh.faces().begin(), to.mesh.faces().end(), to.mesh);
    tree.accelerate_distance_queries(); // now, not lazily inside a query
    integrate(from, to, tree, options.samples, out);
    out->hausdorff = PMP::bounded_error_Hausdorff_distance<CGAL::Sequential_tag>(from.mesh, to.mesh,
                                                                                 d.hausdorff_error_bound);
  };
  if (options.parallel) {
    std::thread other([&] { direction(sb, sa, &d.b_to_a); });
    direction(sa, sb, &d.a_to_b);
    other.join();
  } else {
    direction(sa, sb, &d.a_to_b);
    direction(sb, sa, &d.b_to_a);
  }

  d.symmetric.hausdorff = std::max(d.a_to_b.hausdorff, d.b_to_a.hausdorff);
  d.symmetric.mean = std::max(d.a_to_b.mean, d.b_to_a.mean);
  d.symmetric.rms = std::max(d.a_to_b.rms, d.b_to_a.rms);
  return result;
}

} // namespace aam::measure
