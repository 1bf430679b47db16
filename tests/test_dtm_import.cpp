// sim/terrain/dtm_import: GeoTIFFs written at test time with GDAL (projected and
// geographic lunar grids, known heights, row order, nodata, damaged files), so that the
// tests need nothing outside the repository. A real LROC NAC DTM is checked too when
// PINPOINT_DTM_DIR names a folder holding it; otherwise that test is skipped.
#include "sim/terrain/dtm_import.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/error.hpp"
#include "sim/terrain/terrain.hpp"

using namespace pinpoint;

namespace {
// Lunar CRSs on the IAU sphere: south polar stereographic (as LROC NAC polar DTMs) and
// plain longitude/latitude.
const char* const kMoonPolarStereo = "+proj=stere +lat_0=-90 +lon_0=0 +k=1 +x_0=0 +y_0=0 +R=1737400 +units=m +no_defs";
const char* const kMoonLonLat = "+proj=longlat +R=1737400 +no_defs";
constexpr double kMoonR = 1737400.0;

std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("pinpoint_dtm_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

struct Grid {
  int cols = 0, rows = 0;
  double gt[6] = {0, 1, 0, 0, 0, -1};
  const char* proj4 = nullptr;  // none: no CRS
  bool with_nodata = false;
  double nodata = 0.0;
};

// Writes a float32 GeoTIFF, raster row 0 first (north), v[row * cols + col].
void write_tiff(const std::string& path, const Grid& g, const std::vector<float>& v) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDataset* ds = drv->Create(path.c_str(), g.cols, g.rows, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr) << path;
  double gt[6];
  std::copy(g.gt, g.gt + 6, gt);
  ds->SetGeoTransform(gt);
  if (g.proj4) {
    OGRSpatialReference srs;
    ASSERT_EQ(srs.importFromProj4(g.proj4), OGRERR_NONE) << g.proj4;
    ds->SetSpatialRef(&srs);
  }
  if (g.with_nodata) ds->GetRasterBand(1)->SetNoDataValue(g.nodata);
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, g.cols, g.rows, const_cast<float*>(v.data()), g.cols, g.rows,
                                           GDT_Float32, 0, 0),
            CE_None);
  GDALClose(ds);
}

// Projected 1.25 m posts, 90 x 70, heights -1100 + 0.1 * row + 0.01 * col (row 0 north).
Grid projected_grid() {
  Grid g;
  g.cols = 90;
  g.rows = 70;
  const double gt[6] = {-30000.0, 1.25, 0.0, 42000.0, 0.0, -1.25};
  std::copy(gt, gt + 6, g.gt);
  g.proj4 = kMoonPolarStereo;
  return g;
}
float projected_height(int row, int col) { return static_cast<float>(-1100.0 + 0.1 * row + 0.01 * col); }
std::vector<float> projected_values(const Grid& g) {
  std::vector<float> v(static_cast<size_t>(g.cols) * g.rows);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) v[static_cast<size_t>(r) * g.cols + c] = projected_height(r, c);
  }
  return v;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class TmpFiles {
 public:
  ~TmpFiles() {
    for (const auto& p : paths_) std::filesystem::remove(p);
  }
  std::string add(const std::string& name) {
    paths_.push_back(tmp_path(name));
    return paths_.back();
  }

 private:
  std::vector<std::string> paths_;
};
}  // namespace

TEST(DtmImport, ProjectedGeoTiffKeepsItsPostsAndHeights) {
  TmpFiles tmp;
  const std::string p = tmp.add("projected.tif");
  const Grid g = projected_grid();
  write_tiff(p, g, projected_values(g));
  DtmInfo info;
  const HeightField f = load_dtm(p, &info);
  EXPECT_EQ(info.raster_cols, 90);
  EXPECT_EQ(info.raster_rows, 70);
  EXPECT_EQ(f.cols, 90);
  EXPECT_EQ(f.rows, 70);
  EXPECT_FALSE(info.geographic);
  EXPECT_FALSE(info.resampled);
  EXPECT_DOUBLE_EQ(f.post_m, 1.25);
  EXPECT_NE(info.projection.find("stere"), std::string::npos) << info.projection;
  const HeightStats s = height_stats(f);
  EXPECT_FLOAT_EQ(static_cast<float>(s.min_m), projected_height(0, 0));
  EXPECT_FLOAT_EQ(static_cast<float>(s.max_m), projected_height(69, 89));
  EXPECT_NEAR(s.mean_m, -1100.0 + 0.1 * 34.5 + 0.01 * 44.5, 1e-3);
  EXPECT_EQ(info.nodata_filled, 0u);
}

