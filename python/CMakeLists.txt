# The Python package `imd`: the pybind11 module _imd (bindings/) and the pure-Python layer
# (imd/), assembled in ${CMAKE_BINARY_DIR}/python so that PYTHONPATH=build/python imports it
# from the build tree; `make install-python` copies it where Debian's python3 looks.

add_library(imd_python_bindings OBJECT
  bindings/arrays.cpp
  bindings/conversions.cpp
  bindings/io_bindings.cpp
  bindings/keywords.cpp
  bindings/model_bindings.cpp
  bindings/pipeline_bindings.cpp
  bindings/stage_bindings.cpp
  bindings/tools_bindings.cpp)
# imd_live: the command line's option helpers, whose checks the keywords run.
target_link_libraries(imd_python_bindings PUBLIC pybind11::module imd_pipeline imd_eval imd_sim imd_vulkan imd_live CLI11::CLI11)
target_include_directories(imd_python_bindings PRIVATE ${CMAKE_BINARY_DIR}/generated)
# pybind11 hides its types; what holds them must be hidden too.
set_target_properties(imd_python_bindings PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

pybind11_add_module(_imd MODULE bindings/module.cpp)
target_include_directories(_imd PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(_imd PRIVATE imd_python_bindings)
set_target_properties(_imd PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${IMD_PYTHON_DIR}/imd)

set(IMD_PYTHON_SOURCES __init__.py __init__.pyi _events.py _reader.py py.typed)
set(IMD_PYTHON_COPIES)
foreach(file ${IMD_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${IMD_PYTHON_DIR}/imd/${file}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/imd/${file} ${IMD_PYTHON_DIR}/imd/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/imd/${file})
  list(APPEND IMD_PYTHON_COPIES ${IMD_PYTHON_DIR}/imd/${file})
endforeach()
add_custom_target(imd_python ALL DEPENDS _imd ${IMD_PYTHON_COPIES})

install(DIRECTORY ${IMD_PYTHON_DIR}/imd DESTINATION ${IMD_INSTALL_PYTHONDIR} COMPONENT python PATTERN __pycache__ EXCLUDE)
