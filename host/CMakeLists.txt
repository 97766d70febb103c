# Vulkan host code: context, memory, pipelines, and the GPU backends of the stages.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

# GLSL → SPIR-V at build time: a header embedding the words, and the .spv for spirv-val.
set(IMD_SHADER_DIR ${CMAKE_BINARY_DIR}/generated/shaders)
set(IMD_SHADERS harris_corners prepare_events prepare_events_parallel sort_keys corner_flags)
set(IMD_SHADER_HEADERS)
foreach(shader ${IMD_SHADERS})
  set(source ${CMAKE_SOURCE_DIR}/shaders/${shader}.comp)
  add_custom_command(
    OUTPUT ${IMD_SHADER_DIR}/${shader}_spv.h ${IMD_SHADER_DIR}/${shader}.spv
    COMMAND ${CMAKE_COMMAND} -E make_directory ${IMD_SHADER_DIR}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 --quiet --vn ${shader}_spv -o ${IMD_SHADER_DIR}/${shader}_spv.h ${source}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 --quiet -o ${IMD_SHADER_DIR}/${shader}.spv ${source}
    DEPENDS ${source}
    COMMENT "glslangValidator ${shader}.comp")
  list(APPEND IMD_SHADER_HEADERS ${IMD_SHADER_DIR}/${shader}_spv.h)
  add_test(NAME spirv_val_${shader} COMMAND ${SPIRV_VAL} --target-env vulkan1.2 ${IMD_SHADER_DIR}/${shader}.spv)
endforeach()
add_custom_target(imd_shaders DEPENDS ${IMD_SHADER_HEADERS})

add_library(imd_vulkan STATIC corner_backend.cpp vulkan_context.cpp vulkan_buffer.cpp vulkan_corner_detector.cpp prepare_pass.cpp)
add_dependencies(imd_vulkan imd_shaders)
target_include_directories(imd_vulkan PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/imd/host>
                           PRIVATE ${IMD_SHADER_DIR})
target_link_libraries(imd_vulkan PUBLIC Vulkan::Vulkan imd_corners)
