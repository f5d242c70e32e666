cmake_minimum_required(VERSION 3.25)
project(cortexfold VERSION 0.1.0 LANGUAGES C CXX)

# ---------------------------------------------------------------- options
option(CORTEXFOLD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CORTEXFOLD_BUILD_SLOW_TESTS "Build the slow-label GoogleTest executables (tests/*/slow/)" ON)
option(CORTEXFOLD_BUILD_BENCH "Build bench/ (Google Benchmark); also registered as ctest smoke tests" ON)
option(CORTEXFOLD_WITH_MPI "Build the MPI study driver (OpenMPI from Debian; off when MPI is not found)" ON)
option(CORTEXFOLD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(CORTEXFOLD_WERROR "Treat warnings in project code as errors" ON)
option(CORTEXFOLD_KERNELS_ONLY "Only kernels/ and tests/kernels (the aarch64 cross build; cmake/kernels_only.cmake)" OFF)
set(CORTEXFOLD_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding the read-only shared data (data/, docs/); tests that need it skip when absent")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# No -ffast-math anywhere: the solver's determinism tests compare bits, and the analysis
# relies on IEEE NaN semantics for its statuses.

if(CORTEXFOLD_KERNELS_ONLY)
  include(cmake/kernels_only.cmake)
  return()
endif()

# ---------------------------------------------------------------- dependencies
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# C API only: the C++ wrapper library registers its own at-exit H5close, which crashes after a
# failed close (host/output/h5file.cpp, quiet_hdf5).
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(nanoflann CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARPACK REQUIRED IMPORTED_TARGET arpack)
# gmsh and CHOLMOD ship no CMake config on Debian 12.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(cortexfold_gmsh INTERFACE)
target_include_directories(cortexfold_gmsh SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(cortexfold_gmsh INTERFACE ${GMSH_LIBRARY})
# Qhull (convex hull, host/analysis/convex_hull.cpp): the reentrant C library libqhull_r.
find_path(QHULL_INCLUDE_DIR libqhull_r/libqhull_r.h REQUIRED)
find_library(QHULL_R_LIBRARY qhull_r REQUIRED)
add_library(cortexfold_qhull INTERFACE)
target_include_directories(cortexfold_qhull SYSTEM INTERFACE ${QHULL_INCLUDE_DIR})
target_link_libraries(cortexfold_qhull INTERFACE ${QHULL_R_LIBRARY})
add_library(cortexfold_cholmod INTERFACE)
target_include_directories(cortexfold_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(cortexfold_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})
if(CORTEXFOLD_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "MPI not found: `mpirun ... cortexfold study` is not available (Slurm arrays still are)")
    set(CORTEXFOLD_WITH_MPI OFF)
  endif()
endif()

find_package(Git QUIET)
set(CORTEXFOLD_GIT_HASH "unknown")
if(GIT_FOUND AND EXISTS "${CMAKE_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE CORTEXFOLD_GIT_HASH
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/cortexfold/version.hpp @ONLY)

# ---------------------------------------------------------------- project-code warnings
add_library(cortexfold_warnings INTERFACE)
target_compile_options(cortexfold_warnings INTERFACE -Wall -Wextra -Wshadow
                       $<$<BOOL:${CORTEXFOLD_WERROR}>:-Werror>
                       # GCC 12 reports -Wrestrict inside libstdc++'s std::string operator+ at -O3
                       # (GCC bug 105651, a false positive fixed in GCC 13).
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                       # clang (TSan and fuzz builds) cannot vectorise the force kernel's loop,
                       # whose corner gather GCC turns into vector loads; `omp simd` is a hint,
                       # and the loop is correct unvectorised (and measured only with GCC).
                       $<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>)

include(cmake/cortexfold_helpers.cmake)

# ---------------------------------------------------------------- libraries
# kernels/: the explicit solver only (no I/O, no CLI, no HDF5). Never includes host/.
cortexfold_add_library(cortexfold_kernels kernels
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)

# host/: one static library per folder, in dependency order.
cortexfold_add_library(cortexfold_core host/core
  PUBLIC cortexfold_kernels fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
target_include_directories(cortexfold_core PUBLIC ${CMAKE_BINARY_DIR}/generated)
cortexfold_add_library(cortexfold_mesh host/mesh PUBLIC cortexfold_core nanoflann::nanoflann)
cortexfold_add_library(cortexfold_io host/io PUBLIC cortexfold_mesh PRIVATE z)  # zlib: GIFTI GZipBase64Binary
cortexfold_add_library(cortexfold_gen host/gen PUBLIC cortexfold_mesh PRIVATE cortexfold_gmsh)
cortexfold_add_library(cortexfold_output host/output
  PUBLIC cortexfold_mesh cortexfold_io HDF5::HDF5 tomlplusplus::tomlplusplus)  # io: the XDMF view's types
cortexfold_add_library(cortexfold_analysis host/analysis
  PUBLIC cortexfold_mesh cortexfold_io cortexfold_output PRIVATE cortexfold_cholmod cortexfold_qhull PkgConfig::ARPACK)
cortexfold_add_library(cortexfold_sim host/sim
  PUBLIC cortexfold_mesh cortexfold_io cortexfold_output cortexfold_kernels cortexfold_analysis)
cortexfold_add_library(cortexfold_study host/study
  PUBLIC cortexfold_sim cortexfold_analysis cortexfold_gen)

add_executable(cortexfold)
file(GLOB CORTEXFOLD_CLI_SOURCES CONFIGURE_DEPENDS host/cli/*.cpp)
target_sources(cortexfold PRIVATE ${CORTEXFOLD_CLI_SOURCES})
target_link_libraries(cortexfold PRIVATE cortexfold_study cortexfold_io cortexfold_gen
                      cortexfold_analysis cortexfold_sim cortexfold_output CLI11::CLI11
                      cortexfold_warnings)
if(CORTEXFOLD_WITH_MPI)
  target_link_libraries(cortexfold PRIVATE MPI::MPI_CXX)
  target_compile_definitions(cortexfold PRIVATE CORTEXFOLD_HAVE_MPI=1)
endif()

# ---------------------------------------------------------------- install
# The figure script goes where host/study/figures.cpp looks for it: <bindir>/../share/cortexfold.
include(GNUInstallDirs)
install(TARGETS cortexfold RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES scripts/plot_study.py scripts/plot_axes.py DESTINATION ${CMAKE_INSTALL_DATADIR}/cortexfold)

# ---------------------------------------------------------------- tests, benchmarks, fuzzers
if(CORTEXFOLD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CORTEXFOLD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CORTEXFOLD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
