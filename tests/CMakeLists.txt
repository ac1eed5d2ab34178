find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One binary for the suite: every tests/**/*_test.cpp, mirroring the source folders.
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(sdre_tests ${test_sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cpp)
target_link_libraries(sdre_tests PRIVATE sdre_experiments Catch2::Catch2WithMain sdre_warnings)
# tests/support/allocation_counter.hpp: malloc, calloc and realloc are counted too (Eigen
# allocates with std::malloc).
target_link_options(sdre_tests PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
target_compile_definitions(sdre_tests PRIVATE
  SDRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  SDRE_SYSTEM_PYTHON="${SDRE_SYSTEM_PYTHON}"
  SDRE_CLI_PATH="$<TARGET_FILE:sdre_cli>"
  SDRE_STATIC_PROGRAM=$<BOOL:${sdre_static_program}>)
add_dependencies(sdre_tests sdre_cli)
if(sdre_static_program)
  target_compile_definitions(sdre_tests PRIVATE SDRE_FULL_PROGRAM_PATH="$<TARGET_FILE:sdre_full>")
endif()
catch_discover_tests(sdre_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR})

# --- The install tree and a consumer of the installed package (tests/install) ----------------
# Not in a sanitized tree: its static libraries need consumers linked with the same -fsanitize
# flags, which the package does not export. Packaging is what these tests check, and the normal
# build (make test) runs them.
if(NOT SDRE_SANITIZE)
  add_subdirectory(install)
endif()
