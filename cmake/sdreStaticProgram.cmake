# SDRE_STATIC_PROGRAM: bin/sdre linked with -static (experiments/cli/program.hpp). A process of it
# starts without the dynamic loader and maps one file: on the machines of issue 4, where a page
# fault costs about 11 us, that is about 3 ms of a 15 ms `sdre run` (benchmarks/README.md).
# Default ON where the other run-time libraries are static already (SDRE_STATIC_DEPS) and glibc's
# and libstdc++'s archives link; OFF under the sanitizers (their runtimes are shared libraries).
include(CheckCXXSourceCompiles)

set(sdre_static_program_default OFF)
if(SDRE_STATIC_DEPS AND NOT SDRE_SANITIZE AND NOT SDRE_FUZZ)
  set(CMAKE_REQUIRED_LINK_OPTIONS -static)
  check_cxx_source_compiles("#include <iostream>\nint main() { std::cout << 1; }"
                            SDRE_STATIC_LINK_WORKS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(SDRE_STATIC_LINK_WORKS)
    set(sdre_static_program_default ON)
  endif()
endif()
option(SDRE_STATIC_PROGRAM "Link bin/sdre statically; commands that need a plugin then run in lib/sdre/sdre-full" ${sdre_static_program_default})
if(SDRE_STATIC_PROGRAM AND (SDRE_SANITIZE OR SDRE_FUZZ))
  message(FATAL_ERROR "SDRE_STATIC_PROGRAM cannot be combined with SDRE_SANITIZE or SDRE_FUZZ")
endif()
if(SDRE_STATIC_PROGRAM AND NOT SDRE_STATIC_DEPS)
  message(FATAL_ERROR "SDRE_STATIC_PROGRAM needs SDRE_STATIC_DEPS (the static archives of "
                      "SUNDIALS, yaml-cpp, LAPACK, BLAS, SLICOT and the Fortran runtime)")
endif()

add_library(sdre_static_program_link INTERFACE)
if(SDRE_STATIC_PROGRAM)
  message(STATUS "sdre: bin/sdre is static, lib/sdre/sdre-full runs the plugin commands (SDRE_STATIC_PROGRAM)")
  # libgfortran (LAPACK's Fortran runtime) calls these through weak references, which do not pull
  # them out of libc.a: without -u they are null, and the first Fortran unit closed at exit jumps
  # to address 0. strtoflt128 (libquadmath) is the other weak reference it calls.
  target_link_options(sdre_static_program_link INTERFACE -static
    LINKER:-u,pthread_mutex_init,-u,pthread_mutex_destroy,-u,pthread_cond_init
    LINKER:-u,pthread_cond_destroy,-u,pthread_cond_wait,-u,pthread_cond_broadcast
    LINKER:-u,strtoflt128)
endif()
