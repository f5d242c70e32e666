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
# docs/install.md. Layout under the prefix:
#   bin/cortexfold
#   share/cortexfold/plot_*.py, share/cortexfold/studies/*.toml  (host/study/figures.hpp finds
#       the figure script at <bindir>/../share/cortexfold first)
#   include/cortexfold/{kernels,host/<lib>,cortexfold/version.hpp}  (the source tree's include
#       paths: a consumer writes #include "kernels/solver.hpp" with -I<prefix>/include/cortexfold)
#   lib/libcortexfold_<lib>.a, lib/cmake/cortexfold/ (find_package(cortexfold): cortexfold::<lib>),
#   lib/pkgconfig/cortexfold.pc, cortexfold-kernels.pc
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CORTEXFOLD_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/cortexfold)
set(CORTEXFOLD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cortexfold)
set(CORTEXFOLD_HOST_LIBS core mesh io gen output analysis sim study)  # dependency order
install(TARGETS cortexfold RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cortexfold FILES_MATCHING PATTERN "plot_*.py"
        PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY studies/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cortexfold/studies FILES_MATCHING PATTERN "*.toml")

# The libraries' include folders (the source tree, build/generated) hold for the build tree
# only; installed, they are include/cortexfold. Exported as cortexfold::<name without prefix>;
# the INTERFACE helpers (warnings, gmsh, qhull, cholmod) are exported because the static
# libraries name them as link-only dependencies.
set(cortexfold_exported cortexfold_kernels)
foreach(lib ${CORTEXFOLD_HOST_LIBS})
  list(APPEND cortexfold_exported cortexfold_${lib})
endforeach()
foreach(lib ${cortexfold_exported})
  get_target_property(dirs ${lib} INTERFACE_INCLUDE_DIRECTORIES)
  set(fixed "")
  foreach(d ${dirs})
    list(APPEND fixed "$<BUILD_INTERFACE:${d}>")
  endforeach()
  list(APPEND fixed "$<INSTALL_INTERFACE:${CORTEXFOLD_INSTALL_INCLUDEDIR}>")
  string(REPLACE "cortexfold_" "" short ${lib})
  set_target_properties(${lib} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${fixed}" EXPORT_NAME ${short})
endforeach()
foreach(lib cortexfold_warnings cortexfold_gmsh cortexfold_qhull cortexfold_cholmod)
  string(REPLACE "cortexfold_" "detail_" short ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
endforeach()
install(TARGETS ${cortexfold_exported} cortexfold_warnings cortexfold_gmsh cortexfold_qhull cortexfold_cholmod
        EXPORT cortexfoldTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY kernels/ DESTINATION ${CORTEXFOLD_INSTALL_INCLUDEDIR}/kernels
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.inl")
foreach(lib ${CORTEXFOLD_HOST_LIBS})
  install(DIRECTORY host/${lib}/ DESTINATION ${CORTEXFOLD_INSTALL_INCLUDEDIR}/host/${lib} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${CMAKE_BINARY_DIR}/generated/cortexfold/version.hpp DESTINATION ${CORTEXFOLD_INSTALL_INCLUDEDIR}/cortexfold)
install(EXPORT cortexfoldTargets NAMESPACE cortexfold:: DESTINATION ${CORTEXFOLD_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/cortexfoldConfig.cmake.in ${CMAKE_BINARY_DIR}/cortexfoldConfig.cmake
                              INSTALL_DESTINATION ${CORTEXFOLD_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cortexfoldConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cortexfoldConfig.cmake ${CMAKE_BINARY_DIR}/cortexfoldConfigVersion.cmake
        DESTINATION ${CORTEXFOLD_INSTALL_CMAKEDIR})
# pkg-config: relocatable (prefix = ${pcfiledir}/<back to the prefix>), so `cmake --install
# --prefix DIR` needs no reconfigure.
file(RELATIVE_PATH CORTEXFOLD_PC_TO_PREFIX /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
foreach(pc cortexfold cortexfold-kernels)
  configure_file(cmake/${pc}.pc.in ${CMAKE_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${CMAKE_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()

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
