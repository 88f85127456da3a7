# One Google Benchmark executable per bench/<name>_bench.cc. Peer comparisons that need R,
# Octave, Python or SLICOT are scripts in bench/peers/ (see bench/RESULTS.md).
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc")
foreach(source IN LISTS bench_sources)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} "${source}")
  target_link_libraries(${name} PRIVATE vodoe_cli benchmark::benchmark OpenMP::OpenMP_CXX)
endforeach()
