// aam_measure — how much a document's UV layers stretch the texture over
// the surface: Sander et al.'s L2 and L-infinity texture stretch, per layer.
//
// Based on: Sander, Snyder, Gortler, Hoppe, "Texture Mapping Progressive
// Meshes", SIGGRAPH 2001, section 3 (stretch metric).
#pragma once

#include <aam/document.h>

#include <array>
#include <cstddef>

namespace aam::measure {

/// The stretch of one UV layer over the triangles that have it.
///
/// Per triangle, the affine map S from UV space to the surface has the
/// Jacobian [Ss St]; its singular values Gamma >= gamma are the largest and
/// smallest lengths on the surface of a unit vector in UV space. The
/// triangle's L2 stretch is sqrt((Gamma^2 + gamma^2) / 2) = sqrt((|Ss|^2 +
/// |St|^2) / 2), its L-infinity stretch Gamma.
struct UvStretch {
  /// Triangles with this layer's UVs and a surface area > 0 (the others
  /// weigh nothing), the UV-degenerate ones included.
  size_t triangle_count = 0;
  /// Of those, the ones without UV area: exactly none, or less than
  /// rounding their UVs to float can make (|2 x UV area| <= 4 d (|e1| + |e2|),
  /// d = 2^-24 times the largest UV coordinate magnitude of the triangle,
  /// e1 and e2 its UV edges from the first corner). Their stretch is
  /// infinite or an artifact of rounding, so they are counted here and left
  /// out below.
  size_t degenerate_uv_count = 0;
  double surface_area = 0; ///< surface area of the triangles measured
  double uv_area = 0;      ///< their UV area (absolute values: mirrored charts count positive)
  /// sqrt(sum(A * L2^2) / sum(A)), A = surface area (Sander's L2 over the
  /// mesh): surface length per UV unit, so scaling every UV by k divides it
  /// by k. 0 when nothing was measured.
  double l2 = 0;
  /// l2 * sqrt(uv_area / surface_area): the stretch with UV space scaled to
  /// the surface's area. At least 1; exactly 1 when the layer is an isometry
  /// up to one global scale; scale-free. Real assets give textures
  /// different texel densities (a tiled material beside an atlas), which
  /// this counts as stretch. 0 when nothing was measured.
  double l2_normalized = 0;
  /// The same normalization per group (each NEWGROUP block of each object:
  /// one sub-material), combined as the area-weighted RMS over the groups:
  /// at least 1, exactly 1 when every group is an isometry up to its own
  /// scale. Blind to density differences between groups, so the number
  /// to watch when simplifying a mesh whose materials tile differently.
  /// 0 when nothing was measured.
  double l2_group_normalized = 0;
  /// The largest Gamma, in surface length per UV unit. 0 when nothing was measured.
  double linf = 0;

  bool present() const { return triangle_count > 0; }
};

/// The stretch of UV layers 0 (primary, `Tx`) and 1 (secondary, `TS`) over
/// frame 0 of every object: each group's `TI:` streams are assigned to
/// layers by texture_layer_of_stream (aamio.h), and positions are taken as
/// stored (no TM). A layer no group has is all zeros (present() false).
/// Cost: one pass over the triangles, no allocation.
std::array<UvStretch, 2> uv_stretch(const Document& doc);

} // namespace aam::measure
