cmake_minimum_required(VERSION 3.25)
# C is enabled because CMake's FindHDF5 runs a C test compile.
project(vodoe VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VODOE_WITH_MPI "Build the MPI campaign runner (vodoe run across ranks)" OFF)
option(VODOE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VODOE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VODOE_BUILD_BENCH "Build the Google Benchmark programs" ON)
# An install() rule that names no COMPONENT belongs to the tool's Debian package (vodoe); the
# library's rules say COMPONENT dev (vodoe-dev). cmake/install.cmake has the packaging.
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
# How it is linked (mold when installed): cmake/build_speed.cmake.
include(cmake/build_speed.cmake)

add_compile_options(-Wall -Wextra -Wpedantic)
# Eigen must not thread its own matrix products: with OpenMP on, its cache blocking (and so the
# summation order and the last bits of every result) would depend on the thread count, while
# vodoe promises identical numbers on any thread or rank count. vodoe threads over flights.
# VODOE_VERSION: the one version, from project(), for `vodoe --version` and the results files.
add_compile_definitions(EIGEN_DONT_PARALLELIZE VODOE_VERSION="${PROJECT_VERSION}")
if(VODOE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # The libraries' numerical code at -O2 under the sanitizers (the preset's -O1 stays for the tests
  # and the command-line layer): at -O1 GCC leaves Eigen's small fixed-size products as
  # out-of-line coeff() calls — a tenth of a design-search test's samples in one 3×3·3×12 product —
  # and the sanitizer suite, most of CI, ran ~10× the release one. Every check stays on; ASan and
  # UBSan are specified and used at -O2 (bench/RESULTS.md, "CI time").
  set(VODOE_SANITIZE_LIBRARY_OPTIONS -O2)
endif()

# --- Dependencies (all Debian 12 packages; scripts/install-deps.sh installs them) ---
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# The C API only: the C++ wrapper library, once linked, calls H5close from its own exit handler,
# which crashes on a file whose flush failed on a full disk (results/hdf5_exit.h).
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Double-precision Bullet and Random123 (header-only): cmake/vodoe_imported_targets.cmake makes
# vodoe::bullet and vodoe::random123 of them, for this build and for the installed package alike.
find_package(Bullet REQUIRED CONFIGS BulletConfig-float64.cmake)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
include(cmake/vodoe_imported_targets.cmake)
if(VODOE_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# vodoe_add_module(NAME DIR DEPS...): one static library per top folder, from every .cc below it.
# Headers are included from the project root ("estimation/allan/allan_variance.h"); the allowed
# include directions of DESIGN.md are checked by tests/check_layering.sh.
function(vodoe_add_module name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc")
  add_library(${name} STATIC ${sources})
  target_compile_options(${name} PRIVATE ${VODOE_SANITIZE_LIBRARY_OPTIONS})
  # Installed, the same paths are relative to include/vodoe (cmake/install.cmake).
  target_include_directories(${name} PUBLIC "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>"
                             "$<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>")
  target_link_libraries(${name} ${ARGN})
endfunction()

vodoe_add_module(vodoe_estimation estimation PUBLIC Eigen3::Eigen Boost::headers PRIVATE OpenMP::OpenMP_CXX)
vodoe_add_module(vodoe_sim sim PUBLIC Eigen3::Eigen vodoe::random123 vodoe::bullet Boost::headers PRIVATE OpenMP::OpenMP_CXX)
vodoe_add_module(vodoe_doe doe PUBLIC vodoe_sim vodoe_estimation PRIVATE yaml-cpp OpenMP::OpenMP_CXX)
add_subdirectory(scenarios)
target_link_libraries(vodoe_doe PUBLIC vodoe_scenarios)
if(VODOE_WITH_MPI)
  target_link_libraries(vodoe_doe PUBLIC MPI::MPI_CXX)
  target_compile_definitions(vodoe_doe PUBLIC VODOE_WITH_MPI=1)
endif()
vodoe_add_module(vodoe_results results PUBLIC vodoe_doe PRIVATE HDF5::HDF5 nlohmann_json::nlohmann_json)

add_subdirectory(cli)

if(VODOE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VODOE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/install.cmake)
