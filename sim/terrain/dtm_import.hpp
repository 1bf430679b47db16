// Real digital terrain models through GDAL: LROC NAC float32 GeoTIFFs and anything else
// GDAL reads (PDS, ISIS cubes, ...). Band 1 holds heights in metres.
//  - post spacing and projection come from the file's geotransform and CRS: projected
//    grids keep their linear unit (converted to metres), geographic (lon/lat) grids are
//    converted to metres on the CRS's sphere/ellipsoid semi-major axis at the raster's
//    centre latitude (local equirectangular; fine for the few km of a landing site);
//  - rotated geotransforms are refused; non-square posts (e.g. geographic grids away from
//    the equator) are resampled bilinearly to square posts of the smaller spacing;
//  - nodata posts are filled from their valid neighbours (bounded iterative averaging);
//    a raster that is all nodata, corrupt, truncated or of a wrong size is an InputError
//    naming the file.
// The result follows the HeightField conventions (row 0 = south): the raster is flipped
// so that +y is north and +x east.
#pragma once
#include <string>

#include "sim/terrain/height_field.hpp"

namespace pinpoint {

struct DtmInfo {
  std::string path;
  std::string driver;
  int raster_cols = 0, raster_rows = 0;
  double post_x_m = 0.0, post_y_m = 0.0;  // file spacing in metres (before resampling)
  bool geographic = false;
  bool resampled = false;
  size_t nodata_filled = 0;
  std::string projection;  // PROJ string or WKT of the CRS
};

// Reads the DTM; the returned field has x0 = y0 = 0 at the south-west post (the caller
// places it in the target frame) and the file's heights in metres.
HeightField load_dtm(const std::string& path, DtmInfo* info = nullptr);

}  // namespace pinpoint
