cmake_minimum_required(VERSION 3.25)
project(sdre VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the SDRE loop is numerics, a Debug build is an order of magnitude slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SDRE_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(SDRE_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SDRE_BUILD_BENCHMARKS "Build the benchmarks" ON)

option(SDRE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SDRE_FUZZ "Build the libFuzzer targets of tests/fuzz (needs CMAKE_CXX_COMPILER=clang++)" OFF)

# Sanitizers apply to every target (libraries, tests, the executable), so that the `sdre` runs of
# the tests are checked too. GCC's `undefined` leaves out float-cast-overflow; ask for it.
set(sdre_sanitizers address,undefined,float-cast-overflow)
if(SDRE_SANITIZE)
  add_compile_options(-fsanitize=${sdre_sanitizers} -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=${sdre_sanitizers})
endif()
if(SDRE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SDRE_FUZZ needs libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # fuzzer-no-link instruments the libraries; the targets link libFuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link,${sdre_sanitizers} -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=${sdre_sanitizers})
endif()

add_library(sdre_warnings INTERFACE)
target_compile_options(sdre_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${SDRE_WERROR}>:-Werror>)

# --- Dependencies: Debian 12 packages only (scripts/install-deps installs them) ---------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(LAPACK REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
# NLopt ships two config packages in Debian; pin the C++ one.
find_package(NLopt REQUIRED CONFIG HINTS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)   # Ipopt 3.11 has only ipopt.pc
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

include(GNUInstallDirs)
find_library(SLICOT_LIBRARY slicot REQUIRED)
# libyaml (libyaml-dev) has a pkg-config file but no CMake package: an imported target, which
# sdreConfig.cmake recreates, keeps absolute paths out of the export.
find_library(LIBYAML_LIBRARY yaml REQUIRED)
find_path(LIBYAML_INCLUDE_DIR yaml.h REQUIRED)
add_library(LibYAML::LibYAML UNKNOWN IMPORTED)
set_target_properties(LibYAML::LibYAML PROPERTIES IMPORTED_LOCATION ${LIBYAML_LIBRARY}
                                                  INTERFACE_INCLUDE_DIRECTORIES ${LIBYAML_INCLUDE_DIR})
include(cmake/sdreLinkDeps.cmake)  # sdre_run_deps, sdre_yaml, sdre_slicot: static or shared
# sdre_static_program, sdre_static_program_link, sdre_link_order: before the libraries, whose
# code sdre_link_order compiles a section per function.
include(cmake/sdreStaticProgram.cmake)

# Debian's matplotlib/numpy import only under the system interpreter, not the one on PATH.
set(SDRE_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with Debian's numpy, scipy, matplotlib")

# Version and git revision, recorded in every results file.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE SDRE_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SDRE_GIT_REVISION)
  set(SDRE_GIT_REVISION unknown)
else()
  # A commit re-runs this configure step, so that the revision in the results files is the one
  # built, not the one of the last configure: the build depends on HEAD and the branch it names.
  # logs/HEAD (the reflog) changes with every commit, also when the branch is only in packed-refs.
  foreach(ref HEAD logs/HEAD packed-refs)
    execute_process(COMMAND git rev-parse --git-path ${ref} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE ref_file OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    list(APPEND sdre_git_files ${ref_file})
  endforeach()
  execute_process(COMMAND git rev-parse --symbolic-full-name HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE branch OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(branch MATCHES "^refs/")
    execute_process(COMMAND git rev-parse --git-path ${branch} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE ref_file OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    list(APPEND sdre_git_files ${ref_file})
  endif()
  foreach(file IN LISTS sdre_git_files)
    get_filename_component(file "${file}" ABSOLUTE BASE_DIR ${CMAKE_SOURCE_DIR})
    if(EXISTS "${file}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${file}")
    endif()
  endforeach()
endif()
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/sdre/version.hpp @ONLY)

# --- Libraries, one per folder; dependencies run experiments -> analysis -> core -> solvers -----
function(sdre_folder_library name folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "/cli/(main|static_program|full_program)\\.cpp$")  # below
  list(FILTER sources EXCLUDE REGEX "/solvers/plugins/")  # the plugins below
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                                            $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
  # BUILD_INTERFACE: the warning flags are ours, not a dependency of the installed libraries.
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:sdre_warnings>)
  if(sdre_link_order)
    target_compile_options(${name} PRIVATE -ffunction-sections)
  endif()
endfunction()

sdre_folder_library(sdre_solvers solvers)
target_link_libraries(sdre_solvers PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:sdre_run_deps>
          "$<INSTALL_INTERFACE:LAPACK::LAPACK;SUNDIALS::cvode;SUNDIALS::nvecserial;SUNDIALS::sunmatrixdense;SUNDIALS::sunlinsoldense>"
          Threads::Threads ${CMAKE_DL_LIBS})
# Where the programs look for the plugins (rules 2 and 3 of solvers/plugin.hpp), and the
# versions of the libraries in them (solvers/library_versions.cpp).
set_property(SOURCE ${CMAKE_SOURCE_DIR}/solvers/plugin_folders.cpp
             APPEND PROPERTY COMPILE_DEFINITIONS
             SDRE_PLUGIN_RELATIVE_DIR="${SDRE_PLUGIN_RELATIVE_DIR}"
             SDRE_PLUGIN_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/sdre")
set_property(SOURCE ${CMAKE_SOURCE_DIR}/solvers/library_versions.cpp APPEND PROPERTY
             COMPILE_DEFINITIONS SDRE_IPOPT_VERSION="${IPOPT_VERSION}"
                                 SDRE_NLOPT_VERSION="${NLOPT_VERSION}")

# The plugins (solvers/plugin.hpp): Ipopt and NLopt, loaded by the programs only when a command
# needs them. In the build tree they sit where an install puts them relative to bin/, so that
# build/bin/* and PREFIX/bin/* find them by the same rule.
function(sdre_plugin name source)
  add_library(${name} MODULE ${CMAKE_SOURCE_DIR}/${source})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(${name} PRIVATE Eigen3::Eigen sdre_warnings)
  set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SDRE_PLUGIN_BUILD_DIR}
                                           CXX_VISIBILITY_PRESET hidden)
  if(NOT SDRE_SANITIZE AND NOT SDRE_FUZZ)  # clang's sanitizer runtimes resolve at exe link
    target_link_options(${name} PRIVATE -Wl,-z,defs)
  endif()
  add_dependencies(sdre_solvers ${name})  # whatever links the solvers can open it
endfunction()
sdre_plugin(sdre_ipopt solvers/plugins/ipopt_plugin.cpp)
target_link_libraries(sdre_ipopt PRIVATE PkgConfig::IPOPT)
sdre_plugin(sdre_nlopt solvers/plugins/nlopt_plugin.cpp)
target_link_libraries(sdre_nlopt PRIVATE ${NLOPT_LIBRARIES})
target_include_directories(sdre_nlopt PRIVATE ${NLOPT_INCLUDE_DIRS})

sdre_folder_library(sdre_core core)
target_link_libraries(sdre_core PUBLIC sdre_solvers Eigen3::Eigen)

sdre_folder_library(sdre_analysis analysis)
target_link_libraries(sdre_analysis PUBLIC sdre_core nlohmann_json::nlohmann_json)
target_compile_definitions(sdre_analysis PRIVATE SDRE_SYSTEM_PYTHON="${SDRE_SYSTEM_PYTHON}"
                                                 SDRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

sdre_folder_library(sdre_experiments experiments)
target_link_libraries(sdre_experiments PUBLIC sdre_analysis $<BUILD_INTERFACE:sdre_yaml>
                                              $<INSTALL_INTERFACE:LibYAML::LibYAML>
                                              nlohmann_json::nlohmann_json CLI11::CLI11
                                              Threads::Threads)
# SLICOT (libslicot-dev): the SB02MD baseline of `sdre bench riccati`, nothing else.
# An imported target (sdreConfig.cmake recreates it) keeps absolute paths out of the export.
add_library(SLICOT::SLICOT UNKNOWN IMPORTED)
set_target_properties(SLICOT::SLICOT PROPERTIES IMPORTED_LOCATION ${SLICOT_LIBRARY})
target_link_libraries(sdre_experiments PRIVATE $<BUILD_INTERFACE:sdre_slicot>
                                               "$<INSTALL_INTERFACE:SLICOT::SLICOT;LAPACK::LAPACK>")

add_library(sdre INTERFACE)
target_link_libraries(sdre INTERFACE sdre_experiments)
add_library(sdre::sdre ALIAS sdre)

# --- The programs (experiments/cli/program.hpp) ------------------------------------------------
# bin/sdre is the static program where SDRE_STATIC_PROGRAM is on, and then hands the commands that
# need a plugin over to the full program, lib/sdre/sdre-full; otherwise bin/sdre is the full one.
function(sdre_program target kind)
  add_executable(${target} experiments/cli/main.cpp experiments/cli/${kind}_program.cpp)
  target_link_libraries(${target} PRIVATE sdre_experiments sdre_warnings)
endfunction()
if(sdre_static_program)
  sdre_program(sdre_cli static)
  target_link_libraries(sdre_cli PRIVATE sdre_static_program_link)
  if(sdre_link_order)
    target_compile_options(sdre_cli PRIVATE -ffunction-sections)
    target_compile_definitions(sdre_cli PRIVATE SDRE_LINK_ORDERED)
    set_property(TARGET sdre_cli APPEND PROPERTY LINK_DEPENDS ${sdre_link_order_file})
  endif()
  sdre_program(sdre_full full)
  set_target_properties(sdre_full PROPERTIES OUTPUT_NAME sdre-full
                                             RUNTIME_OUTPUT_DIRECTORY ${SDRE_PLUGIN_BUILD_DIR})
  add_dependencies(sdre_cli sdre_full)  # whatever runs bin/sdre can hand over to it
else()
  sdre_program(sdre_cli full)
endif()
set_target_properties(sdre_cli PROPERTIES OUTPUT_NAME sdre)

# --- Install: libraries, headers, `sdre`, plots and data, the CMake package sdre::sdre ---------
include(cmake/sdreInstall.cmake)

# --- Tests and benchmarks ---------------------------------------------------------------------
if(SDRE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SDRE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SDRE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
