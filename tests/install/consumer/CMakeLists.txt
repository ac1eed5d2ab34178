# A project outside the sdre tree that uses an installed sdre, as the README shows:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build
cmake_minimum_required(VERSION 3.25)
project(sdre_consumer LANGUAGES CXX)

find_package(sdre 0.1 CONFIG REQUIRED)
message(STATUS "sdre ${sdre_VERSION} from ${sdre_DIR}")
# tests/install passes the prefix it installed to: the package found must be that one.
if(DEFINED SDRE_EXPECTED_PREFIX AND NOT sdre_DIR MATCHES "^${SDRE_EXPECTED_PREFIX}/")
  message(FATAL_ERROR "found sdre in ${sdre_DIR}, not under ${SDRE_EXPECTED_PREFIX}")
endif()

add_executable(sdre_consumer main.cpp)
target_link_libraries(sdre_consumer PRIVATE sdre::sdre)
