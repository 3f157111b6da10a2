# Every bench/*_bench.cpp is one Google Benchmark executable of that name.
# benchmark_main supplies main() unless the file defines its own.
file(GLOB SCANRAST_BENCH_SOURCES CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
list(SORT SCANRAST_BENCH_SOURCES)

if(NOT SCANRAST_BENCH_SOURCES)
  return()
endif()

find_package(benchmark CONFIG REQUIRED)

foreach(source IN LISTS SCANRAST_BENCH_SOURCES)
  get_filename_component(name "${source}" NAME_WLE)
  add_executable(${name} "${source}")
  target_link_libraries(${name} PRIVATE
    scanrast::scanrast
    scanrast_warnings
    benchmark::benchmark
    benchmark::benchmark_main)
  # Not bench/ itself: its script `compare` would shadow <compare>.
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/programs")
endforeach()
