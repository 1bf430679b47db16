#include "nav/flight_map.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "common/format.hpp"
#include "sim/camera/pinhole.hpp"

namespace pinpoint::nav {
namespace {

struct Rect {
  double x0, y0, x1, y1;
};

// The ground the descents see: the initial box and the target, widened.
Rect seen_region(const Config& c, const FlightMapParams& p) {
  const double k = PinholeCamera::from(c.camera).k();
  const double h_max = c.initial.r_max_m.z() + c.target.height_above_ground_m;
  const double f = 0.5 * k * h_max + p.margin_m;
  return Rect{std::min(c.initial.r_min_m.x(), 0.0) - f, std::min(c.initial.r_min_m.y(), 0.0) - f,
              std::max(c.initial.r_max_m.x(), 0.0) + f, std::max(c.initial.r_max_m.y(), 0.0) + f};
}

// One flight level from reference level `l`: its pixel grid, cut to the region (and to a
// square around the target when wider than max_side), inside the reference image.
flight::TrnMapLevel cut_level(const MapLevel& ref, Rect r, int max_side) {
  const double res = ref.res_m;
  if ((r.x1 - r.x0) / res > max_side || (r.y1 - r.y0) / res > max_side) {
    const double half = 0.5 * max_side * res;
    const double cx = std::clamp(0.0, r.x0 + half, std::max(r.x0 + half, r.x1 - half));
    const double cy = std::clamp(0.0, r.y0 + half, std::max(r.y0 + half, r.y1 - half));
    r = Rect{std::max(r.x0, cx - half), std::max(r.y0, cy - half), std::min(r.x1, cx + half),
             std::min(r.y1, cy + half)};
  }
  const int q0 = std::max(0, static_cast<int>(std::floor((r.x0 - ref.x0_m) / res)));
  const int p0 = std::max(0, static_cast<int>(std::floor((r.y0 - ref.y0_m) / res)));
  const int q1 = std::min(ref.image.cols, static_cast<int>(std::ceil((r.x1 - ref.x0_m) / res)));
  const int p1 = std::min(ref.image.rows, static_cast<int>(std::ceil((r.y1 - ref.y0_m) / res)));
  flight::TrnMapLevel lv{};
  lv.res_m = static_cast<float>(res);
  lv.x0_m = static_cast<float>(ref.x0_m + q0 * res);
  lv.y0_m = static_cast<float>(ref.y0_m + p0 * res);
  lv.cols = static_cast<std::uint32_t>(std::max(0, q1 - q0));
  lv.rows = static_cast<std::uint32_t>(std::max(0, p1 - p0));
  return lv;
}

// The level's pixels: radiance codes and the quantised mean heights at the pixel centres.
void fill_level(const ReferenceMap& map, int l, flight::TrnMapLevel& lv, flight::TrnMapBlob& b) {
  const MapLevel& ref = map.level(l);
  const int q0 = static_cast<int>(std::lround((lv.x0_m - ref.x0_m) / ref.res_m));
  const int p0 = static_cast<int>(std::lround((lv.y0_m - ref.y0_m) / ref.res_m));
  std::vector<double> h(static_cast<size_t>(lv.cols) * lv.rows);
  for (std::uint32_t p = 0; p < lv.rows; ++p) {
    for (std::uint32_t q = 0; q < lv.cols; ++q) {
      const float v = ref.image.at<float>(p0 + static_cast<int>(p), q0 + static_cast<int>(q));
      b.radiance[lv.offset + p * lv.cols + q] =
          static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0f, 1.0f)));
      h[p * lv.cols + q] = map.ground_z_m(lv.x0_m + (q + 0.5) * ref.res_m, lv.y0_m + (p + 0.5) * ref.res_m, l);
    }
  }
  const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
  lv.height_base_m = static_cast<float>(*lo);
  lv.height_step_m = static_cast<float>(*hi > *lo ? (*hi - *lo) / 255.0 : 1.0);
  for (size_t i = 0; i < h.size(); ++i) {
    const double code = (h[i] - lv.height_base_m) / lv.height_step_m;
    b.height[lv.offset + i] = static_cast<std::uint8_t>(std::clamp(std::lround(code), 0L, 255L));
  }
}

}  // namespace

std::unique_ptr<flight::TrnMapBlob> build_flight_map(const ReferenceMap& map, const Config& c,
                                                     const FlightMapParams& p) {
  int l0 = 0;
  while (l0 < map.levels() && map.level(l0).res_m < p.finest_res_m - 1e-9) ++l0;
  if (l0 >= map.levels() || std::abs(map.level(l0).res_m - p.finest_res_m) > 1e-6)
    throw InputError("flight map: the reference map has no level of " + format_double(p.finest_res_m) +
                     " m pixels (nav.map_levels " + std::to_string(map.levels()) + ", post " +
                     format_double(map.level(0).res_m) + " m)");
  const int levels = std::min(flight::kTrnMaxLevels, map.levels() - l0);
  const Rect region = seen_region(c, p);
  auto b = std::make_unique<flight::TrnMapBlob>();
  b->magic = flight::kTrnMapMagic;
  b->version = flight::kTrnMapVersion;
  b->levels = static_cast<std::uint32_t>(levels);
  // The finest level shrinks (8 pixels at a time) until all levels fit the capacity.
  for (int side0 = p.max_side_px; side0 >= 32; side0 -= 8) {
    std::uint32_t offset = 0;
    for (int i = 0; i < levels; ++i) {
      b->level[i] = cut_level(map.level(l0 + i), region, i == 0 ? side0 : p.max_side_px);
      b->level[i].offset = offset;
      offset += b->level[i].cols * b->level[i].rows;
    }
    if (offset <= static_cast<std::uint32_t>(flight::kTrnMapCapacity)) {
      for (int i = 0; i < levels; ++i) fill_level(map, l0 + i, b->level[i], *b);
      b->crc = flight::trn_map_crc(*b);
      const flight::TrnMapStatus st = flight::trn_map_valid(*b);
      if (st != flight::TrnMapStatus::kOk)
        throw InputError(std::string("flight map: built map refused: ") + flight::to_string(st));
      return b;
    }
  }
  throw InputError("flight map: the region the descents see does not fit " + std::to_string(flight::kTrnMapCapacity) +
                   " pixels");
}

}  // namespace pinpoint::nav
