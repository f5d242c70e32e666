# CORTEXFOLD_KERNELS_ONLY=ON: the solver kernels (kernels/) and their tests (tests/kernels),
# nothing of host/ (no HDF5, gmsh, CHOLMOD, ...): the aarch64 cross build (preset `aarch64`,
# scripts/test-aarch64.sh), where only Eigen (header-only), OpenMP (the cross gcc's libgomp)
# and GoogleTest (built here from Debian's source package) are available.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_library(cortexfold_warnings INTERFACE)
target_compile_options(cortexfold_warnings INTERFACE -Wall -Wextra -Wshadow
                       $<$<BOOL:${CORTEXFOLD_WERROR}>:-Werror> $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
include(cmake/cortexfold_helpers.cmake)
cortexfold_add_library(cortexfold_kernels kernels PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# Eigen's NEON packet math forms its products with pmadd, which is vfmaq_f64 (fused) when
# __ARM_FEATURE_FMA is defined (always, on aarch64) and vmlaq_f64 (a separate multiply and add)
# otherwise; -ffp-contract=off cannot unfuse the intrinsic. Without the macro, Eigen's NEON code
# (2 doubles per packet, as SSE2) evaluates every fixed-size expression in the order and with
# the roundings of its SSE2 code on x86-64 (the baseline build): the scalar paths built on
# Eigen (the inverted branch's SVD and products, the energies, the set-up) then give the x86-64
# bits (tests/kernels/test_isa_bits.cpp). Nothing else in the toolchain's headers reads the
# macro (arm_neon.h defines vfmaq_f64 unconditionally; FP_FAST_FMA follows __FP_FAST_FMA).
# PUBLIC: every translation unit that shares Eigen code with the kernels must agree on it.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  target_compile_options(cortexfold_kernels PUBLIC -U__ARM_FEATURE_FMA)
endif()

if(CORTEXFOLD_BUILD_TESTS)
  enable_testing()
  set(CORTEXFOLD_GTEST_SOURCE_DIR /usr/src/googletest CACHE PATH
      "GoogleTest sources, built with the project (Debian: googletest)")
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
  add_subdirectory(${CORTEXFOLD_GTEST_SOURCE_DIR} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL SYSTEM)
  include(GoogleTest)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/kernels/*.cpp)
  add_executable(test_kernels ${srcs})
  target_include_directories(test_kernels PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(test_kernels PRIVATE cortexfold_kernels gtest_main gmock cortexfold_warnings)
  # run through CMAKE_CROSSCOMPILING_EMULATOR (the toolchain file) when cross-compiling
  gtest_discover_tests(test_kernels DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" LABELS "fast")
endif()
