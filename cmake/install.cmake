# Installing vodoe, the tool and the C++ library (GNUInstallDirs):
#   cmake --install build/release --prefix /usr/local
# component runtime (the Debian package vodoe):
#     bin/vodoe                              the executable
#     share/vodoe/scenarios/*.yaml           the ready scenarios (thesis.yaml is also embedded)
#     share/doc/vodoe/README.md, *.yaml      the README and docs/ (the example manifest)
# component dev (the Debian package vodoe-dev):
#     include/vodoe/{estimation,sim,doe,results}/…/*.h   the modules' headers, included as the code
#                                            includes them: "estimation/allan/allan_variance.h"
#     lib/libvodoe_{estimation,sim,doe,results,scenarios}.a   the static libraries
#     lib/cmake/vodoe/                       find_package(vodoe): vodoe::estimation, vodoe::sim,
#                                            vodoe::doe, vodoe::results, vodoe::vodoe (all four)
# and the two Debian packages of the same files, run in the build tree:
#   cpack -G DEB --config build/release/CPackConfig.cmake -B build/release/package
# vodoe's Depends are the shared libraries the tool links, found by dpkg-shlibdeps (libhdf5,
# libbullet, libyaml-cpp, boost program_options, libgomp, libstdc++, libc), plus gnuplot, which
# the report runs for its figures; vodoe-dev's are the -dev packages of the dependencies its
# CMake package finds. scripts/check-package.sh builds both and tests that they install, that
# the tool runs and that examples/consumer builds against the installed library.
#
# Why two packages: the tool needs only runtime libraries; the library needs the headers of
# Eigen, Boost, HDF5, Bullet, yaml-cpp, Random123 and nlohmann-json (its headers include them and
# a consumer links them), hundreds of megabytes that a user of the tool alone should not get.
# Why static libraries: the tool links them statically already, so the runtime package and its
# Depends stay as they were and no soname or ABI promise is made for a 0.x API; a consumer links
# its dependencies through the exported targets. They are not position-independent unless vodoe
# is configured with -DCMAKE_POSITION_INDEPENDENT_CODE=ON (needed to link them into a shared
# library or a Python extension).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS vodoe RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT runtime)
file(GLOB vodoe_installed_scenarios CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/scenarios/*.yaml")
install(FILES ${vodoe_installed_scenarios} DESTINATION "${CMAKE_INSTALL_DATADIR}/vodoe/scenarios"
        COMPONENT runtime)
install(FILES "${PROJECT_SOURCE_DIR}/README.md" DESTINATION "${CMAKE_INSTALL_DOCDIR}" COMPONENT runtime)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION "${CMAKE_INSTALL_DOCDIR}" COMPONENT runtime)

# --- The library ---
# What the installed headers need beyond what the build tree gives its own targets: in the build
# these are directory-wide (EIGEN_DONT_PARALLELIZE) or PRIVATE, because only the libraries' own
# sources include the headers that include them; an installed consumer may include any header.
#  - EIGEN_DONT_PARALLELIZE: Eigen's inline code must be the same in a consumer's objects as in
#    vodoe's (one definition rule), and vodoe promises thread-count-independent numbers.
#  - doe/yaml_reader.h and doe/yaml_edit.h include <yaml-cpp/yaml.h>; results/hdf5_handle.h,
#    results/hdf5_file_image.h and results/hdf5_group_members.h <hdf5.h> (in /usr/include/hdf5/serial on Debian);
#    results/flight_truth.h <nlohmann/json.hpp>.
target_compile_definitions(vodoe_estimation INTERFACE EIGEN_DONT_PARALLELIZE)
target_compile_definitions(vodoe_sim INTERFACE EIGEN_DONT_PARALLELIZE)
target_link_libraries(vodoe_doe INTERFACE "$<INSTALL_INTERFACE:yaml-cpp>")
target_link_libraries(vodoe_results INTERFACE "$<INSTALL_INTERFACE:HDF5::HDF5>"
                      "$<INSTALL_INTERFACE:nlohmann_json::nlohmann_json>")
# vodoe::vodoe, every module; the executable already holds the name `vodoe`.
add_library(vodoe_library INTERFACE)
target_link_libraries(vodoe_library INTERFACE vodoe_estimation vodoe_sim vodoe_doe vodoe_results)
# The installed names, vodoe::<module>, also in the build tree (add_subdirectory users).
foreach(module estimation sim doe results scenarios)
  set_target_properties(vodoe_${module} PROPERTIES EXPORT_NAME ${module})
  add_library(vodoe::${module} ALIAS vodoe_${module})
endforeach()
set_target_properties(vodoe_library PROPERTIES EXPORT_NAME vodoe)
add_library(vodoe::vodoe ALIAS vodoe_library)

set(VODOE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/vodoe")
# include/vodoe holds the modules' folders, so that the code's own include paths work; include/
# beside it lets a consumer write <vodoe/estimation/…> instead, if it prefers the prefix.
install(TARGETS vodoe_estimation vodoe_sim vodoe_doe vodoe_results vodoe_scenarios vodoe_library
        EXPORT vodoeTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT dev
        INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/vodoe" "${CMAKE_INSTALL_INCLUDEDIR}")
foreach(module estimation sim doe results)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/${module}" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/vodoe"
          COMPONENT dev FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT vodoeTargets NAMESPACE vodoe:: DESTINATION "${VODOE_INSTALL_CMAKEDIR}" COMPONENT dev)
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/vodoeConfig.cmake.in"
                              "${PROJECT_BINARY_DIR}/vodoeConfig.cmake"
                              INSTALL_DESTINATION "${VODOE_INSTALL_CMAKEDIR}")
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/vodoeConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/vodoeConfig.cmake" "${PROJECT_BINARY_DIR}/vodoeConfigVersion.cmake"
              "${PROJECT_SOURCE_DIR}/cmake/vodoe_imported_targets.cmake"
        DESTINATION "${VODOE_INSTALL_CMAKEDIR}" COMPONENT dev)

# --- The Debian packages: vodoe (component runtime) and vodoe-dev (component dev) ---
set(CPACK_PACKAGE_NAME "vodoe")
set(CPACK_PACKAGE_VENDOR "vodoe")
set(CPACK_PACKAGE_CONTACT "vodoe maintainers <vodoe@localhost>")
# Each package's Description is its component's: the first line is the synopsis. No
# CPACK_PACKAGE_DESCRIPTION_SUMMARY, which CPack would put above both as one shared synopsis.
set(VODOE_PACKAGE_SUMMARY "Monte Carlo and design-of-experiments framework for visual-odometry errors")
set(CPACK_PACKAGE_DESCRIPTION
    "vodoe simulates quadrotor flights with visual-odometry errors from fitted noise models, runs
factorial campaigns of them and analyses each flight and campaign: Allan variances and noise-term
fits, subspace identification, ANOVA and regression, power studies and an HTML report.")
set(CPACK_PACKAGE_INSTALL_DIRECTORY "vodoe")
set(CPACK_STRIP_FILES ON)  # the executable; static libraries are never stripped by CMake
set(CPACK_GENERATOR "DEB")
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME "DEB-DEFAULT")  # vodoe_VERSION_ARCH.deb, vodoe-dev_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)     # Depends from the libraries the tool links (dpkg-shlibdeps)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME "vodoe")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "gnuplot-nox | gnuplot")  # merged with the shlibdeps
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "${VODOE_PACKAGE_SUMMARY}
${CPACK_PACKAGE_DESCRIPTION}")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME "vodoe-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION "libdevel")
# What vodoeConfig.cmake finds, by package: Eigen, Boost (headers, Math), HDF5 (C), Bullet
# (the float64 build is in libbullet-dev), yaml-cpp, Random123, nlohmann-json. OpenMP comes with
# the compiler (g++ pulls libgomp's development files).
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "libeigen3-dev (>= 3.4), libboost-dev (>= 1.74), libhdf5-dev, libbullet-dev, libyaml-cpp-dev, librandom123-dev, nlohmann-json3-dev (>= 3)")
set(CPACK_COMPONENT_DEV_DESCRIPTION "vodoe's C++ library: headers, static libraries and CMake package
The estimation, simulation, design-of-experiments and results modules of vodoe as static
libraries with their headers and a CMake package: find_package(vodoe) gives the targets
vodoe::estimation, vodoe::sim, vodoe::doe, vodoe::results and vodoe::vodoe.")
include(CPack)
