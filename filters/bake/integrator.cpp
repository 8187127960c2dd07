// The light at each texel (see integrator.h).
//
// Why it is done this way:
// - Every random number is a hash of the texel and its use (sampling.h), so
//   the bytes do not depend on the thread count.
// - Ray origins move off the surface along the geometric normal by an
//   amount scaled to the scene (and to the float spacing at the point), so
//   a ray never hits the triangle it starts on; sub-samples are pulled
//   inside their triangle (texels.h), so a ray never starts on an edge it
//   shares with a wall.
// - A light counts where the smoothing normal faces it (n.l > 0); the ray
//   origin is lifted to the smooth surface first (points() says how), so
//   the triangle's own plane does not cut the light off along its edges.
// - Hemisphere rays are cosine-weighted about the smoothing normal; one
//   that would enter the triangle's plane is mirrored back out of it, so an
//   unoccluded smooth surface still sees the whole sky (A = 1).
// - The hemisphere rays also find leaks: a texel whose rays mostly hit back
//   faces is inside geometry (a wall's far side, under a box resting on a
//   floor) and is filled from its chart's valid texels later.
// - Hemisphere directions are a Hammersley set rotated per texel
//   (Cranley-Patterson): stratified within a texel, uncorrelated between
//   neighbours, so what noise is left is the denoiser's kind (fine grain).
#include "integrator.h"

#include "sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace aam::filters::baker {

namespace {

constexpr int kMaxSamples = 8;
constexpr size_t kMaxPoints = kMaxSamples * kMaxSamples;

Dir unit(Dir d) {
  const double len = std::sqrt(dot(d, d));
  if (!(len > 0)) return {0, 0, 1};
  return {d.x / len, d.y / len, d.z / len};
}

} // namespace

LightPage::LightPage(uint32_t w, uint32_t h)
    : width(w), height(h), exact(w, h), noisy(w, h), variance(size_t(w) * h, 0.0f),
      position(3 * size_t(w) * h, 0.0f), normal(3 * size_t(w) * h, 0.0f),
      chart(size_t(w) * h, std::numeric_limits<uint32_t>::max()), state(size_t(w) * h, TexelState::Empty) {}

struct Integrator::Point {
  uint32_t triangle;
  Dir p;  ///< on the surface
  Dir o;  ///< ray origin: p moved off the surface
  Dir ng; ///< unit geometric normal (winding)
  Dir n;  ///< unit smoothing-group normal
  /// For the hemisphere rays, in float (what the rays carry): the origin,
  /// the geometric normal, and a frame t, b, n about the smoothing normal.
  float of[3], ngf[3], tf[3], bf[3], nf[3];
};

Integrator::Integrator(const BakeScene& scene, const raytrace::Scene& rays, const Layout& layout,
                       const LightingSettings& settings)
    : scene_(scene), rays_(rays), layout_(layout), settings_(settings), offset_(1e-5 * scene.diagonal) {
  constexpr double kTwoPi = 6.283185307179586;
  const int count = std::max(kMinBounceRays, settings.hemisphere_rays);
  for (int r = 0; r < count; ++r) {
    hemi_cos_.push_back(static_cast<float>(std::cos(kTwoPi * radical_inverse(static_cast<uint32_t>(r)))));
    hemi_sin_.push_back(static_cast<float>(std::sin(kTwoPi * radical_inverse(static_cast<uint32_t>(r)))));
  }
}

Integrator::HemisphereTurn Integrator::turn(float r0, float r1) {
  constexpr double kTwoPi = 6.283185307179586;
  return {r0, static_cast<float>(std::cos(kTwoPi * r1)), static_cast<float>(std::sin(kTwoPi * r1))};
}

