#include "sim/terrain/embree_scene.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace pinpoint {
void EmbreeDevice::on_error(void* self, RTCError code, const char* message) {
  auto* d = static_cast<EmbreeDevice*>(self);
  std::lock_guard<std::mutex> lock(d->mutex_);
  if (d->error_.empty())
    d->error_ = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "(no message)");
}

void EmbreeDevice::throw_if_error(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_.empty()) return;
  const std::string e = error_;
  error_.clear();
  throw std::runtime_error(what + ": " + e);
}

EmbreeDevice::EmbreeDevice() {
  // One BVH build thread per core would fight the worker threads; Embree's default
  // (all hardware threads) is fine for the one-off build.
  device_ = rtcNewDevice("verbose=0");
  if (!device_)
    throw std::runtime_error("Embree: rtcNewDevice failed (error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, this);
}

EmbreeDevice::~EmbreeDevice() {
  if (device_) rtcReleaseDevice(device_);
}

RTCRay make_ray(const Vec3& o, const Vec3& d, double tnear_m, double tfar_m) {
  RTCRay r;
  r.org_x = static_cast<float>(o.x());
  r.org_y = static_cast<float>(o.y());
  r.org_z = static_cast<float>(o.z());
  r.tnear = static_cast<float>(tnear_m);
  r.dir_x = static_cast<float>(d.x());
  r.dir_y = static_cast<float>(d.y());
  r.dir_z = static_cast<float>(d.z());
  r.time = 0.0f;
  r.tfar = static_cast<float>(tfar_m);
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
  return r;
}

void set_ray16_lane(RTCRay16& r, int k, const Vec3& o, const Vec3& d, double tnear_m, double tfar_m) {
  r.org_x[k] = static_cast<float>(o.x());
  r.org_y[k] = static_cast<float>(o.y());
  r.org_z[k] = static_cast<float>(o.z());
  r.tnear[k] = static_cast<float>(tnear_m);
  r.dir_x[k] = static_cast<float>(d.x());
  r.dir_y[k] = static_cast<float>(d.y());
  r.dir_z[k] = static_cast<float>(d.z());
  r.time[k] = 0.0f;
  r.tfar[k] = static_cast<float>(tfar_m);
  r.mask[k] = 0xFFFFFFFFu;
  r.id[k] = 0;
  r.flags[k] = 0;
}

RTCRayHit make_rayhit(const Vec3& o, const Vec3& d, double tnear_m, double tfar_m) {
  RTCRayHit rh;
  rh.ray = make_ray(o, d, tnear_m, tfar_m);
  rh.hit.Ng_x = rh.hit.Ng_y = rh.hit.Ng_z = 0.0f;
  rh.hit.u = rh.hit.v = 0.0f;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  for (unsigned& id : rh.hit.instID) id = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

EmbreeScene::EmbreeScene(const HeightField& f, int max_tile) {
  validate_height_field(f, "Embree scene");
  max_tile = std::clamp(max_tile, 2, 32767);
  const size_t n = f.z_m.size();
  vertices_.assign(3 * n + 4, 0.0f);  // +4 floats: padding for the last 16-byte load
  for (int i = 0; i < f.rows; ++i) {
    const float y = static_cast<float>(f.y0_m + i * f.post_m);
    for (int j = 0; j < f.cols; ++j) {
      const size_t k = f.index(i, j);
      vertices_[3 * k + 0] = static_cast<float>(f.x0_m + j * f.post_m);
      vertices_[3 * k + 1] = y;
      vertices_[3 * k + 2] = f.z_m[k];
    }
  }
  // Tiles of at most max_tile posts per side, sharing their border posts.
  const int step = max_tile - 1;
  for (int i = 0; i < f.rows - 1; i += step) {
    for (int j = 0; j < f.cols - 1; j += step) {
      RTCGrid g;
      g.startVertexID = static_cast<unsigned>(f.index(i, j));
      g.stride = static_cast<unsigned>(f.cols);
      g.width = static_cast<unsigned short>(std::min(max_tile, f.cols - j));
      g.height = static_cast<unsigned short>(std::min(max_tile, f.rows - i));
      grids_.push_back(g);
    }
  }
  tiles_ = static_cast<int>(grids_.size());
  scene_ = rtcNewScene(device_.get());
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);  // watertight: no ray slips between triangles
  RTCGeometry geom = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_GRID);
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices_.data(), 0, 3 * sizeof(float),
                             n);
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID, grids_.data(), 0, sizeof(RTCGrid),
                             grids_.size());
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);  // the scene holds the reference now
  rtcCommitScene(scene_);
  device_.throw_if_error("building the Embree scene of a " + std::to_string(f.cols) + " x " + std::to_string(f.rows) +
                         " height field");
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
}

RayHit EmbreeScene::intersect(const Vec3& o, const Vec3& d, double tnear_m, double tfar_m) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = make_rayhit(o, d, tnear_m, tfar_m);
  rtcIntersect1(scene_, &ctx, &rh);
  RayHit out;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.t_m = rh.ray.tfar;
  Vec3 n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  if (n.z() < 0.0) n = -n;
  out.normal = n.normalized();
  return out;
}

bool EmbreeScene::occluded(const Vec3& o, const Vec3& d, double tnear_m, double tfar_m) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r = make_ray(o, d, tnear_m, tfar_m);
  rtcOccluded1(scene_, &ctx, &r);
  return r.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

void EmbreeScene::intersect16(const int* valid, RTCRayHit16& rays) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect16(valid, scene_, &ctx, &rays);
}

void EmbreeScene::occluded16(const int* valid, RTCRay16& rays, bool coherent) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded16(valid, scene_, &ctx, &rays);
}

}  // namespace pinpoint
