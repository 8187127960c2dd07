// The camera of render() (see camera.h).
#include "camera.h"

#include <algorithm>
#include <cmath>

namespace aam::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

double dot(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

} // namespace

raytrace::Ray Camera::ray(double px, double py, int width, int height) const {
  const double sx = shift_x + (2 * px / width - 1) * half_x;
  const double sy = shift_y + (1 - 2 * py / height) * half_y;
  raytrace::Ray r;
  for (int k = 0; k < 3; ++k) {
    r.org[k] = static_cast<float>(eye[k]);
    r.dir[k] = static_cast<float>(forward[k] + sx * right[k] + sy * up[k]);
  }
  r.tnear = 0;
  return r;
}

Camera frame_box(const Box& box, const RenderOptions& options) {
  Camera cam;
  // The basis straight from the angles (no normalised cross products), so
  // that axis-aligned views are exact: az 0, el 0 looks along +Y (Z-up)
  // with +X to the right and +Z up. `right` is the limit of forward x up
  // normalised, which also holds looking straight down or up.
  const double az = options.azimuth * kPi / 180, el = options.elevation * kPi / 180;
  const double sa = std::sin(az), ca = std::cos(az), se = std::sin(el), ce = std::cos(el);
  // `to_eye` is the unit vector from the target towards the camera.
  double to_eye[3], right[3];
  if (options.up == UpAxis::Z) {
    to_eye[0] = sa * ce, to_eye[1] = -ca * ce, to_eye[2] = se;
    right[0] = ca, right[1] = sa, right[2] = 0;
  } else {
    to_eye[0] = sa * ce, to_eye[1] = se, to_eye[2] = ca * ce;
    right[0] = ca, right[1] = 0, right[2] = -sa;
  }
  for (int k = 0; k < 3; ++k) {
    cam.forward[k] = -to_eye[k];
    cam.right[k] = right[k];
  }
  // up = right x forward
  const double* f = cam.forward;
  cam.up[0] = right[1] * f[2] - right[2] * f[1];
  cam.up[1] = right[2] * f[0] - right[0] * f[2];
  cam.up[2] = right[0] * f[1] - right[1] * f[0];

  cam.half_y = std::tan(kFieldOfView * kPi / 360);
  cam.half_x = cam.half_y * options.width / options.height;

  double centre[3] = {0, 0, 0};
  if (!box.empty) {
    centre[0] = 0.5 * (double(box.min.x) + box.max.x);
    centre[1] = 0.5 * (double(box.min.y) + box.max.y);
    centre[2] = 0.5 * (double(box.min.z) + box.max.z);
  }
  // The corners in camera coordinates: x right, y up, z depth beyond the centre.
  double x[8], y[8], z[8], extent = 0;
  for (int i = 0; i < 8; ++i) {
    const double p[3] = {(i & 1 ? double(box.max.x) : box.min.x) - centre[0],
                         (i & 2 ? double(box.max.y) : box.min.y) - centre[1],
                         (i & 4 ? double(box.max.z) : box.min.z) - centre[2]};
    x[i] = box.empty ? 0 : dot(p, cam.right);
    y[i] = box.empty ? 0 : dot(p, cam.up);
    z[i] = box.empty ? 0 : dot(p, cam.forward);
    extent = std::max(extent, std::sqrt(dot(p, p)));
  }
  double distance = 1;
  if (extent > 0) {
    const double tx = kFrameFill * cam.half_x, ty = kFrameFill * cam.half_y;
    // Every corner in front of the camera.
    double near = 0;
    for (int i = 0; i < 8; ++i)
      near = std::max(near, -z[i]);
    near += 1e-3 * extent;
    // Centred without a shift: each corner within the frame on its own.
    double far = near;
    for (int i = 0; i < 8; ++i)
      far = std::max({far, std::abs(x[i]) / tx - z[i], std::abs(y[i]) / ty - z[i]});
    // With the lens shifted onto the projection's middle only its span
    // must fit, which allows a closer camera: bisect between the two (the
    // spans shrink as the camera backs off; `far` always fits).
    auto fits = [&](double d) {
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (int i = 0; i < 8; ++i) {
        const double px = x[i] / (d + z[i]), py = y[i] / (d + z[i]);
        x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
      }
      return x1 - x0 <= 2 * tx && y1 - y0 <= 2 * ty;
    };
    double lo = near, hi = far;
    for (int step = 0; step < 64 && hi - lo > 1e-12 * hi; ++step) {
      const double mid = 0.5 * (lo + hi);
      (fits(mid) ? hi : lo) = mid;
    }
    distance = hi;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int i = 0; i < 8; ++i) {
      const double px = x[i] / (distance + z[i]), py = y[i] / (distance + z[i]);
      x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
    }
    cam.shift_x = 0.5 * (x0 + x1);
    cam.shift_y = 0.5 * (y0 + y1);
  }
  for (int k = 0; k < 3; ++k)
    cam.eye[k] = centre[k] - distance * cam.forward[k];
  return cam;
}

} // namespace aam::render
