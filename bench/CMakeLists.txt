# Throughput programs; speed is claimed only from these, never from timed tests.
add_executable(bench_readers bench_readers.cpp)
target_link_libraries(bench_readers PRIVATE imd_io CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(bench_simulator bench_simulator.cpp)
target_link_libraries(bench_simulator PRIVATE imd_sim CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(bench_corners bench_corners.cpp)
target_link_libraries(bench_corners PRIVATE imd_sim imd_corners imd_vulkan CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(bench_device_prepare bench_device_prepare.cpp)
target_link_libraries(bench_device_prepare PRIVATE imd_sim imd_vulkan CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(bench_tracking bench_tracking.cpp)
target_link_libraries(bench_tracking PRIVATE imd_sim imd_corners imd_tracking CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(bench_latency bench_latency.cpp)
target_link_libraries(bench_latency PRIVATE imd_sim imd_pipeline imd_eval imd_vulkan CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE imd_sim imd_pipeline CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(bench_pipeline_memory bench_pipeline_memory.cpp)
target_link_libraries(bench_pipeline_memory PRIVATE imd_pipeline imd_vulkan CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(bench_hd bench_hd.cpp)
target_link_libraries(bench_hd PRIVATE imd_sim imd_pipeline CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(bench_soak bench_soak.cpp)
target_link_libraries(bench_soak PRIVATE imd_sim imd_pipeline imd_eval CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(bench_soak imd)

add_executable(time_image_baseline time_image_baseline.cpp)
target_link_libraries(time_image_baseline PRIVATE imd_io imd_egomotion imd_pipeline CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET imd_tests)
  add_dependencies(imd_tests time_image_baseline)  # tests/bench_baseline runs it
endif()
