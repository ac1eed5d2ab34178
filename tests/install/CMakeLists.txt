# The install and a program built against it: `cmake --install` of this build tree into
# work/prefix, the consumer in consumer/ configured with find_package(sdre) and built against that
# prefix, then run from prefix/bin (so that the library finds plots and data in the install, rule 2
# of analysis/resources.hpp), and the installed `sdre` on the installed data.
#
# Fixtures order the steps; the lock keeps them off the shared work directory at the same time.
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(prefix ${work}/prefix)
set(driver ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK_DIR=${work} -DPREFIX=${prefix}
           -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
           -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
           -DSTATIC_PROGRAM=${sdre_static_program})
set(script ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)

add_test(NAME install.tree COMMAND ${driver} -DSTEP=install -P ${script})
add_test(NAME install.consumer.build COMMAND ${driver} -DSTEP=consumer -P ${script})
add_test(NAME install.consumer.run COMMAND ${prefix}/bin/sdre_consumer ${prefix}/share/sdre)
add_test(NAME install.cli.run COMMAND ${driver} -DSTEP=cli -P ${script})

set_tests_properties(install.tree PROPERTIES FIXTURES_SETUP sdre_installed)
set_tests_properties(install.consumer.build PROPERTIES FIXTURES_REQUIRED sdre_installed
                                                       FIXTURES_SETUP sdre_consumer)
set_tests_properties(install.consumer.run PROPERTIES FIXTURES_REQUIRED "sdre_installed;sdre_consumer")
set_tests_properties(install.cli.run PROPERTIES FIXTURES_REQUIRED sdre_installed)
set_tests_properties(install.tree install.consumer.build install.consumer.run install.cli.run
                     PROPERTIES RESOURCE_LOCK sdre_install_prefix LABELS install
                                ENVIRONMENT_MODIFICATION SDRE_SHARE_DIR=unset:)
