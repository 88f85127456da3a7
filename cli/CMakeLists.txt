file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
list(FILTER cli_sources EXCLUDE REGEX ".*/main\\.cc$")
# The commands live in a library so that the end-to-end tests can call them in-process too.
add_library(vodoe_cli STATIC ${cli_sources})
target_link_libraries(vodoe_cli PUBLIC vodoe_results vodoe_doe Boost::program_options
                      nlohmann_json::nlohmann_json PRIVATE OpenMP::OpenMP_CXX)
add_executable(vodoe main.cc)
target_link_libraries(vodoe PRIVATE vodoe_cli)
