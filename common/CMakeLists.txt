# common/: what every host module uses - the random generator, the input error, number
# formatting, reading a whole file, writing files and output folders atomically, the CSV
# dialect, the TOML parameter tables. Depends on nothing else in the repository.
add_library(pinpoint_common STATIC rng.cpp format.cpp file.cpp output_files.cpp csv.cpp toml_table.cpp)
target_include_directories(pinpoint_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinpoint_common PRIVATE tomlplusplus::tomlplusplus)
pinpoint_warnings(pinpoint_common)

pinpoint_add_test(NAME test_rng SOURCES test_rng.cpp LIBS pinpoint_common)
pinpoint_add_test(NAME test_common SOURCES test_common.cpp LIBS pinpoint_common)
pinpoint_add_test(NAME test_output_files SOURCES test_output_files.cpp LIBS pinpoint_common)
pinpoint_add_test(NAME test_csv SOURCES test_csv.cpp LIBS pinpoint_common)
