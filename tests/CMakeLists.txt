# One GoogleTest executable per test file: tests/<module>/<name>_test.cc -> <name>_test, linked
# against its module's library only (tests/estimation -> vodoe_estimation, …; tests/cli -> all).
# Tests find the shared reference data through VODOE_SHARED_DIR (../shared from the root).
find_package(GTest REQUIRED)
include(GoogleTest)
get_filename_component(VODOE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
foreach(source IN LISTS test_sources)
  get_filename_component(name "${source}" NAME_WE)
  get_filename_component(dir "${source}" DIRECTORY)
  get_filename_component(module "${dir}" NAME)
  if(module STREQUAL "estimation" OR module STREQUAL "sim" OR module STREQUAL "doe" OR module STREQUAL "results")
    set(library vodoe_${module})
  else()
    set(library vodoe_cli)
  endif()
  add_executable(${name} "${source}")
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest GTest::gmock GTest::gtest_main OpenMP::OpenMP_CXX)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${name} PRIVATE
    VODOE_SHARED_DIR="${VODOE_SHARED_DIR}"
    VODOE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VODOE_BINARY="$<TARGET_FILE:vodoe>"
    VODOE_BUILD_DIR="${PROJECT_BINARY_DIR}")
  if(library STREQUAL "vodoe_cli")
    add_dependencies(${name} vodoe)
  endif()
  if(library STREQUAL "vodoe_results")
    # The store tests damage files with the HDF5 API itself (a deleted dataset).
    target_link_libraries(${name} PRIVATE HDF5::HDF5)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

add_test(NAME layering COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh" "${PROJECT_SOURCE_DIR}")
