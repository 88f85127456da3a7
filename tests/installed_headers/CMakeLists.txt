# Every header of an installed vodoe compiles alone, with find_package(vodoe) and vodoe::vodoe as
# its only help: one translation unit per header that includes it and nothing else. A header that
# leans on an include it does not make, or on a dependency or definition the exported targets do
# not carry (an include folder of HDF5, BT_USE_DOUBLE_PRECISION), fails here, in a user's place.
# Not part of vodoe's build: scripts/check-consumer.sh configures it against an install prefix
# (CMAKE_PREFIX_PATH) and builds it.
cmake_minimum_required(VERSION 3.25)
project(vodoe_installed_headers LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(vodoe REQUIRED)
# The first include folder of the targets is <prefix>/include/vodoe, the modules' headers.
get_target_property(include_dirs vodoe::estimation INTERFACE_INCLUDE_DIRECTORIES)
list(GET include_dirs 0 include_root)
file(GLOB_RECURSE headers RELATIVE "${include_root}" "${include_root}/*.h")
list(LENGTH headers header_count)
if(header_count LESS 100)
  message(FATAL_ERROR "${include_root} holds ${header_count} headers; an installed vodoe has over 100")
endif()
message(STATUS "${header_count} headers in ${include_root}")
set(sources)
foreach(header IN LISTS headers)
  string(MAKE_C_IDENTIFIER "${header}" id)
  set(source "${CMAKE_CURRENT_BINARY_DIR}/alone/${id}.cc")
  file(CONFIGURE OUTPUT "${source}" CONTENT "#include \"${header}\"\n")
  list(APPEND sources "${source}")
endforeach()
add_library(vodoe_headers_alone OBJECT ${sources})
target_link_libraries(vodoe_headers_alone PRIVATE vodoe::vodoe)