size_t Integrator::points(uint32_t page, const PageCover& cover, uint32_t x, uint32_t y, Point* out) const {
  const int s = std::clamp(settings_.samples, 1, kMaxSamples);
  const TexelRandom random{page, y * cover.width + x};
  float jitter[2 * kMaxPoints];
  for (int i = 0; i < 2 * s * s; ++i)
    jitter[i] = random(Purpose::Jitter, static_cast<uint32_t>(i));
  SurfaceSample samples[kMaxPoints];
  const size_t n = texel_samples(layout_, cover, x, y, s, jitter, samples);
  const std::vector<float>& pos = scene_.soup.positions;
  for (size_t i = 0; i < n; ++i) {
    const uint32_t t = samples[i].triangle;
    const uint32_t* idx = scene_.soup.indices.data() + 3 * t;
    const double b1 = samples[i].b1, b2 = samples[i].b2, b0 = 1 - b1 - b2;
    Dir c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = {pos[3 * idx[k]], pos[3 * idx[k] + 1], pos[3 * idx[k] + 2]};
    Point& q = out[i];
    q.triangle = t;
    q.p = {b0 * c[0].x + b1 * c[1].x + b2 * c[2].x, b0 * c[0].y + b1 * c[1].y + b2 * c[2].y,
           b0 * c[0].z + b1 * c[1].z + b2 * c[2].z};
    const Dir e1{c[1].x - c[0].x, c[1].y - c[0].y, c[1].z - c[0].z};
    const Dir e2{c[2].x - c[0].x, c[2].y - c[0].y, c[2].z - c[0].z};
    q.ng = unit({e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x});
    const float* cn = scene_.corner_normals.data() + 9 * t;
    q.n = unit({b0 * cn[0] + b1 * cn[3] + b2 * cn[6], b0 * cn[1] + b1 * cn[4] + b2 * cn[7],
                b0 * cn[2] + b1 * cn[5] + b2 * cn[8]});
    // The ray origin: first lifted to the smooth surface the corner normals
    // describe (Hanika, "Hacking the shadow terminator", 2021: the point
    // projected onto each corner's tangent plane where it lies below it,
    // blended by the barycentrics), so a smooth low-poly surface does not
    // shadow itself near its terminator and the light is continuous across
    // its edges; then moved off along the geometric normal. Far from the
    // origin a float moves in larger steps: the offset is a few of them at
    // least.
    Dir lifted{0, 0, 0};
    const double b[3] = {b0, b1, b2};
    for (int k = 0; k < 3; ++k) {
      const Dir nk{cn[3 * k], cn[3 * k + 1], cn[3 * k + 2]};
      const double below = std::min(0.0, dot({q.p.x - c[k].x, q.p.y - c[k].y, q.p.z - c[k].z}, nk));
      lifted = {lifted.x + b[k] * (q.p.x - below * nk.x), lifted.y + b[k] * (q.p.y - below * nk.y),
                lifted.z + b[k] * (q.p.z - below * nk.z)};
    }
    const double big = std::max({std::fabs(q.p.x), std::fabs(q.p.y), std::fabs(q.p.z)});
    const double off = offset_ + 1e-6 * big;
    q.o = {lifted.x + off * q.ng.x, lifted.y + off * q.ng.y, lifted.z + off * q.ng.z};
    Dir tangent, bitangent;
    frame(q.n, &tangent, &bitangent);
    const Dir* from[5] = {&q.o, &q.ng, &tangent, &bitangent, &q.n};
    float* to[5] = {q.of, q.ngf, q.tf, q.bf, q.nf};
    for (int k = 0; k < 5; ++k) {
      to[k][0] = static_cast<float>(from[k]->x);
      to[k][1] = static_cast<float>(from[k]->y);
      to[k][2] = static_cast<float>(from[k]->z);
    }
  }
  return n;
}

