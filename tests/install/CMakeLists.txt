# The installed package (tests/install/install_test.sh): install.prefix installs the built tree
# into a scratch prefix (a fixture the others need), install.cleanup removes it. Release build
# only: the sanitizer build's libraries need the sanitizers' runtimes in every program that links
# them, which a consumer of the package does not have.
if(IMD_SANITIZE)
  return()
endif()
set(IMD_INSTALL_TEST_DIR ${CMAKE_BINARY_DIR}/install-test)
foreach(step prefix headers consumer pkgconfig python deb cleanup)
  add_test(NAME install.${step}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${step} ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${IMD_INSTALL_TEST_DIR}
            ${CMAKE_CXX_COMPILER} ${CMAKE_GENERATOR} ${CMAKE_INSTALL_LIBDIR} ${IMD_INSTALL_PYTHONDIR} ${Python_EXECUTABLE})
endforeach()
set_tests_properties(install.prefix install.headers install.consumer install.pkgconfig install.python install.deb install.cleanup PROPERTIES TIMEOUT 120)
set_tests_properties(install.prefix PROPERTIES FIXTURES_SETUP imd_installed)
set_tests_properties(install.headers install.consumer install.pkgconfig install.python PROPERTIES FIXTURES_REQUIRED imd_installed)
set_tests_properties(install.cleanup PROPERTIES FIXTURES_CLEANUP imd_installed)
# cpack stages its own install; beside the fixture so that the cleanup removes its files too.
set_tests_properties(install.deb PROPERTIES FIXTURES_REQUIRED imd_installed)
