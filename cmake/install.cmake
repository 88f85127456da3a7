# Installing vodoe like a tool (GNUInstallDirs):
#   cmake --install build/release --prefix /usr/local
#     bin/vodoe                              the executable
#     share/vodoe/scenarios/*.yaml           the ready scenarios (thesis.yaml is also embedded)
#     share/doc/vodoe/README.md, *.yaml      the README and docs/ (the example manifest)
# and a Debian package of the same files, run in the build tree:
#   cpack -G DEB --config build/release/CPackConfig.cmake -B build/release/package
# Its Depends are the shared libraries vodoe links, found by dpkg-shlibdeps (libhdf5, libbullet,
# libyaml-cpp, boost program_options, libgomp, libstdc++, libc), plus gnuplot, which the report
# runs for its figures. scripts/check-package.sh builds it and tests it installs and runs.
include(GNUInstallDirs)

install(TARGETS vodoe RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
file(GLOB vodoe_installed_scenarios CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/scenarios/*.yaml")
install(FILES ${vodoe_installed_scenarios} DESTINATION "${CMAKE_INSTALL_DATADIR}/vodoe/scenarios")
install(FILES "${PROJECT_SOURCE_DIR}/README.md" DESTINATION "${CMAKE_INSTALL_DOCDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION "${CMAKE_INSTALL_DOCDIR}")

set(CPACK_PACKAGE_NAME "vodoe")
set(CPACK_PACKAGE_VENDOR "vodoe")
set(CPACK_PACKAGE_CONTACT "vodoe maintainers <vodoe@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Monte Carlo and design-of-experiments framework for visual-odometry errors")
set(CPACK_PACKAGE_DESCRIPTION
    "vodoe simulates quadrotor flights with visual-odometry errors from fitted noise models, runs
factorial campaigns of them and analyses each flight and campaign: Allan variances and noise-term
fits, subspace identification, ANOVA and regression, power studies and an HTML report.")
set(CPACK_PACKAGE_INSTALL_DIRECTORY "vodoe")
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR "DEB")
set(CPACK_DEBIAN_FILE_NAME "DEB-DEFAULT")  # vodoe_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)     # Depends from the libraries vodoe links (dpkg-shlibdeps)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gnuplot-nox | gnuplot")  # merged with the shlibdeps
include(CPack)