raytrace::Ray Integrator::hemisphere_ray(const Point& q, int r, int count, const HemisphereTurn& turn,
                                         float tfar) const {
  // The r-th of `count` Hammersley points (r + 1/2) / count, radical
  // inverse of r, turned by the texel's (r0, angle): cosine-weighted about
  // the smoothing normal (Malley), mirrored out of the triangle's plane.
  float u1 = (r + 0.5f) / count + turn.r0;
  u1 -= std::floor(u1);
  const float radius = std::sqrt(u1), z = std::sqrt(std::max(0.0f, 1.0f - u1));
  const float ca = hemi_cos_[static_cast<size_t>(r)], sa = hemi_sin_[static_cast<size_t>(r)];
  const float x = radius * (ca * turn.cos - sa * turn.sin), y = radius * (sa * turn.cos + ca * turn.sin);
  float d[3];
  for (int k = 0; k < 3; ++k)
    d[k] = x * q.tf[k] + y * q.bf[k] + z * q.nf[k];
  const float below = d[0] * q.ngf[0] + d[1] * q.ngf[1] + d[2] * q.ngf[2];
  if (below <= 0) {
    for (int k = 0; k < 3; ++k)
      d[k] -= 2 * below * q.ngf[k];
    const float len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (len > 0)
      for (float& v : d)
        v /= len;
  }
  raytrace::Ray ray;
  for (int k = 0; k < 3; ++k) {
    ray.org[k] = q.of[k];
    ray.dir[k] = d[k];
  }
  ray.tnear = 0;
  ray.tfar = tfar > 0 ? tfar : std::numeric_limits<float>::infinity();
  return ray;
}

namespace {

raytrace::Ray make_ray(const Dir& o, const Dir& d, double tfar) {
  raytrace::Ray r;
  r.org[0] = static_cast<float>(o.x);
  r.org[1] = static_cast<float>(o.y);
  r.org[2] = static_cast<float>(o.z);
  r.dir[0] = static_cast<float>(d.x);
  r.dir[1] = static_cast<float>(d.y);
  r.dir[2] = static_cast<float>(d.z);
  r.tnear = 0;
  r.tfar = tfar > 0 && tfar < 3e38 ? static_cast<float>(tfar) : std::numeric_limits<float>::infinity();
  return r;
}

bool back_face(const raytrace::Ray& r, const raytrace::Hit& h) {
  return r.dir[0] * h.ng[0] + r.dir[1] * h.ng[1] + r.dir[2] * h.ng[2] > 0;
}

} // namespace

bool Integrator::occluded(const raytrace::Ray& ray, uint32_t y) const {
  if (log_) log_->rows[y].push_back({ray, true});
  return rays_.occluded(ray);
}

raytrace::Hit Integrator::intersect(const raytrace::Ray& ray, uint32_t y) const {
  if (log_) log_->rows[y].push_back({ray, false});
  return rays_.intersect(ray);
}

