# SDRE_STATIC_PROGRAM (AUTO, ON or OFF): bin/sdre linked with -static (experiments/cli/program.hpp).
# A process of it starts without the dynamic loader and maps one file: on the machines of issue 4,
# where a page fault costs about 11 us, that is about 3 ms of a 15 ms `sdre run`
# (benchmarks/README.md). AUTO, the default, is decided at every configure: on where the other
# run-time libraries are static already (SDRE_STATIC_DEPS) and glibc's and libstdc++'s archives
# link, off under the sanitizers (their runtimes are shared libraries). Defines
#   sdre_static_program        the decision, for the rest of the build
#   sdre_static_program_link   the link options of the static program
include(CheckCXXSourceCompiles)

# A cache option NAME of AUTO (the default), ON or OFF; sets `out` to the choice in capitals.
function(sdre_auto_option name doc out)
  set(${name} AUTO CACHE STRING "${doc}: AUTO, ON or OFF")
  set_property(CACHE ${name} PROPERTY STRINGS AUTO ON OFF)
  string(TOUPPER "${${name}}" choice)
  if(NOT choice MATCHES "^(AUTO|ON|OFF)$")
    message(FATAL_ERROR "${name} is '${${name}}': expected AUTO, ON or OFF")
  endif()
  set(${out} ${choice} PARENT_SCOPE)
endfunction()

sdre_auto_option(SDRE_STATIC_PROGRAM
  "bin/sdre linked -static, plugin commands in lib/sdre/sdre-full" sdre_static_program_choice)

set(sdre_static_program_possible OFF)
if(SDRE_STATIC_DEPS AND NOT SDRE_SANITIZE AND NOT SDRE_FUZZ)
  set(CMAKE_REQUIRED_LINK_OPTIONS -static)
  check_cxx_source_compiles("#include <iostream>\nint main() { std::cout << 1; }"
                            SDRE_STATIC_LINK_WORKS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  set(sdre_static_program_possible ${SDRE_STATIC_LINK_WORKS})
endif()
if(sdre_static_program_choice STREQUAL "AUTO")
  set(sdre_static_program ${sdre_static_program_possible})
elseif(sdre_static_program_choice STREQUAL "ON")
  if(SDRE_SANITIZE OR SDRE_FUZZ)
    message(FATAL_ERROR "SDRE_STATIC_PROGRAM=ON cannot be combined with SDRE_SANITIZE or "
                        "SDRE_FUZZ (use AUTO or OFF)")
  elseif(NOT SDRE_STATIC_DEPS)
    message(FATAL_ERROR "SDRE_STATIC_PROGRAM=ON needs SDRE_STATIC_DEPS (the static archives of "
                        "SUNDIALS, libyaml, LAPACK, BLAS, SLICOT and the Fortran runtime)")
  elseif(NOT sdre_static_program_possible)
    message(FATAL_ERROR "SDRE_STATIC_PROGRAM=ON: a program linked with -static does not link here "
                        "(glibc's and libstdc++'s archives: libc6-dev, libstdc++-12-dev)")
  endif()
  set(sdre_static_program ON)
else()
  set(sdre_static_program OFF)
endif()

add_library(sdre_static_program_link INTERFACE)
if(sdre_static_program)
  message(STATUS "sdre: bin/sdre is static, lib/sdre/sdre-full runs the plugin commands (SDRE_STATIC_PROGRAM)")
  # libgfortran (LAPACK's Fortran runtime) calls these through weak references, which do not pull
  # them out of libc.a: without -u they are null, and the first Fortran unit closed at exit jumps
  # to address 0. strtoflt128 (libquadmath) is the other weak reference it calls.
  target_link_options(sdre_static_program_link INTERFACE -static
    LINKER:-u,pthread_mutex_init,-u,pthread_mutex_destroy,-u,pthread_cond_init
    LINKER:-u,pthread_cond_destroy,-u,pthread_cond_wait,-u,pthread_cond_broadcast
    LINKER:-u,strtoflt128)
endif()

# SDRE_LINK_ORDER (AUTO, ON or OFF): the static program linked by lld with the functions that
# typical runs execute placed together at the front of its code (cmake/sdre-link-order.txt, made
# by scripts/make-link-order), and sdre's own code compiled a section per function so that only
# those move. Without it a 1 s `sdre run` touches nearly every 64 KiB of the program's 4.5 MiB of
# code, each a page fault: about 1.1 ms of its 7.3 ms here (benchmarks/README.md, tenth session).
# AUTO, the default: on with the static program where `-fuse-ld=lld` links (Debian's lld).
# Defines sdre_link_order, the decision.
sdre_auto_option(SDRE_LINK_ORDER
  "The static sdre linked by lld in the order of cmake/sdre-link-order.txt" sdre_link_order_choice)
set(sdre_link_order OFF)
set(sdre_link_order_file ${CMAKE_SOURCE_DIR}/cmake/sdre-link-order.txt)
if(sdre_static_program AND NOT sdre_link_order_choice STREQUAL "OFF")
  set(CMAKE_REQUIRED_LINK_OPTIONS -fuse-ld=lld)
  check_cxx_source_compiles("int main() { return 0; }" SDRE_LLD_LINKS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(SDRE_LLD_LINKS)
    set(sdre_link_order ON)
  elseif(sdre_link_order_choice STREQUAL "ON")
    message(FATAL_ERROR "SDRE_LINK_ORDER=ON: -fuse-ld=lld does not link here (Debian's lld)")
  endif()
elseif(sdre_link_order_choice STREQUAL "ON")
  message(FATAL_ERROR "SDRE_LINK_ORDER=ON needs the static program (SDRE_STATIC_PROGRAM)")
endif()
if(sdre_link_order)
  message(STATUS "sdre: bin/sdre is linked by lld in the order of cmake/sdre-link-order.txt (SDRE_LINK_ORDER)")
  # A listed function that no longer exists is no error: the list is a profile, not a spec.
  target_link_options(sdre_static_program_link INTERFACE -fuse-ld=lld
    LINKER:--symbol-ordering-file=${sdre_link_order_file} LINKER:--no-warn-symbol-ordering)
endif()
