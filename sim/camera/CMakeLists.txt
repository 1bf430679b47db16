# sim/camera/: the down-looking camera. Pinhole model, lunar photometry, the reference
# (Embree) and fast (radiance map + SAT) render paths, PNG output and the camera Sensor.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(pinpoint_camera STATIC
  photometry.cpp
  radiance_map.cpp
  renderer.cpp
  image_io.cpp
  camera_sensor.cpp
)
target_include_directories(pinpoint_camera PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(pinpoint_camera SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pinpoint_camera PUBLIC pinpoint_terrain PRIVATE ${OpenCV_LIBS})
pinpoint_warnings(pinpoint_camera)

pinpoint_add_test(NAME test_photometry SOURCES test_photometry.cpp LIBS pinpoint_camera)
pinpoint_add_test(NAME test_camera SOURCES test_camera.cpp LIBS pinpoint_camera)
pinpoint_add_benchmark(NAME bench_camera SOURCES bench_camera.cpp LIBS pinpoint_camera)