uint64_t Integrator::direct_rows(uint32_t page, const PageCover& cover, uint32_t y0, uint32_t y1,
                                 LightPage* out) const {
  const Lights& lights = settings_.lights;
  const int hemisphere = std::max(0, settings_.hemisphere_rays);
  const float sky[3] = {float(lights.sky.r), float(lights.sky.g), float(lights.sky.b)};
  const double sky_luminance = luminance(sky);
  uint64_t rays = 0;
  Point pts[kMaxPoints];
  for (uint32_t y = y0; y < y1; ++y)
    for (uint32_t x = 0; x < cover.width; ++x) {
      const size_t texel = static_cast<size_t>(y) * cover.width + x;
      const size_t n = points(page, cover, x, y, pts);
      if (n == 0) continue;
      const TexelRandom random{page, static_cast<uint32_t>(texel)};
      out->state[texel] = TexelState::Lit;
      out->chart[texel] = layout_.chart[pts[0].triangle];

      Dir mean_p{0, 0, 0}, mean_n{0, 0, 0};
      for (size_t i = 0; i < n; ++i) {
        mean_p = {mean_p.x + pts[i].p.x / n, mean_p.y + pts[i].p.y / n, mean_p.z + pts[i].p.z / n};
        mean_n = {mean_n.x + pts[i].n.x, mean_n.y + pts[i].n.y, mean_n.z + pts[i].n.z};
      }
      mean_n = unit(mean_n);
      float* gp = out->position.data() + 3 * texel;
      float* gn = out->normal.data() + 3 * texel;
      gp[0] = float(mean_p.x), gp[1] = float(mean_p.y), gp[2] = float(mean_p.z);
      gn[0] = float(mean_n.x), gn[1] = float(mean_n.y), gn[2] = float(mean_n.z);

      double exact[3] = {0, 0, 0}, noisy[3] = {0, 0, 0};
      double soft_sum = 0, soft_sq = 0; // luminance of the soft lights' estimate, per sub-sample
      uint32_t soft_index = 0;
      for (size_t i = 0; i < n; ++i) {
        const Point& q = pts[i];
        double soft[3] = {0, 0, 0};
        for (const Sun& sun : lights.suns) {
          Dir l{sun.dir[0], sun.dir[1], sun.dir[2]};
          const bool is_soft = sun.angle_radians > 0;
          if (is_soft)
            l = cone_direction(l, sun.angle_radians, random(Purpose::SoftLight, soft_index),
                               random(Purpose::SoftLight, soft_index + 1));
          soft_index += is_soft ? 2 : 0;
          const double cos_n = dot(q.n, l);
          if (cos_n <= 0) continue;
          ++rays;
          if (occluded(make_ray(q.o, l, 0), y)) continue;
          double* to = is_soft ? soft : exact;
          to[0] += sun.irradiance.r * cos_n;
          to[1] += sun.irradiance.g * cos_n;
          to[2] += sun.irradiance.b * cos_n;
        }
        for (const PointLight& light : lights.points) {
          Dir at{light.pos[0], light.pos[1], light.pos[2]};
          const bool is_soft = light.radius > 0;
          if (is_soft) {
            const Dir s = sphere_point(random(Purpose::SoftLight, soft_index),
                                       random(Purpose::SoftLight, soft_index + 1));
            at = {at.x + light.radius * s.x, at.y + light.radius * s.y, at.z + light.radius * s.z};
          }
          soft_index += is_soft ? 2 : 0;
          const Dir d{at.x - q.p.x, at.y - q.p.y, at.z - q.p.z};
          const double dist2 = std::max(dot(d, d), offset_ * offset_);
          const double dist = std::sqrt(dist2);
          const Dir l{d.x / dist, d.y / dist, d.z / dist};
          const double cos_n = dot(q.n, l);
          if (cos_n <= 0) continue;
          ++rays;
          if (occluded(make_ray(q.o, l, dist * (1 - 1e-6)), y)) continue;
          double* to = is_soft ? soft : exact;
          to[0] += light.intensity.r * cos_n / dist2;
          to[1] += light.intensity.g * cos_n / dist2;
          to[2] += light.intensity.b * cos_n / dist2;
        }
        for (int c = 0; c < 3; ++c)
          noisy[c] += soft[c];
        const float soft_f[3] = {float(soft[0]), float(soft[1]), float(soft[2])};
        const double l = luminance(soft_f);
        soft_sum += l;
        soft_sq += l * l;
      }
      double variance = 0;
      if (n > 1) {
        const double mean = soft_sum / n;
        variance = std::max(0.0, (soft_sq / n - mean * mean)) / n;
      }
      for (int c = 0; c < 3; ++c) {
        exact[c] /= n;
        noisy[c] /= n;
      }

      // The hemisphere: the sky's unoccluded fraction, and the leak test.
      double open = 1;
      if (hemisphere > 0) {
        const HemisphereTurn spin = turn(random(Purpose::Rotation, 0), random(Purpose::Rotation, 1));
        const float far = settings_.ao_distance > 0 ? static_cast<float>(settings_.ao_distance) : 0.0f;
        int unoccluded = 0, back = 0;
        for (int r = 0; r < hemisphere; ++r) {
          const raytrace::Ray ray = hemisphere_ray(pts[static_cast<size_t>(r) % n], r, hemisphere, spin, far);
          const raytrace::Hit hit = intersect(ray, y);
          if (!hit.hit)
            ++unoccluded;
          else if (back_face(ray, hit))
            ++back;
        }
        rays += hemisphere;
        open = static_cast<double>(unoccluded) / hemisphere;
        // The binomial variance, from (k + 1) / (R + 2) rather than k / R: a
        // texel whose rays all escaped (or none did) has not shown it is exact.
        const double p = (unoccluded + 1.0) / (hemisphere + 2.0);
        variance += sky_luminance * sky_luminance * p * (1 - p) / hemisphere;
        if (2 * back > hemisphere) out->state[texel] = TexelState::Inside;
      }
      for (int c = 0; c < 3; ++c)
        noisy[c] += sky[c] * open;

      float* e = out->exact.at(texel);
      float* z = out->noisy.at(texel);
      for (int c = 0; c < 3; ++c) {
        e[c] = static_cast<float>(exact[c]);
        z[c] = static_cast<float>(noisy[c]);
      }
      out->variance[texel] = static_cast<float>(variance);
    }
  return rays;
}

