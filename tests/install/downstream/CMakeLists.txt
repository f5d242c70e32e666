# A program built against an installed cortexfold (tests/install/run.sh): the CMake package
# (find_package(cortexfold) -> cortexfold::kernels, cortexfold::study) from CMAKE_PREFIX_PATH.
cmake_minimum_required(VERSION 3.25)
project(cortexfold_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(cortexfold 0.1 REQUIRED)
add_executable(one_tet_energy one_tet_energy.cpp)
target_link_libraries(one_tet_energy PRIVATE cortexfold::kernels)
add_executable(host_roundtrip host_roundtrip.cpp)
target_link_libraries(host_roundtrip PRIVATE cortexfold::study)
