# The steps of tests/install (cmake -P with -DSTEP=install|consumer|cli and the paths).
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGV}")
    message(FATAL_ERROR "${command}\nexited with ${rc}:\n${out}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

function(expect_file path)
  if(NOT EXISTS ${path})
    message(FATAL_ERROR "the install has no ${path}")
  endif()
endfunction()

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE ${WORK_DIR})
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
  foreach(f bin/sdre include/sdre/core/arm_model.hpp include/sdre/sdre/version.hpp
            lib/libsdre_solvers.a lib/libsdre_experiments.a lib/sdre/libsdre_ipopt.so
            lib/sdre/libsdre_nlopt.so lib/cmake/sdre/sdreConfig.cmake
            lib/cmake/sdre/sdreConfigVersion.cmake lib/cmake/sdre/sdreTargets.cmake
            share/sdre/revision share/sdre/plots/run_report.py share/sdre/plots/report_common.py
            share/sdre/data/arms/nakayama2015-printed.yaml
            share/sdre/data/benchmarks/nakayama2015-printed-sdre.json
            share/sdre/experiments/nakayama2015/paper.yaml)
    expect_file(${PREFIX}/${f})
  endforeach()
  if(STATIC_PROGRAM)  # the full program the static bin/sdre hands plugin commands to
    expect_file(${PREFIX}/lib/sdre/sdre-full)
  endif()
  # Relocatable: no path of the build or source tree in the package.
  file(READ ${PREFIX}/lib/cmake/sdre/sdreTargets.cmake targets)
  string(FIND "${targets}" "${BUILD_DIR}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "sdreTargets.cmake names the build tree ${BUILD_DIR}")
  endif()
elseif(STEP STREQUAL "consumer")
  set(build ${WORK_DIR}/consumer-build)
  file(REMOVE_RECURSE ${build})
  run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${build} -G ${GENERATOR}
      -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${PREFIX}
      -DSDRE_EXPECTED_PREFIX=${PREFIX} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
  run(${CMAKE_COMMAND} --build ${build})
  # Installed next to `sdre`, so that it finds the share tree as an installed program does.
  file(COPY ${build}/sdre_consumer DESTINATION ${PREFIX}/bin)
elseif(STEP STREQUAL "cli")
  # The installed `sdre` on the installed example: the arm path is relative to the experiment,
  # the report script comes from share/sdre/plots.
  set(out ${WORK_DIR}/run)
  run(${PREFIX}/bin/sdre run ${PREFIX}/share/sdre/experiments/nakayama2015/paper.yaml --out ${out}
      --force)
  message("${output}")
  expect_file(${out}/summary.json)
  expect_file(${out}/report.html)
  if(NOT output MATCHES "report: +[^\n]*report.html")
    message(FATAL_ERROR "no report from the installed plots:\n${output}")
  endif()
  # A plugin command: the installed Ipopt plugin, through the installed sdre-full where bin/sdre
  # is the static program.
  file(WRITE ${WORK_DIR}/care.json
       "{\"A\": [[0,1],[-2,-3]], \"B\": [[0],[1]], \"Q\": [[1,0],[0,1]], \"R\": [[1]]}")
  run(${PREFIX}/bin/sdre care --backend ipopt-lmi ${WORK_DIR}/care.json)
  if(NOT output MATCHES "status +solved")
    message(FATAL_ERROR "the installed sdre did not solve with ipopt-lmi:\n${output}")
  endif()
else()
  message(FATAL_ERROR "STEP must be install, consumer or cli, not '${STEP}'")
endif()
