// Embree scenes (see aam/raytrace.h).
#include <aam/raytrace.h>

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <mutex>

namespace aam::raytrace {

namespace {

/// One Embree device for the process: creating one costs milliseconds and
/// starts threads, and scenes of one device can be traced from any thread.
RTCDevice shared_device(std::string* error) {
  static std::once_flag once;
  static RTCDevice device = nullptr;
  static std::string problem;
  std::call_once(once, [] {
    device = rtcNewDevice("verbose=0");
    if (!device) problem = "cannot create an Embree device";
  });
  if (!device && error) *error = problem;
  return device;
}

void fill(const Ray& r, RTCRay& out) {
  out.org_x = r.org[0];
  out.org_y = r.org[1];
  out.org_z = r.org[2];
  out.dir_x = r.dir[0];
  out.dir_y = r.dir[1];
  out.dir_z = r.dir[2];
  out.tnear = r.tnear;
  out.tfar = r.tfar;
  out.time = 0;
  out.mask = 0xFFFFFFFFu;
  out.id = 0;
  out.flags = 0;
}

Hit hit_of(const RTCRayHit& rh) {
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.hit = true;
  h.triangle = rh.hit.primID;
  h.t = rh.ray.tfar;
  h.u = rh.hit.u;
  h.v = rh.hit.v;
  h.ng[0] = rh.hit.Ng_x;
  h.ng[1] = rh.hit.Ng_y;
  h.ng[2] = rh.hit.Ng_z;
  return h;
}

} // namespace

struct Scene::Impl {
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }
};

Scene::~Scene() = default;

std::unique_ptr<Scene> Scene::build(const TriangleSoup& soup, std::string* error) {
  RTCDevice device = shared_device(error);
  if (!device) return nullptr;
  const size_t nv = soup.positions.size() / 3, nt = soup.triangle_count();
  for (uint32_t i : soup.indices)
    if (i >= nv) {
      if (error) *error = "a triangle index is not below the vertex count";
      return nullptr;
    }
  std::unique_ptr<Scene> s(new Scene());
  s->impl_ = std::make_unique<Impl>();
  s->triangles_ = nt;
  s->impl_->scene = rtcNewScene(device);
  rtcSetSceneFlags(s->impl_->scene, RTC_SCENE_FLAG_ROBUST);
  // note: medium (Embree's default, binned SAH) rather than high: the
  // spatial-split builder of high quality is not guaranteed to build the
  // same BVH for every thread count (Embree issue #20), and a BVH's shape
  // decides which of two triangles an exact tie at a shared edge returns.
  rtcSetSceneBuildQuality(s->impl_->scene, RTC_BUILD_QUALITY_MEDIUM);
  if (nt > 0) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // note: Embree may read 16 bytes past a vertex (SSE loads): the buffer
    // it allocates itself is padded for that.
    float* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    uint32_t* t = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), nt));
    if (!v || !t) {
      rtcReleaseGeometry(geom);
      if (error) *error = "Embree could not allocate the scene's buffers";
      return nullptr;
    }
    std::memcpy(v, soup.positions.data(), nv * 3 * sizeof(float));
    std::memcpy(t, soup.indices.data(), nt * 3 * sizeof(uint32_t));
    rtcCommitGeometry(geom);
    rtcAttachGeometry(s->impl_->scene, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(s->impl_->scene);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
    if (error) *error = "Embree could not build the scene (out of memory?)";
    return nullptr;
  }
  return s;
}

Hit Scene::intersect(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  fill(ray, rh.ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  return hit_of(rh);
}

bool Scene::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  fill(ray, r);
  rtcOccluded1(impl_->scene, &context, &r);
  return r.tfar < 0; // Embree sets tfar to -inf on a hit
}

void Scene::intersect(const Ray* rays, size_t count, Hit* hits) const {
  constexpr size_t kChunk = 64;
  RTCRayHit buf[kChunk];
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (size_t at = 0; at < count; at += kChunk) {
    const size_t n = std::min(kChunk, count - at);
    for (size_t i = 0; i < n; ++i) {
      fill(rays[at + i], buf[i].ray);
      buf[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
      buf[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect1M(impl_->scene, &context, buf, static_cast<unsigned>(n), sizeof(RTCRayHit));
    for (size_t i = 0; i < n; ++i)
      hits[at + i] = hit_of(buf[i]);
  }
}

void Scene::occluded(const Ray* rays, size_t count, bool* blocked) const {
  constexpr size_t kChunk = 64;
  RTCRay buf[kChunk];
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (size_t at = 0; at < count; at += kChunk) {
    const size_t n = std::min(kChunk, count - at);
    for (size_t i = 0; i < n; ++i)
      fill(rays[at + i], buf[i]);
    rtcOccluded1M(impl_->scene, &context, buf, static_cast<unsigned>(n), sizeof(RTCRay));
    for (size_t i = 0; i < n; ++i)
      blocked[at + i] = buf[i].tfar < 0;
  }
}

} // namespace aam::raytrace