TEST(DtmImport, RowZeroIsSouth) {
  TmpFiles tmp;
  const std::string p = tmp.add("rows.tif");
  const Grid g = projected_grid();
  write_tiff(p, g, projected_values(g));
  const HeightField f = load_dtm(p);
  // Field row 0 (south) is the raster's last row; field column 0 (west) its first column.
  EXPECT_EQ(f.at(0, 0), projected_height(69, 0));
  EXPECT_EQ(f.at(69, 89), projected_height(0, 89));
  EXPECT_EQ(f.at(10, 20), projected_height(59, 20));
}

TEST(DtmImport, GeographicGridIsConvertedToMetresAndResampledToSquarePosts) {
  TmpFiles tmp;
  const std::string p = tmp.add("geographic.tif");
  Grid g;
  g.cols = 60;
  g.rows = 50;
  const double d = 0.001;                             // degrees per post, both ways
  const double gt[6] = {3.6, d, 0.0, 26.2, 0.0, -d};  // near Apollo 15, 26 N
  std::copy(gt, gt + 6, g.gt);
  g.proj4 = kMoonLonLat;
  std::vector<float> v(static_cast<size_t>(g.cols) * g.rows);
  for (size_t k = 0; k < v.size(); ++k)
    v[k] = static_cast<float>(-2120.0 + 0.5 * std::sin(0.1 * static_cast<double>(k)));
  write_tiff(p, g, v);
  DtmInfo info;
  const HeightField f = load_dtm(p, &info);
  EXPECT_TRUE(info.geographic);
  EXPECT_TRUE(info.resampled);
  const double deg = M_PI / 180.0;
  const double lat_c = 26.2 - d * 0.5 * g.rows;
  EXPECT_NEAR(info.post_x_m, d * deg * kMoonR * std::cos(lat_c * deg), 1e-6);
  EXPECT_NEAR(info.post_y_m, d * deg * kMoonR, 1e-6);
  EXPECT_NEAR(f.post_m, info.post_x_m, 1e-9);  // the smaller spacing
  EXPECT_NEAR((f.cols - 1) * f.post_m, 59 * info.post_x_m, 1e-6);
  EXPECT_NEAR((f.rows - 1) * f.post_m, 49 * info.post_y_m, f.post_m);
  const HeightStats s = height_stats(f);
  EXPECT_GE(s.min_m, -2120.5 - 1e-3);
  EXPECT_LE(s.max_m, -2119.5 + 1e-3);
}

TEST(DtmImport, NodataIsFilledAndAllNodataIsRefused) {
  TmpFiles tmp;
  const std::string p = tmp.add("holes.tif");
  Grid g;
  g.cols = 8;
  g.rows = 6;
  const double gt[6] = {1000.0, 5.0, 0.0, 2000.0, 0.0, -5.0};
  std::copy(gt, gt + 6, g.gt);
  g.with_nodata = true;
  g.nodata = -9999.0;
  std::vector<float> v(8 * 6, 10.0f);
  v[2 * 8 + 3] = -9999.0f;
  v[2 * 8 + 4] = -9999.0f;
  write_tiff(p, g, v);
  DtmInfo info;
  const HeightField f = load_dtm(p, &info);
  EXPECT_EQ(info.nodata_filled, 2u);
  for (float z : f.z_m) EXPECT_FLOAT_EQ(z, 10.0f);
  EXPECT_DOUBLE_EQ(f.post_m, 5.0);

  std::fill(v.begin(), v.end(), -9999.0f);
  write_tiff(p, g, v);
  const std::string e = error_of([&] { load_dtm(p); });
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("nodata"), std::string::npos) << e;
}

