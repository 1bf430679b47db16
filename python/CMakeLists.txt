# python/: the Python module `pinpoint` (pybind11): the simulator, the camera, the flight
# module and the baselines wrapped for Python at C++ speed with the same bits. It sits at
# the level of tools/ and only wraps the libraries below it (docs/python.md).
pybind11_add_module(pinpoint_python MODULE module.cpp convert.cpp env.cpp vec_env.cpp guidance.cpp)
# build/<preset>/python/pinpoint.cpython-*.so: PYTHONPATH=build/release/python
set_target_properties(pinpoint_python PROPERTIES OUTPUT_NAME pinpoint
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(pinpoint_python PRIVATE pinpoint_app pinpoint_guidance pinpoint_world pinpoint_optimal pinpoint_train)
pinpoint_warnings(pinpoint_python)
# cmake --install: beside Debian's own modules under the prefix (/usr/local/lib/python3/dist-packages
# is on the system interpreter's path).
install(TARGETS pinpoint_python LIBRARY DESTINATION lib/python3/dist-packages)

# The pytest suites (tests/python/, one file a module part) and the example at a tiny
# size. Tests write only under the build folder; the same-bits test runs the pinpoint
# command of this build.
if(PINPOINT_BUILD_TESTS)
  set(_py_env PYTHONPATH=${PROJECT_BINARY_DIR}/python PINPOINT_BIN=$<TARGET_FILE:pinpoint>
      PINPOINT_TEST_OUT=${PROJECT_BINARY_DIR}/python_test_out PYTHONDONTWRITEBYTECODE=1)
  foreach(part env vec_env guidance same_bits onnx)
    add_test(NAME python.${part}
             COMMAND ${CMAKE_COMMAND} -E env ${_py_env}
                     ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python/test_${part}.py)
    set_tests_properties(python.${part} PROPERTIES TIMEOUT 600)
  endforeach()
  add_test(NAME python.example_random_rollout
           COMMAND ${CMAKE_COMMAND} -E env ${_py_env}
                   ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/random_rollout.py --envs 3 --steps 40 --threads 2)
  set_tests_properties(python.example_random_rollout PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "steps/s")
  # Behaviour cloning in PyTorch, through ONNX into a checkpoint flown by pinpoint eval, at
  # a tiny size; skipped (exit 77) without python3-torch.
  add_test(NAME python.example_bc_onnx
           COMMAND ${CMAKE_COMMAND} -E env ${_py_env}
                   ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/bc_onnx.py --envs 2 --iterations 2
                   --steps 20 --epochs 2 --eval-episodes 2 --threads 1 --config ${PROJECT_SOURCE_DIR}/tests/data/train_tiny.toml
                   --pinpoint $<TARGET_FILE:pinpoint> --out ${PROJECT_BINARY_DIR}/python_test_out/bc_onnx)
  set_tests_properties(python.example_bc_onnx PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77
                       PASS_REGULAR_EXPRESSION "imported and flown by pinpoint eval: 2 episodes")
endif()
