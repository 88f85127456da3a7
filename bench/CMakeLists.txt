# One Google Benchmark executable per bench/<name>_bench.cc. Peer comparisons that need R,
# Octave, Python or SLICOT are scripts in bench/peers/ (see bench/RESULTS.md).
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc")
foreach(source IN LISTS bench_sources)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} "${source}")
  target_link_libraries(${name} PRIVATE vodoe_cli benchmark::benchmark OpenMP::OpenMP_CXX)
endforeach()

# subspace_bench times SLICOT's MOESP (IB01AD + IB01BD) in the same program when libslicot is
# installed (Debian libslicot-dev; Fortran, so LAPACK and BLAS are linked too).
find_library(SLICOT slicot)
find_library(SLICOT_LAPACK lapack)
find_library(SLICOT_BLAS blas)
if(SLICOT AND SLICOT_LAPACK AND SLICOT_BLAS AND TARGET subspace_bench)
  target_compile_definitions(subspace_bench PRIVATE VODOE_HAVE_SLICOT=1)
  target_link_libraries(subspace_bench PRIVATE ${SLICOT} ${SLICOT_LAPACK} ${SLICOT_BLAS})
endif()

# reuse_compare: flight.reuse none vs cell, two results files side by side (bench/RESULTS.md).
add_executable(reuse_compare reuse_compare.cc)
target_link_libraries(reuse_compare PRIVATE vodoe_results)
