# nav/: terrain-relative navigation, the classical image-based baseline. The reference
# map (orthographic, the camera's photometry), map-relative localisation of frames on
# OpenCV, the Kalman filter (Eigen) and the guidance flying its estimate. Depends on
# sim/ (and sim/optimal/ for the adaptive law); flight/ never depends on it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(pinpoint_nav STATIC
  reference_map.cpp
  localiser.cpp
  nav_filter.cpp
  trn_guidance.cpp
  nav_profile.cpp
  flight_map.cpp
)
target_include_directories(pinpoint_nav PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(pinpoint_nav SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pinpoint_nav PUBLIC pinpoint_world pinpoint_optimal pinpoint_flight ${OpenCV_LIBS})
pinpoint_warnings(pinpoint_nav)

pinpoint_add_test(NAME test_reference_map SOURCES test_reference_map.cpp LIBS pinpoint_nav)
pinpoint_add_test(NAME test_localiser SOURCES test_localiser.cpp LIBS pinpoint_nav)
pinpoint_add_test(NAME test_nav_filter SOURCES test_nav_filter.cpp LIBS pinpoint_nav)
pinpoint_add_test(NAME test_trn_guidance SOURCES test_trn_guidance.cpp LIBS pinpoint_nav)
pinpoint_add_test(NAME test_nav_profile SOURCES test_nav_profile.cpp LIBS pinpoint_nav)
pinpoint_add_test(NAME test_flight_map SOURCES test_flight_map.cpp LIBS pinpoint_nav)
pinpoint_add_benchmark(NAME bench_nav SOURCES bench_nav.cpp LIBS pinpoint_nav)
