# The C++ example the README quotes, built into bin/ with the rest (tests/docs checks it).
add_executable(label_recording label_recording.cpp)
target_link_libraries(label_recording PRIVATE imd_pipeline imd_vulkan)
