# Embeds the ready scenario files in the binary, so that `vodoe design` and `vodoe run` work
# without a file. Each scenarios/NAME.yaml becomes an entry of vodoe::scenarios::Embedded().
file(GLOB scenario_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.yaml")
set(generated "${PROJECT_BINARY_DIR}/generated/scenarios/embedded_scenarios.cc")
add_custom_command(
  OUTPUT "${generated}"
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${generated} "-DINPUTS=${scenario_files}"
          -P "${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake"
  DEPENDS ${scenario_files} "${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake"
  COMMENT "Embedding scenario files")
add_library(vodoe_scenarios STATIC "${generated}")
target_include_directories(vodoe_scenarios PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
