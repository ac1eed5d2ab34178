# How the programs of this build link the libraries every `sdre run` needs (issue 4: a run's
# process start is dominated by loading shared libraries; benchmarks/README.md). Defines
#   sdre_run_deps  SUNDIALS CVODE (+ nvecserial, sunmatrixdense, sunlinsoldense) and LAPACK/BLAS
#   sdre_yaml      libyaml (experiments/yaml_reader.cpp)
#   sdre_slicot    SLICOT (only `sdre bench riccati` and the tests call it) with LAPACK/BLAS
# With SDRE_STATIC_DEPS (default ON where Debian's .a files are all found) they are the static
# archives, with the Fortran runtime LAPACK needs (libgfortran.a, libquadmath.a from GCC's own
# folder); otherwise the shared libraries. libstdc++ stays shared: the plugins (Ipopt, NLopt;
# solvers/plugin.hpp) use it too, and two copies in one process would not share their state. An
# exception thrown by one copy and caught by the other leaves std::uncaught_exceptions() wrong in
# both, and exceptions cross the plugin table both ways (benchmarks/README.md, fast-loop).
# The static bin/sdre links everything statically and opens no plugin
# (cmake/sdreStaticProgram.cmake).
# Only the build uses these targets: an installed package links the shared libraries (the
# $<INSTALL_INTERFACE> of each library in CMakeLists.txt), so that its consumers need no archives.
set(sdre_static_archives "")
set(sdre_static_missing "")
macro(sdre_find_archive var name)
  find_library(${var} NAMES ${name} PATH_SUFFIXES lapack blas NO_CACHE)
  if(${var})
    list(APPEND sdre_static_archives ${${var}})
  else()
    list(APPEND sdre_static_missing ${name})
  endif()
endmacro()
macro(sdre_find_gcc_archive var name)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${name}
                  OUTPUT_VARIABLE ${var} OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(IS_ABSOLUTE "${${var}}" AND EXISTS "${${var}}")
    list(APPEND sdre_static_archives ${${var}})
  else()
    set(${var} "")
    list(APPEND sdre_static_missing ${name})
  endif()
endmacro()
sdre_find_archive(sdre_a_cvode libsundials_cvode.a)
sdre_find_archive(sdre_a_nvecserial libsundials_nvecserial.a)
sdre_find_archive(sdre_a_sunmatrixdense libsundials_sunmatrixdense.a)
sdre_find_archive(sdre_a_sunlinsoldense libsundials_sunlinsoldense.a)
sdre_find_archive(sdre_a_yaml libyaml.a)
sdre_find_archive(sdre_a_slicot libslicot.a)
sdre_find_archive(sdre_a_lapack liblapack.a)
sdre_find_archive(sdre_a_blas libblas.a)
sdre_find_gcc_archive(sdre_a_gfortran libgfortran.a)
sdre_find_gcc_archive(sdre_a_quadmath libquadmath.a)

if(sdre_static_missing)
  set(sdre_static_default OFF)
else()
  set(sdre_static_default ON)
endif()
option(SDRE_STATIC_DEPS "Link SUNDIALS, libyaml, LAPACK, BLAS, SLICOT and the Fortran runtime statically into the programs (faster process start)" ${sdre_static_default})
if(SDRE_STATIC_DEPS AND sdre_static_missing)
  message(WARNING "SDRE_STATIC_DEPS: no ${sdre_static_missing} (Debian: libsundials-dev, "
                  "libyaml-dev, libslicot-dev, liblapack-dev, libblas-dev, libgfortran-12-dev, "
                  "libgcc-12-dev; scripts/install-deps); linking the shared libraries instead")
  set(SDRE_STATIC_DEPS OFF CACHE BOOL "" FORCE)
elseif(NOT SDRE_STATIC_DEPS AND sdre_static_missing)
  message(STATUS "sdre: shared SUNDIALS, libyaml, LAPACK, SLICOT (no ${sdre_static_missing})")
endif()

add_library(sdre_run_deps INTERFACE)
add_library(sdre_yaml INTERFACE)
add_library(sdre_slicot INTERFACE)
if(SDRE_STATIC_DEPS)
  message(STATUS "sdre: static SUNDIALS, libyaml, LAPACK, BLAS, SLICOT, gfortran (SDRE_STATIC_DEPS)")
  # In link order: each archive before the ones it needs. The headers are in /usr/include.
  add_library(sdre_lapack_static INTERFACE)
  target_link_libraries(sdre_lapack_static INTERFACE ${sdre_a_lapack} ${sdre_a_blas}
                                                     ${sdre_a_gfortran} ${sdre_a_quadmath} m)
  target_link_libraries(sdre_run_deps INTERFACE
    ${sdre_a_cvode} ${sdre_a_sunlinsoldense} ${sdre_a_sunmatrixdense} ${sdre_a_nvecserial}
    sdre_lapack_static)
  target_link_libraries(sdre_yaml INTERFACE ${sdre_a_yaml})
  target_include_directories(sdre_yaml INTERFACE ${LIBYAML_INCLUDE_DIR})
  target_link_libraries(sdre_slicot INTERFACE ${sdre_a_slicot} sdre_lapack_static)
else()
  target_link_libraries(sdre_run_deps INTERFACE LAPACK::LAPACK SUNDIALS::cvode SUNDIALS::nvecserial
                                                SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
  target_link_libraries(sdre_yaml INTERFACE LibYAML::LibYAML)
  target_link_libraries(sdre_slicot INTERFACE ${SLICOT_LIBRARY} LAPACK::LAPACK)
endif()

# Where the plugins go (solvers/plugin.hpp): PREFIX/<libdir>/sdre in an install, the same place
# relative to bin/ in the build tree.
file(RELATIVE_PATH SDRE_PLUGIN_RELATIVE_DIR ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/sdre)
cmake_path(ABSOLUTE_PATH SDRE_PLUGIN_RELATIVE_DIR BASE_DIRECTORY ${CMAKE_BINARY_DIR}/bin
           NORMALIZE OUTPUT_VARIABLE SDRE_PLUGIN_BUILD_DIR)
