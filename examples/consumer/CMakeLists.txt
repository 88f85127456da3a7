# A program built against an installed vodoe with find_package(vodoe) alone — the template of a
# user's own project. scripts/check-consumer.sh builds it against a fresh `cmake --install`
# prefix and scripts/check-package.sh against the installed Debian package vodoe-dev:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=/where/vodoe/is/installed
#   cmake --build build/consumer && build/consumer/vodoe_consumer /tmp
cmake_minimum_required(VERSION 3.25)
project(vodoe_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)  # vodoe's headers are C++20
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(vodoe 0.1 REQUIRED)
message(STATUS "vodoe ${vodoe_VERSION} from ${vodoe_DIR}")

add_executable(vodoe_consumer main.cc)
# vodoe::vodoe is every module; vodoe::estimation alone would do for identification only.
target_link_libraries(vodoe_consumer PRIVATE vodoe::vodoe)
target_compile_definitions(vodoe_consumer PRIVATE VODOE_FOUND_VERSION="${vodoe_VERSION}")