TEST(DtmImport, CorruptTruncatedMissingAndTooSmallFilesAreClearErrors) {
  TmpFiles tmp;
  const std::string missing = tmp_path("no_such_file.tif");
  EXPECT_NE(error_of([&] { load_dtm(missing); }).find(missing), std::string::npos);

  const std::string garbage = tmp.add("garbage.tif");
  std::ofstream(garbage) << "this is not a raster\n";
  EXPECT_NE(error_of([&] { load_dtm(garbage); }).find(garbage), std::string::npos);

  const std::string whole = tmp.add("whole.tif");
  const Grid g = projected_grid();
  write_tiff(whole, g, projected_values(g));
  const std::string truncated = tmp.add("truncated.tif");
  {
    std::ifstream in(whole, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(truncated, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  const std::string e = error_of([&] { load_dtm(truncated); });
  EXPECT_NE(e.find(truncated), std::string::npos) << "no error naming the file for a truncated DTM: '" << e << "'";

  const std::string tiny = tmp.add("tiny.tif");
  Grid t;
  t.cols = 1;
  t.rows = 5;
  write_tiff(tiny, t, std::vector<float>(5, 1.0f));
  EXPECT_NE(error_of([&] { load_dtm(tiny); }).find("too small"), std::string::npos);
}

TEST(DtmImport, ConfiguredDtmTerrainIsCentredUnderTheTarget) {
  TmpFiles tmp;
  const std::string p = tmp.add("site.tif");
  const Grid g = projected_grid();
  write_tiff(p, g, projected_values(g));
  Config c;
  c.terrain.source = "dtm";
  c.terrain.dtm_path = p;
  TerrainSetup setup;
  const auto t = make_terrain(c, &setup);
  EXPECT_NEAR(t->field().x0_m, -0.5 * 89 * t->field().post_m, 1e-9);
  EXPECT_NEAR(t->stats().mean_m, -c.target.height_above_ground_m, 1e-3);
  EXPECT_NE(setup.description.find("90x70"), std::string::npos) << setup.description;
  EXPECT_NEAR(t->ground_z_m(0.0, 0.0), t->field().height_at(0.0, 0.0), 2e-3);
}

// A real LROC NAC DTM (south pole, 450 x 405 posts of ~1.08 m, polar stereographic): run
// with PINPOINT_DTM_DIR=/path/to/folder holding southpole_85S_lro_nac_asp_dem_450x405.tif.
TEST(DtmImport, RealLrocNacDtmWhenAvailable) {
  const char* dir = std::getenv("PINPOINT_DTM_DIR");
  if (!dir || !*dir) GTEST_SKIP() << "PINPOINT_DTM_DIR is not set: no real LROC DTM to check";
  const std::string path = std::string(dir) + "/southpole_85S_lro_nac_asp_dem_450x405.tif";
  if (!std::filesystem::is_regular_file(path)) GTEST_SKIP() << path << " is absent: no real LROC DTM to check";
  DtmInfo info;
  const HeightField f = load_dtm(path, &info);
  EXPECT_EQ(info.raster_cols, 450);
  EXPECT_EQ(info.raster_rows, 405);
  EXPECT_FALSE(info.geographic);
  EXPECT_FALSE(info.resampled);
  EXPECT_NEAR(f.post_m, 1.0779, 1e-3);
  EXPECT_NE(info.projection.find("stere"), std::string::npos) << info.projection;
  const HeightStats s = height_stats(f);
  EXPECT_NEAR(s.min_m, -1112.553, 1e-3);
  EXPECT_NEAR(s.max_m, -1065.915, 1e-3);
  EXPECT_NEAR(s.mean_m, -1088.17, 0.01);
  EXPECT_EQ(info.nodata_filled, 0u);
}
