# libFuzzer targets, one per reader: built only with -DCORTEXFOLD_FUZZ=ON and clang
# (the `fuzz` preset; scripts/run-fuzz.sh builds and runs them, scripts/test.sh stage `fuzz`).
#   fuzz_netgen fuzz_medit fuzz_gmsh fuzz_vtu   read_tet_mesh + validate_tet_mesh + extract_surface
#   fuzz_off fuzz_stl fuzz_ply fuzz_gifti       read_surface
#   fuzz_freesurfer                             read_surface + read_freesurfer_surface
#   fuzz_freesurfer_morph                       read_freesurfer_morph
#   fuzz_toml                                   apply_toml_text (simulate --config) and
#                                               parse_study_config (study CONFIG)
# The libraries the readers live in are instrumented for coverage (-fsanitize=fuzzer-no-link)
# and every target runs under AddressSanitizer and UBSan (abort on the first report).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CORTEXFOLD_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
endif()
set(CF_FUZZ_SAN address,undefined)
set(CF_FUZZ_SAN_FLAGS -fsanitize=${CF_FUZZ_SAN} -fno-sanitize-recover=all -fno-omit-frame-pointer)
# Every library whose code the targets run is built with the sanitizers (a heap overflow in a
# helper of another folder is still caught); coverage only where the parsers are. fuzz_toml
# links kernels, output and analysis through cortexfold_study but never runs them.
foreach(lib cortexfold_core cortexfold_mesh cortexfold_io cortexfold_gen cortexfold_sim cortexfold_study)
  target_compile_options(${lib} PRIVATE ${CF_FUZZ_SAN_FLAGS})
endforeach()
foreach(lib cortexfold_core cortexfold_mesh cortexfold_io cortexfold_sim cortexfold_study)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

function(cf_add_fuzzer name src)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${CF_FUZZ_SAN_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${CF_FUZZ_SAN})
  target_link_libraries(${name} PRIVATE ${ARGN} cortexfold_warnings)
  set(CF_FUZZ_TARGETS ${CF_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

foreach(fmt NETGEN MEDIT GMSH VTU OFF STL PLY GIFTI FREESURFER FREESURFER_MORPH)
  string(TOLOWER ${fmt} lower)
  cf_add_fuzzer(fuzz_${lower} fuzz_reader.cpp cortexfold_io)
  target_compile_definitions(fuzz_${lower} PRIVATE CF_FUZZ_FORMAT=CF_FUZZ_${fmt})
endforeach()
cf_add_fuzzer(fuzz_toml fuzz_toml.cpp cortexfold_study)
add_custom_target(fuzz_all DEPENDS ${CF_FUZZ_TARGETS})
