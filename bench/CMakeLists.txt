# Google Benchmark targets (one executable per *_bench.cc, linked with every exvis library they
# name in EXVIS_BENCH_LIBS_<name>); bench/peers times the peer libraries on the same inputs.
file(GLOB EXVIS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
set(EXVIS_BENCH_LIBS_shape_bench exvis_shape)
set(EXVIS_BENCH_LIBS_fastica_bench exvis_ica)
set(EXVIS_BENCH_LIBS_dtw_bench exvis_dtw)
set(EXVIS_BENCH_LIBS_expression_bench exvis_expression)
foreach(source ${EXVIS_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${EXVIS_BENCH_LIBS_${name}} exvis_base benchmark::benchmark
                                        benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE EXVIS_SHARED_DATA_DIR="${EXVIS_SHARED_DATA}")
endforeach()
