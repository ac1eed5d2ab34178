# `cmake --install BUILD --prefix P` installs
#   P/lib/libsdre_{solvers,core,analysis,experiments}.a
#   P/include/sdre/{core,solvers,analysis,experiments}/*.hpp and P/include/sdre/sdre/version.hpp:
#       the layout the code includes them with (#include "core/arm_model.hpp"), under include/sdre
#   P/bin/sdre, and P/lib/sdre/sdre-full when bin/sdre is the static program
#   P/lib/sdre/libsdre_{ipopt,nlopt}.so: the plugins (solvers/plugin.hpp), opened on first use
#   P/share/sdre/{plots,data,experiments}: what the reports and the commands read at run time
#       (found by analysis/resources.hpp), and a revision stamp
#   P/lib/cmake/sdre: the package, so that another project can
#       find_package(sdre CONFIG REQUIRED)
#       target_link_libraries(app PRIVATE sdre::sdre)
# Included from the top-level CMakeLists.txt after every target is defined.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SDRE_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/sdre)
set(SDRE_INSTALL_SHAREDIR ${CMAKE_INSTALL_DATADIR}/sdre)
set(SDRE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/sdre)

# Public headers: one file set per library, so that the exported targets carry include/sdre.
foreach(folder solvers core analysis experiments)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.hpp)
  target_sources(sdre_${folder} PUBLIC FILE_SET HEADERS BASE_DIRS ${CMAKE_SOURCE_DIR}
                                       FILES ${headers})
endforeach()
# The headers use C++20: a consumer compiles them as C++20 whatever its own default.
target_compile_features(sdre_solvers PUBLIC cxx_std_20)

# Where an install from this build puts its share tree (rule 3 of analysis/resources.hpp), and the
# stamp that tells it apart from an older install there.
set_property(SOURCE ${CMAKE_SOURCE_DIR}/analysis/resources.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             SDRE_INSTALL_SHARE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/sdre")
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/generated/share/revision
     CONTENT "@PROJECT_VERSION@ @SDRE_GIT_REVISION@\n" @ONLY)

install(TARGETS sdre_solvers sdre_core sdre_analysis sdre_experiments sdre
        EXPORT sdreTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        FILE_SET HEADERS DESTINATION ${SDRE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_BINARY_DIR}/generated/sdre/version.hpp
        DESTINATION ${SDRE_INSTALL_INCLUDEDIR}/sdre)
install(TARGETS sdre_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The full program beside the plugins, where the static bin/sdre looks for it
# (experiments/cli/program.hpp).
if(sdre_static_program)
  install(TARGETS sdre_full RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/sdre)
endif()
# The plugins (solvers/plugin.hpp), where bin/sdre and the configured install dir look for them.
install(TARGETS sdre_ipopt sdre_nlopt LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/sdre)

install(DIRECTORY ${CMAKE_SOURCE_DIR}/analysis/plots/ DESTINATION ${SDRE_INSTALL_SHAREDIR}/plots
        FILES_MATCHING PATTERN "*.py" PATTERN "*.md" PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/ DESTINATION ${SDRE_INSTALL_SHAREDIR}/data)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/experiments/nakayama2015
        DESTINATION ${SDRE_INSTALL_SHAREDIR}/experiments
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.md" PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(FILES ${CMAKE_BINARY_DIR}/generated/share/revision DESTINATION ${SDRE_INSTALL_SHAREDIR})

install(EXPORT sdreTargets NAMESPACE sdre:: DESTINATION ${SDRE_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/sdreConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/generated/cmake/sdreConfig.cmake
                              INSTALL_DESTINATION ${SDRE_INSTALL_CMAKEDIR}
                              PATH_VARS SDRE_INSTALL_SHAREDIR)
# 0.x: a minor version may break the interface.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/cmake/sdreConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/cmake/sdreConfig.cmake
              ${CMAKE_BINARY_DIR}/generated/cmake/sdreConfigVersion.cmake
        DESTINATION ${SDRE_INSTALL_CMAKEDIR})
