# ground/onnx/: the flight network as an ONNX graph of one step and back (the protobuf
# wire format written and parsed by hand: no new dependency), for PyTorch and other
# ONNX tools (docs/python.md, "ONNX").
add_library(pinpoint_onnx STATIC protobuf.cpp onnx_model.cpp policy_graph.cpp onnx_checkpoint.cpp)
target_include_directories(pinpoint_onnx PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinpoint_onnx PUBLIC pinpoint_train pinpoint_nn pinpoint_flight_headers)
pinpoint_warnings(pinpoint_onnx)

pinpoint_add_test(NAME test_onnx_wire SOURCES test_onnx_wire.cpp LIBS pinpoint_onnx)
pinpoint_add_test(NAME test_onnx_policy SOURCES test_onnx_policy.cpp LIBS pinpoint_onnx pinpoint_flight)
