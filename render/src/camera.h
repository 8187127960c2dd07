// The camera of render(): view directions from the view angles and the
// automatic framing of a box (see RenderOptions::azimuth in
// aam/render/render.h). Internal to aam_render.
#pragma once

#include <aam/queries.h>
#include <aam/raytrace.h>
#include <aam/render/render.h>

namespace aam::render {

struct Camera {
  double eye[3] = {0, 0, 0};
  double forward[3] = {0, 1, 0}; ///< unit, the view direction
  double right[3] = {1, 0, 0};   ///< unit
  double up[3] = {0, 0, 1};      ///< unit
  /// Half the picture's extent in tangent units (at distance 1 along
  /// forward), horizontally and vertically.
  double half_x = 1, half_y = 1;
  /// The lens shift centring the framed box, in the same units.
  double shift_x = 0, shift_y = 0;

  /// The primary ray through the point (px, py) of the picture, in pixels
  /// from its top-left corner (a pixel's centre is at +0.5).
  raytrace::Ray ray(double px, double py, int width, int height) const;
};

/// The camera for `box` (the triangles' frame-0 positions) seen as
/// `options` say (view angles, up axis, picture size). An empty or
/// single-point box gives a camera at distance 1 from its centre.
Camera frame_box(const Box& box, const RenderOptions& options);

} // namespace aam::render
