#include "sim/terrain/dtm_import.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "common/error.hpp"

namespace pinpoint {
namespace {

std::string last_gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  return (m && *m) ? std::string(" (GDAL: ") + m + ")" : std::string();
}

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};

// Fills nodata posts (valid[k] == 0) from the mean of their valid 4-neighbours, sweeping
// until nothing is left; at most rows + cols sweeps (a hole can be no wider).
size_t fill_nodata(std::vector<float>& z, std::vector<unsigned char>& valid, int rows, int cols) {
  size_t filled = 0;
  std::vector<size_t> todo;
  for (int sweep = 0; sweep < rows + cols; ++sweep) {
    todo.clear();
    std::vector<float> next_vals;
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        const size_t k = static_cast<size_t>(i) * cols + j;
        if (valid[k]) continue;
        double s = 0.0;
        int n = 0;
        auto take = [&](int ii, int jj) {
          if (ii < 0 || jj < 0 || ii >= rows || jj >= cols) return;
          const size_t q = static_cast<size_t>(ii) * cols + jj;
          if (valid[q]) s += z[q], ++n;
        };
        take(i - 1, j), take(i + 1, j), take(i, j - 1), take(i, j + 1);
        if (n > 0) {
          todo.push_back(k);
          next_vals.push_back(static_cast<float>(s / n));
        }
      }
    }
    if (todo.empty()) break;
    for (size_t t = 0; t < todo.size(); ++t) {
      z[todo[t]] = next_vals[t];
      valid[todo[t]] = 1;
    }
    filled += todo.size();
  }
  return filled;
}

// The post spacing in metres from the geotransform and the spatial reference (a
// geographic grid through the body's radius at the centre latitude), with the projection.
void post_spacing(GDALDataset& ds, const double gt[6], const std::string& path, DtmInfo& info) {
  const OGRSpatialReference* srs = ds.GetSpatialRef();
  double sx_m = gt[1], sy_m = -gt[5];
  if (srs && srs->IsGeographic()) {
    info.geographic = true;
    const double r_m = srs->GetSemiMajor();
    const double lat_c = gt[3] + gt[5] * 0.5 * info.raster_rows;
    if (!(r_m > 0.0) || std::abs(lat_c) > 89.0)
      throw InputError(path + ": geographic grid without a usable body radius or too close to a pole");
    const double deg = M_PI / 180.0;
    sx_m = gt[1] * deg * r_m * std::cos(lat_c * deg);
    sy_m = -gt[5] * deg * r_m;
  } else if (srs && srs->IsProjected()) {
    const double unit = srs->GetLinearUnits();
    sx_m *= unit;
    sy_m *= unit;
  }
  if (srs) {
    char* proj4 = nullptr;
    if (srs->exportToProj4(&proj4) == OGRERR_NONE && proj4) info.projection = proj4;
    CPLFree(proj4);
  }
  info.post_x_m = sx_m;
  info.post_y_m = sy_m;
}

// The height band with its nodata posts filled from their neighbours.
std::vector<float> read_heights(GDALDataset& ds, const std::string& path, DtmInfo& info) {
  GDALRasterBand* band = ds.GetRasterBand(1);
  const int cols = info.raster_cols, rows = info.raster_rows;
  std::vector<float> raw(static_cast<size_t>(rows) * static_cast<size_t>(cols));
  if (band->RasterIO(GF_Read, 0, 0, cols, rows, raw.data(), cols, rows, GDT_Float32, 0, 0) != CE_None) {
    throw InputError(path + ": cannot read the height band (corrupt or truncated file?)" + last_gdal_error());
  }
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  std::vector<unsigned char> valid(raw.size(), 1);
  size_t n_valid = 0;
  for (size_t k = 0; k < raw.size(); ++k) {
    const bool ok = std::isfinite(raw[k]) &&
                    !(has_nodata && static_cast<double>(raw[k]) == static_cast<double>(static_cast<float>(nodata))) &&
                    std::abs(raw[k]) < 1e7f;
    valid[k] = ok ? 1 : 0;
    n_valid += ok ? 1 : 0;
  }
  if (n_valid == 0) throw InputError(path + ": every post is nodata (nodata value " + std::to_string(nodata) + ")");
  info.nodata_filled = fill_nodata(raw, valid, rows, cols);
  return raw;
}

