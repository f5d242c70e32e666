find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_library(cortexfold_testutil INTERFACE)
target_include_directories(cortexfold_testutil INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

cortexfold_add_test_dir(core cortexfold_core)
cortexfold_add_test_dir(kernels cortexfold_kernels)
cortexfold_add_test_dir(mesh cortexfold_mesh cortexfold_io)
cortexfold_add_test_dir(io cortexfold_io)
cortexfold_add_test_dir(gen cortexfold_gen cortexfold_io)
cortexfold_add_test_dir(output cortexfold_output cortexfold_io)
cortexfold_add_test_dir(analysis cortexfold_analysis cortexfold_gen)
cortexfold_add_test_dir(sim cortexfold_sim cortexfold_gen)
cortexfold_add_test_dir(study cortexfold_study)

# Command-line tests: shell/python scripts in tests/cli/*.sh run against the built binary.
file(GLOB cli_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
list(FILTER cli_scripts EXCLUDE REGEX "/common\\.sh$")
foreach(script ${cli_scripts})
  get_filename_component(stem ${script} NAME_WE)
  add_test(NAME cli.${stem} COMMAND bash ${script} $<TARGET_FILE:cortexfold>)
  set(lbl "fast;cli")
  if(stem MATCHES "^slow_")
    set(lbl "slow;cli")
  endif()
  set_tests_properties(cli.${stem} PROPERTIES LABELS "${lbl}"
    ENVIRONMENT "OMP_NUM_THREADS=2;CORTEXFOLD_SHARED_DIR=${CORTEXFOLD_SHARED_DIR};CORTEXFOLD_SOURCE_DIR=${CMAKE_SOURCE_DIR};CORTEXFOLD_BINARY_DIR=${CMAKE_BINARY_DIR}"
    SKIP_RETURN_CODE 77)
endforeach()

# The Slurm path on a one-machine cluster (label slow; skips unless root with slurm-wlm).
# Install into a temporary prefix, build tests/install/downstream against it (CMake package and
# pkg-config), run the installed `cortexfold plot` (docs/install.md).
# The build's own compile and link flags go to the downstream builds: the libraries of a
# sanitizer build (preset asan) need the sanitizer runtime at link time, as a user's would.
add_test(NAME install.downstream COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${CMAKE_BINARY_DIR}
         ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER} ${CMAKE_GENERATOR} "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")
set_tests_properties(install.downstream PROPERTIES LABELS "fast;cli" ENVIRONMENT "OMP_NUM_THREADS=2")

add_test(NAME slurm.study COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_study.sh $<TARGET_FILE:cortexfold>)
set_tests_properties(slurm.study PROPERTIES LABELS "slow" SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "OMP_NUM_THREADS=2;CORTEXFOLD_SOURCE_DIR=${CMAKE_SOURCE_DIR};CORTEXFOLD_BINARY_DIR=${CMAKE_BINARY_DIR}")
