#include "sim/terrain/dtm_import.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "sim/error.hpp"
#include "sim/terrain/terrain.hpp"

using namespace pinpoint;

namespace {
const std::string kDir = std::string(PINPOINT_SHARED_DIR) + "/data/dtm/";
const std::string kSouthPole = kDir + "southpole_85S_lro_nac_asp_dem_450x405.tif";
const std::string kApollo15 = kDir + "apollo15_palus_putredinis_dem_200x200.tif";

std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("pinpoint_dtm_" + std::to_string(::getpid()) + "_" + name)).string();
}

// Writes a small float32 GeoTIFF (projected, 5 m posts) with the given values.
void write_tiff(const std::string& path, int cols, int rows, const std::vector<float>& v, bool with_nodata, double nodata) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDataset* ds = drv->Create(path.c_str(), cols, rows, 1, GDT_Float32, nullptr);
  double gt[6] = {1000.0, 5.0, 0.0, 2000.0, 0.0, -5.0};
  ds->SetGeoTransform(gt);
  if (with_nodata) ds->GetRasterBand(1)->SetNoDataValue(nodata);
  if (ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, cols, rows, const_cast<float*>(v.data()), cols, rows, GDT_Float32, 0, 0) != CE_None) std::abort();
  GDALClose(ds);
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
}  // namespace

TEST(DtmImport, LrocNacGeoTiffKeepsItsPostsAndHeights) {
  DtmInfo info;
  const HeightField f = load_dtm(kSouthPole, &info);
  EXPECT_EQ(info.raster_cols, 450);
  EXPECT_EQ(info.raster_rows, 405);
  EXPECT_EQ(f.cols, 450);
  EXPECT_EQ(f.rows, 405);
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

TEST(DtmImport, RowZeroIsSouth) {
  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(kSouthPole.c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  float sw = 0.0f, ne = 0.0f;
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 404, 1, 1, &sw, 1, 1, GDT_Float32, 0, 0), CE_None);
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 449, 0, 1, 1, &ne, 1, 1, GDT_Float32, 0, 0), CE_None);
  GDALClose(ds);
  const HeightField f = load_dtm(kSouthPole);
  EXPECT_EQ(f.at(0, 0), sw);
  EXPECT_EQ(f.at(404, 449), ne);
}

TEST(DtmImport, GeographicGridIsConvertedToMetresAndResampledToSquarePosts) {
  DtmInfo info;
  const HeightField f = load_dtm(kApollo15, &info);
  EXPECT_TRUE(info.geographic);
  EXPECT_TRUE(info.resampled);
  EXPECT_NEAR(info.post_x_m, 34.29, 0.05);
  EXPECT_NEAR(info.post_y_m, 38.19, 0.05);
  EXPECT_NEAR(f.post_m, info.post_x_m, 1e-9);
  EXPECT_NEAR((f.cols - 1) * f.post_m, 199 * info.post_x_m, 1e-6);
  EXPECT_NEAR((f.rows - 1) * f.post_m, 199 * info.post_y_m, f.post_m);
  const HeightStats s = height_stats(f);
  EXPECT_GE(s.min_m, -2149.69);
  EXPECT_LE(s.max_m, -2099.36);
}

TEST(DtmImport, NodataIsFilledAndAllNodataIsRefused) {
  const std::string p = tmp_path("holes.tif");
  std::vector<float> v(8 * 6, 10.0f);
  v[2 * 8 + 3] = -9999.0f;
  v[2 * 8 + 4] = -9999.0f;
  write_tiff(p, 8, 6, v, true, -9999.0);
  DtmInfo info;
  const HeightField f = load_dtm(p, &info);
  EXPECT_EQ(info.nodata_filled, 2u);
  for (float z : f.z_m) EXPECT_FLOAT_EQ(z, 10.0f);
  EXPECT_DOUBLE_EQ(f.post_m, 5.0);

  std::fill(v.begin(), v.end(), -9999.0f);
  write_tiff(p, 8, 6, v, true, -9999.0);
  const std::string e = error_of([&] { load_dtm(p); });
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("nodata"), std::string::npos) << e;
  std::filesystem::remove(p);
}

TEST(DtmImport, CorruptTruncatedMissingAndTooSmallFilesAreClearErrors) {
  const std::string missing = kDir + "no_such_file.tif";
  EXPECT_NE(error_of([&] { load_dtm(missing); }).find(missing), std::string::npos);

  const std::string garbage = tmp_path("garbage.tif");
  std::ofstream(garbage) << "this is not a raster\n";
  EXPECT_NE(error_of([&] { load_dtm(garbage); }).find(garbage), std::string::npos);

  const std::string truncated = tmp_path("truncated.tif");
  {
    std::ifstream in(kSouthPole, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(truncated, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  const std::string e = error_of([&] { load_dtm(truncated); });
  EXPECT_NE(e.find(truncated), std::string::npos) << "no error naming the file for a truncated DTM: '" << e << "'";

  const std::string tiny = tmp_path("tiny.tif");
  write_tiff(tiny, 1, 5, std::vector<float>(5, 1.0f), false, 0.0);
  EXPECT_NE(error_of([&] { load_dtm(tiny); }).find("too small"), std::string::npos);
  for (const auto& p : {garbage, truncated, tiny}) std::filesystem::remove(p);
}

TEST(DtmImport, ConfiguredDtmTerrainIsCentredUnderTheTarget) {
  Config c;
  c.terrain.source = "dtm";
  c.terrain.dtm_path = kSouthPole;
  TerrainSetup setup;
  const auto t = make_terrain(c, &setup);
  EXPECT_NEAR(t->field().x0_m, -0.5 * 449 * t->field().post_m, 1e-9);
  EXPECT_NEAR(t->stats().mean_m, -1000.0, 1e-3);
  EXPECT_NE(setup.description.find("450x405"), std::string::npos) << setup.description;
  EXPECT_NEAR(t->ground_z_m(0.0, 0.0), t->field().height_at(0.0, 0.0), 2e-3);
}
