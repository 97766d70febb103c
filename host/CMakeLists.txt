# Vulkan host code: context, memory, pipelines, and the GPU backends of the stages.
add_library(imd_vulkan STATIC vulkan_context.cpp)
target_include_directories(imd_vulkan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(imd_vulkan PUBLIC Vulkan::Vulkan)
