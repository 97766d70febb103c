# `make docs` (the target `docs`): the C++ API reference from the public headers, by Doxygen, into
# build/docs/html; its warnings go to build/docs/warnings.log, and the docs.api test fails on any.
find_program(IMD_DOXYGEN doxygen)
set(IMD_DOCS_OUTPUT ${CMAKE_BINARY_DIR}/docs)
configure_file(Doxyfile.in ${IMD_DOCS_OUTPUT}/Doxyfile @ONLY)
if(IMD_DOXYGEN)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${IMD_DOCS_OUTPUT}/html ${IMD_DOCS_OUTPUT}/warnings.log
    COMMAND ${IMD_DOXYGEN} ${IMD_DOCS_OUTPUT}/Doxyfile
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "API reference: ${IMD_DOCS_OUTPUT}/html/index.html"
    VERBATIM)
else()
  add_custom_target(docs COMMAND ${CMAKE_COMMAND} -E echo "make docs needs doxygen (scripts/install-deps.sh installs it)" COMMAND false)
endif()
