# Embeds the ready scenario files in the binary, so that `vodoe design` and `vodoe run` work
# without a file. Each scenarios/NAME.yaml becomes an entry of vodoe::scenarios::Embedded().
file(GLOB scenario_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.yaml")
set(generated "${PROJECT_BINARY_DIR}/generated/scenarios/embedded_scenarios.cc")
# One argument for the list of files: joined with '|' (a ';' would make CMake split it), and
# VERBATIM quotes it for the shell.
string(REPLACE ";" "|" scenario_file_list "${scenario_files}")
add_custom_command(
  OUTPUT "${generated}"
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${generated} "-DINPUTS=${scenario_file_list}"
          -P "${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake"
  DEPENDS ${scenario_files} "${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake"
  COMMENT "Embedding scenario files"
  VERBATIM)
add_library(vodoe_scenarios STATIC "${generated}")
target_include_directories(vodoe_scenarios PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
