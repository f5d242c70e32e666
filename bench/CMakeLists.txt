find_package(benchmark CONFIG REQUIRED)
# Every bench/*.cpp is one executable; each registers a ctest smoke test at a small size
# (label "bench") by the CORTEXFOLD_BENCH_SMOKE arguments it documents.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE cortexfold_study cortexfold_gen cortexfold_sim
                        cortexfold_analysis benchmark::benchmark cortexfold_warnings)
  if(CORTEXFOLD_BUILD_TESTS)
    add_test(NAME bench.${stem} COMMAND ${stem} --smoke)
    set_tests_properties(bench.${stem} PROPERTIES LABELS "fast;bench" ENVIRONMENT "OMP_NUM_THREADS=2")
  endif()
endforeach()
if(CORTEXFOLD_BUILD_TESTS)
  # the interleaved-rounds mode (the speed-up figure of docs/solver.md) prints a SCALING line per thread count
  add_test(NAME bench.bench_solver_rounds COMMAND bench_solver --smoke --variants block --threads 1,2 --rounds 2)
  set_tests_properties(bench.bench_solver_rounds PROPERTIES LABELS "fast;bench" ENVIRONMENT "OMP_NUM_THREADS=2"
                       PASS_REGULAR_EXPRESSION "SCALING [^\n]*threads=2 [^\n]*median_round_speedup=")
endif()
