// Embree ownership for a height field: one RAII owner per Embree object (device, scene),
// an error callback on the device that turns any Embree error into an exception at the
// failing call, one helper that fills a ray completely, and the height field as
// RTC_GEOMETRY_TYPE_GRID primitives (tiles of at most 32767 x 32767 posts that share
// their border posts). The vertex buffer is ours (shared with Embree) and carries
// padding so that Embree's last 16-byte load stays inside the allocation.
// After construction the scene is read-only; rtcIntersect1/rtcOccluded1 on it are
// thread-safe, so one scene serves every worker thread.
#pragma once
#include <embree3/rtcore.h>

#include <mutex>
#include <string>
#include <vector>

#include "sim/terrain/height_field.hpp"
#include "sim/vec.hpp"

namespace pinpoint {

class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDevice get() const { return device_; }
  // Throws std::runtime_error naming `what` and the first error Embree reported through
  // the device's error callback since the last call (no-op when none).
  void throw_if_error(const std::string& what);

 private:
  static void on_error(void* self, RTCError code, const char* message);
  RTCDevice device_ = nullptr;
  std::mutex mutex_;
  std::string error_;
};

// A ray with every field set: origin, unit (or any) direction, [tnear, tfar], mask,
// flags, time, and the hit reset to "no hit".
RTCRayHit make_rayhit(const Vec3& origin_m, const Vec3& dir, double tnear_m, double tfar_m);
RTCRay make_ray(const Vec3& origin_m, const Vec3& dir, double tnear_m, double tfar_m);
// The same for lane k of a 16-wide packet (every field of the lane set).
void set_ray16_lane(RTCRay16& rays, int k, const Vec3& origin_m, const Vec3& dir, double tnear_m, double tfar_m);

struct RayHit {
  bool hit = false;
  double t_m = 0.0;             // distance along the (unit) direction
  Vec3 normal = Vec3::UnitZ();  // unit geometric normal facing up (+z)
};

class EmbreeScene {
 public:
  // max_tile: largest grid tile side in posts (Embree allows 32767; tests use small
  // tiles to exercise the seams).
  explicit EmbreeScene(const HeightField& field, int max_tile = 32767);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Nearest hit along dir (need not be unit; t_m is then in units of |dir|).
  RayHit intersect(const Vec3& origin_m, const Vec3& dir, double tnear_m, double tfar_m) const;
  // True when anything lies on the segment [tnear, tfar].
  bool occluded(const Vec3& origin_m, const Vec3& dir, double tnear_m, double tfar_m) const;
  // 16-wide packets (valid lanes listed in `valid`, -1 valid / 0 invalid). coherent:
  // hint that the rays are nearly parallel with nearby origins (Embree's coherent mode).
  void intersect16(const int* valid, RTCRayHit16& rays) const;
  void occluded16(const int* valid, RTCRay16& rays, bool coherent = false) const;
  int tiles() const { return tiles_; }
  RTCScene get() const { return scene_; }

 private:
  EmbreeDevice device_;
  RTCScene scene_ = nullptr;
  std::vector<float> vertices_;  // x, y, z per post + padding
  std::vector<RTCGrid> grids_;
  int tiles_ = 0;
};

}  // namespace pinpoint
