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