// Square posts: the file's spacing when square (to 0.1 %), else bilinearly resampled to
// the smaller one. Output row 0 = south (raster row rows-1).
HeightField square_posts(const std::vector<float>& raw, DtmInfo& info) {
  const int cols = info.raster_cols, rows = info.raster_rows;
  const double sx_m = info.post_x_m, sy_m = info.post_y_m;
  HeightField f;
  const double post = std::min(sx_m, sy_m);
  const bool square = std::abs(sx_m - sy_m) <= 1e-3 * post;
  info.resampled = !square;
  f.post_m = square ? sx_m : post;
  const double width_m = (cols - 1) * sx_m, height_m = (rows - 1) * sy_m;
  f.cols = square ? cols : static_cast<int>(std::floor(width_m / post + 1e-9)) + 1;
  f.rows = square ? rows : static_cast<int>(std::floor(height_m / post + 1e-9)) + 1;
  f.x0_m = 0.0;
  f.y0_m = 0.0;
  f.z_m.resize(static_cast<size_t>(f.rows) * static_cast<size_t>(f.cols));
  auto v = [&](int r, int c) { return static_cast<double>(raw[static_cast<size_t>(r) * cols + c]); };
  for (int i = 0; i < f.rows; ++i) {
    const double ry = (rows - 1) - (square ? i : i * post / sy_m);  // raster row (north = 0)
    const int r0 = std::clamp(static_cast<int>(std::floor(ry)), 0, rows - 2);
    const double fy = ry - r0;
    for (int j = 0; j < f.cols; ++j) {
      const double rx = square ? j : j * post / sx_m;
      const int c0 = std::clamp(static_cast<int>(std::floor(rx)), 0, cols - 2);
      const double fx = rx - c0;
      const double z = (1 - fy) * ((1 - fx) * v(r0, c0) + fx * v(r0, c0 + 1)) +
                       fy * ((1 - fx) * v(r0 + 1, c0) + fx * v(r0 + 1, c0 + 1));
      f.z_m[f.index(i, j)] = static_cast<float>(z);
    }
  }
  return f;
}

}  // namespace

HeightField load_dtm(const std::string& path, DtmInfo* info_out) {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
  CPLErrorReset();
  CPLPushErrorHandler(CPLQuietErrorHandler);
  struct PopHandler {
    ~PopHandler() { CPLPopErrorHandler(); }
  } pop;

  std::unique_ptr<GDALDataset, DatasetCloser> ds(static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly)));
  if (!ds) throw InputError(path + ": cannot open as a raster DTM" + last_gdal_error());
  DtmInfo info;
  info.path = path;
  info.driver = ds->GetDriver() ? ds->GetDriver()->GetDescription() : "?";
  info.raster_cols = ds->GetRasterXSize();
  info.raster_rows = ds->GetRasterYSize();
  if (ds->GetRasterCount() < 1) throw InputError(path + ": raster has no band");
  if (info.raster_cols < 2 || info.raster_rows < 2) {
    throw InputError(path + ": raster of " + std::to_string(info.raster_cols) + " x " +
                     std::to_string(info.raster_rows) + " posts is too small (need 2 x 2)");
  }
  double gt[6];
  if (ds->GetGeoTransform(gt) != CE_None) throw InputError(path + ": no geotransform (post spacing unknown)");
  if (gt[2] != 0.0 || gt[4] != 0.0) throw InputError(path + ": rotated geotransform is not supported");
  if (!(gt[1] > 0.0) || !(gt[5] < 0.0))
    throw InputError(path + ": geotransform must run east and south (got pixel size " + std::to_string(gt[1]) + ", " +
                     std::to_string(gt[5]) + ")");
  post_spacing(*ds, gt, path, info);
  HeightField f = square_posts(read_heights(*ds, path, info), info);
  validate_height_field(f, path);
  if (info_out) *info_out = info;
  return f;
}

}  // namespace pinpoint
