# libFuzzer targets, one per reader: built only with -DCORTEXFOLD_FUZZ=ON and clang
# (scripts/run-fuzz.sh configures build/fuzz that way and runs them). The reader libraries
# are instrumented for coverage (-fsanitize=fuzzer-no-link) and every target runs under
# AddressSanitizer and UBSan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CORTEXFOLD_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
endif()
set(CF_FUZZ_SAN address,undefined)
foreach(lib cortexfold_core cortexfold_mesh cortexfold_io)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,${CF_FUZZ_SAN} -fno-omit-frame-pointer -g)
endforeach()
set(CF_FUZZ_FORMATS NETGEN MEDIT GMSH VTU OFF STL PLY GIFTI)
foreach(fmt ${CF_FUZZ_FORMATS})
  string(TOLOWER ${fmt} lower)
  add_executable(fuzz_${lower} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${lower} PRIVATE CF_FUZZ_FORMAT=CF_FUZZ_${fmt})
  target_compile_options(fuzz_${lower} PRIVATE -fsanitize=fuzzer,${CF_FUZZ_SAN} -fno-omit-frame-pointer -g)
  target_link_options(fuzz_${lower} PRIVATE -fsanitize=fuzzer,${CF_FUZZ_SAN})
  target_link_libraries(fuzz_${lower} PRIVATE cortexfold_io cortexfold_warnings)
  list(APPEND CF_FUZZ_TARGETS fuzz_${lower})
endforeach()
add_custom_target(fuzz_all DEPENDS ${CF_FUZZ_TARGETS})
