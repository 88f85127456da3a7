# vodoe::bullet and vodoe::random123: the two dependencies whose Debian packages give no CMake
# target of their own, defined in one place for the build (CMakeLists.txt) and for users of the
# installed package (vodoeConfig.cmake), so that both compile and link them the same way.
# Expects what find_package(Bullet CONFIGS BulletConfig-float64.cmake) sets (BULLET_ROOT_DIR,
# BULLET_INCLUDE_DIR, BULLET_LIBRARY_DIRS) and RANDOM123_INCLUDE_DIR (the folder holding
# Random123/philox.h).
#
# Bullet in double precision, see DESIGN.md "Platform notes": every file that includes a Bullet
# header must see BT_USE_DOUBLE_PRECISION (btScalar is then double, as in the float64 libraries;
# without it a header's btVector3 has another layout than the library's). The config's relative
# include and library folders are relative to BULLET_ROOT_DIR. Its BULLET_LIBRARIES names a
# BulletInverseDynamics-float64 that Debian does not ship, so the libraries are linked by name.
if(NOT TARGET vodoe::bullet)
  add_library(vodoe::bullet INTERFACE IMPORTED)
  target_include_directories(vodoe::bullet SYSTEM INTERFACE "${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}")
  target_compile_definitions(vodoe::bullet INTERFACE BT_USE_DOUBLE_PRECISION)
  target_link_directories(vodoe::bullet INTERFACE "${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS}")
  target_link_libraries(vodoe::bullet INTERFACE BulletDynamics-float64 BulletCollision-float64 LinearMath-float64)
endif()
# Random123 is header-only (librandom123-dev).
if(NOT TARGET vodoe::random123)
  add_library(vodoe::random123 INTERFACE IMPORTED)
  target_include_directories(vodoe::random123 SYSTEM INTERFACE "${RANDOM123_INCLUDE_DIR}")
endif()
