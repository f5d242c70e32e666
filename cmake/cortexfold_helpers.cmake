# cortexfold_add_library(NAME DIR [PUBLIC deps...] [PRIVATE deps...])
# A static library of every .cpp directly in DIR (globbed, so adding a file needs no CMake
# edit). A folder with no .cpp yet becomes an INTERFACE library with the same usage deps.
function(cortexfold_add_library name dir)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cpp)
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} cortexfold_warnings)
    target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  else()
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE ${ARG_PUBLIC} ${ARG_PRIVATE})
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR})
  endif()
endfunction()

# cortexfold_add_test_dir(COMPONENT LIBS...)
# tests/COMPONENT/*.cpp -> test_COMPONENT (label "fast");
# tests/COMPONENT/slow/*.cpp -> test_COMPONENT_slow (label "slow").
# Each GoogleTest case becomes its own ctest test, run with OMP_NUM_THREADS=2.
function(cortexfold_add_test_dir comp)
  set(libs ${ARGN})
  # Only one variable here: gtest_discover_tests (CMake 3.25) splits a list-valued ENVIRONMENT
  # into separate arguments. The data/source/build folders are compiled into the tests instead
  # (cortexfold/version.hpp; tests/testutil.hpp reads the environment first).
  set(env "OMP_NUM_THREADS=2")
  foreach(kind fast slow)
    if(kind STREQUAL slow AND NOT CORTEXFOLD_BUILD_SLOW_TESTS)
      continue()
    endif()
    if(kind STREQUAL fast)
      file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${comp}/*.cpp)
      set(exe test_${comp})
    else()
      file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${comp}/slow/*.cpp)
      set(exe test_${comp}_slow)
    endif()
    if(srcs)
      add_executable(${exe} ${srcs})
      target_link_libraries(${exe} PRIVATE ${libs} cortexfold_testutil GTest::gtest_main GTest::gmock
                            cortexfold_warnings)
      gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60
        PROPERTIES ENVIRONMENT "${env}" LABELS "${kind}")  # one label: see above
    endif()
  endforeach()
endfunction()