uint64_t Integrator::bounce_rows(uint32_t page, uint32_t bounce, const PageCover& cover, uint32_t y0,
                                 uint32_t y1, const std::vector<PageImage>& previous, const LightPage& baked,
                                 PageImage* indirect, std::vector<float>* variance) const {
  const int hemisphere = std::max(kMinBounceRays, settings_.hemisphere_rays);
  uint64_t rays = 0;
  Point pts[kMaxPoints];
  for (uint32_t y = y0; y < y1; ++y)
    for (uint32_t x = 0; x < cover.width; ++x) {
      const size_t texel = static_cast<size_t>(y) * cover.width + x;
      if (baked.state[texel] != TexelState::Lit) continue;
      const size_t n = points(page, cover, x, y, pts);
      if (n == 0) continue;
      const TexelRandom random{page, static_cast<uint32_t>(texel)};
      const uint32_t base = 2 * (bounce + 1);
      const HemisphereTurn spin = turn(random(Purpose::Bounce, base), random(Purpose::Bounce, base + 1));
      double sum[3] = {0, 0, 0}, sum_l = 0, sum_l2 = 0;
      for (int r = 0; r < hemisphere; ++r) {
        const raytrace::Ray ray = hemisphere_ray(pts[static_cast<size_t>(r) % n], r, hemisphere, spin, 0.0f);
        const raytrace::Hit hit = rays_.intersect(ray);
        if (!hit.hit || back_face(ray, hit)) continue;
        const int32_t hp = layout_.page[hit.triangle];
        if (hp < 0 || !layout_.baked[hit.triangle]) continue;
        const float* uv = layout_.uv.data() + 6 * hit.triangle;
        const float w0 = 1 - hit.u - hit.v;
        const float u = w0 * uv[0] + hit.u * uv[2] + hit.v * uv[4];
        const float v = w0 * uv[1] + hit.u * uv[3] + hit.v * uv[5];
        float e[3];
        sample(previous[static_cast<size_t>(hp)], u, v, e);
        const Rgb& a = scene_.albedo[hit.triangle];
        const float value[3] = {float(a.r * e[0]), float(a.g * e[1]), float(a.b * e[2])};
        for (int c = 0; c < 3; ++c)
          sum[c] += value[c];
        const double l = luminance(value);
        sum_l += l;
        sum_l2 += l * l;
      }
      rays += hemisphere;
      float* out = indirect->at(texel);
      for (int c = 0; c < 3; ++c)
        out[c] = static_cast<float>(sum[c] / hemisphere);
      const double mean = sum_l / hemisphere;
      (*variance)[texel] = static_cast<float>(std::max(0.0, sum_l2 / hemisphere - mean * mean) / hemisphere);
    }
  return rays;
}

} // namespace aam::filters::baker
