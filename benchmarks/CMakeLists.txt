find_package(benchmark REQUIRED)
# One executable per benchmarks/*_bench.cpp (Google Benchmark); run them with `make bench`.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sdre_experiments benchmark::benchmark sdre_warnings)
  target_compile_definitions(${name} PRIVATE SDRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
