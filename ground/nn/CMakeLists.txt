# ground/nn/: batched forward/backward passes of the policy (CNN-GRU, the flight
# module's function) and the critic, on Eigen; header templates over the scalar
# (float to train, double for the gradient checks) plus the flight-blob conversion.
add_library(pinpoint_nn STATIC flight_blob.cpp)
target_include_directories(pinpoint_nn PUBLIC ${PROJECT_SOURCE_DIR})
# The flight module's header-only target (shapes, activations, weight blob); it carries
# -ffp-contract=off, so the float activations are evaluated in the order written.
target_link_libraries(pinpoint_nn PUBLIC pinpoint_flight_headers pinpoint_sim Eigen3::Eigen)
# Value-safe (no FP exceptions are observed; every result keeps its IEEE bits): lets GCC
# vectorise the branch-free tanh/sigmoid loops (activation.hpp; bit-identity tested).
set(PINPOINT_NN_FLAGS -fno-trapping-math)
target_compile_options(pinpoint_nn PUBLIC ${PINPOINT_NN_FLAGS})
pinpoint_warnings(pinpoint_nn)

pinpoint_add_test(NAME test_nn_gemm SOURCES test_nn_gemm.cpp LIBS pinpoint_nn)
pinpoint_add_test(NAME test_nn_layers SOURCES test_nn_layers.cpp LIBS pinpoint_nn pinpoint_sim)
pinpoint_add_test(NAME test_nn_gru SOURCES test_nn_gru.cpp LIBS pinpoint_nn pinpoint_sim)
pinpoint_add_test(NAME test_nn_policy SOURCES test_nn_policy.cpp LIBS pinpoint_nn pinpoint_sim pinpoint_flight)
pinpoint_add_test(NAME test_nn_init SOURCES test_nn_init.cpp LIBS pinpoint_nn)
# Header-only instantiation under EIGEN_RUNTIME_NO_MALLOC: no Eigen-using object of ours
# is linked in (one definition of every Eigen inline function; of pinpoint_sim only
# rng.o, which has no Eigen, is pulled).
pinpoint_add_test(NAME test_nn_nomalloc SOURCES test_nn_nomalloc.cpp
  LIBS pinpoint_flight_headers pinpoint_sim Eigen3::Eigen)
if(TARGET test_nn_nomalloc)
  target_compile_options(test_nn_nomalloc PRIVATE ${PINPOINT_NN_FLAGS})
endif()
pinpoint_add_benchmark(NAME bench_nn SOURCES bench_nn.cpp LIBS pinpoint_nn pinpoint_sim)
# Optional: Eigen against libxsmm on the trainer's GEMM shapes (only if libxsmm-dev is
# installed; the project does not depend on it).
# A cached path whose package was removed since is searched again, not trusted.
foreach(_v PINPOINT_LIBXSMM_INCLUDE PINPOINT_LIBXSMM_LIB PINPOINT_LIBXSMM_NOBLAS_LIB)
  if(${_v} AND NOT EXISTS "${${_v}}")
    unset(${_v} CACHE)
  endif()
endforeach()
find_path(PINPOINT_LIBXSMM_INCLUDE libxsmm.h)
find_library(PINPOINT_LIBXSMM_LIB xsmm)
find_library(PINPOINT_LIBXSMM_NOBLAS_LIB xsmmnoblas)
if(PINPOINT_LIBXSMM_INCLUDE AND PINPOINT_LIBXSMM_LIB AND PINPOINT_LIBXSMM_NOBLAS_LIB)
  pinpoint_add_benchmark(NAME bench_gemm_backends SOURCES bench_gemm_backends.cpp
    LIBS pinpoint_nn ${PINPOINT_LIBXSMM_LIB} ${PINPOINT_LIBXSMM_NOBLAS_LIB} Threads::Threads ${CMAKE_DL_LIBS} m rt)
  if(TARGET bench_gemm_backends)
    target_include_directories(bench_gemm_backends PRIVATE ${PINPOINT_LIBXSMM_INCLUDE})
  endif()
endif()
