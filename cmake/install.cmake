# `cmake --install build [--prefix DIR]`: the imd program (component runtime), the stages' static
# libraries with their headers, a CMake package (find_package(imd), targets imd::NAME) and imd.pc
# for pkg-config (component development); python/CMakeLists.txt installs the Python package
# (component python). Installing builds nothing: it copies what the build made, and neither the
# install target nor cpack (packaging.cmake) builds first, so that packaging a built tree never
# starts a build.
include(CMakePackageConfigHelpers)
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

# Every installed library, each before the ones it links: imd.pc lists them in this order, which
# static linking needs.
set(IMD_INSTALLED_LIBRARIES imd_pipeline imd_eval imd_sim imd_vulkan imd_classify imd_egomotion imd_objects
    imd_tracking imd_corners imd_parallel imd_io imd_events)
set(IMD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/imd)

install(TARGETS imd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(TARGETS imd_core RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/imd COMPONENT runtime)
install(TARGETS ${IMD_INSTALLED_LIBRARIES} EXPORT imdTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)

# Each library's headers keep their folder under include/imd, so that "pipeline/..." includes as
# in the sources; host/'s (imd_vulkan) are included by name ("corner_backend.hpp"), from
# include/imd/host. No public header includes a generated one (version.hpp, the shaders' words,
# the flatbuffers).
foreach(library ${IMD_INSTALLED_LIBRARIES})
  string(REGEX REPLACE "^imd_" "" name ${library})
  set_target_properties(${library} PROPERTIES EXPORT_NAME ${name})  # imd::pipeline, imd::vulkan, ...
  target_compile_features(${library} INTERFACE cxx_std_20)          # the headers are C++20 (std::span, concepts)
  if(library STREQUAL imd_vulkan)
    set(headers host)
    set(name host)
  else()
    set(headers src/${name})
  endif()
  install(DIRECTORY ${headers}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/imd/${name} COMPONENT development
          FILES_MATCHING PATTERN "*.hpp" PATTERN aedat4 EXCLUDE)
endforeach()

install(EXPORT imdTargets NAMESPACE imd:: DESTINATION ${IMD_INSTALL_CMAKEDIR} COMPONENT development)
configure_package_config_file(cmake/imdConfig.cmake.in ${CMAKE_BINARY_DIR}/cmake/imdConfig.cmake
                              INSTALL_DESTINATION ${IMD_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/imdConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/imdConfig.cmake ${CMAKE_BINARY_DIR}/cmake/imdConfigVersion.cmake
        DESTINATION ${IMD_INSTALL_CMAKEDIR} COMPONENT development)

# imd.pc finds the prefix from its own place (${pcfiledir}), so that an installed tree can move.
file(RELATIVE_PATH IMD_PC_PREFIX_FROM_PCFILEDIR /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
list(TRANSFORM IMD_INSTALLED_LIBRARIES PREPEND "-l" OUTPUT_VARIABLE IMD_PC_LIBRARIES)
list(JOIN IMD_PC_LIBRARIES " " IMD_PC_LIBRARIES)
configure_file(cmake/imd.pc.in ${CMAKE_BINARY_DIR}/cmake/imd.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/cmake/imd.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT development)
