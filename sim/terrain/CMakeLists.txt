# sim/terrain/: the ground. Height fields, the procedural lunar terrain, GDAL DTM import,
# the Embree scene and the Surface the sensors see.
find_package(embree 3 REQUIRED)
find_package(GDAL REQUIRED)
add_library(pinpoint_terrain STATIC
  height_field.cpp
  procedural.cpp
  dtm_import.cpp
  embree_scene.cpp
  terrain.cpp
)
target_include_directories(pinpoint_terrain PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinpoint_terrain PUBLIC pinpoint_sim embree PRIVATE GDAL::GDAL)
pinpoint_warnings(pinpoint_terrain)

pinpoint_add_test(NAME test_terrain SOURCES test_terrain.cpp LIBS pinpoint_terrain)
pinpoint_add_test(NAME test_dtm_import SOURCES test_dtm_import.cpp LIBS pinpoint_terrain GDAL::GDAL)
pinpoint_add_test(NAME test_embree_scene SOURCES test_embree_scene.cpp LIBS pinpoint_terrain)
