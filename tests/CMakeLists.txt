include(GoogleTest)

add_executable(imd_tests
  test_support.cpp
  classify/mahalanobis_classifier_test.cpp
  corners/cpu_avx512_detector_test.cpp
  corners/cpu_fast_detector_test.cpp
  corners/cpu_reference_detector_test.cpp
  corners/hd_sensor_corners_test.cpp
  corners/strip_threaded_detector_test.cpp
  egomotion/adaptive_window_estimator_test.cpp
  egomotion/clock_offset_estimator_test.cpp
  egomotion/egomotion_model_test.cpp
  egomotion/flow_field_model_test.cpp
  egomotion/model_folder_test.cpp
  egomotion/velocity_history_test.cpp
  eval/corner_quality_test.cpp
  eval/dense_label_evaluation_test.cpp
  eval/distance_timeline_test.cpp
  eval/even_sample_test.cpp
  eval/event_scores_test.cpp
  eval/object_matching_test.cpp
  eval/precision_recall_test.cpp
  eval/quantile_test.cpp
  eval/window_detection_test.cpp
  events/stream_slicer_test.cpp
  io/aedat4_test.cpp
  io/bag_reader_test.cpp
  io/bag_files_test.cpp
  io/bag_messages_test.cpp
  io/dsec_hdf5_test.cpp
  io/event_files_test.cpp
  io/evt3_writer_test.cpp
  io/native_format_test.cpp
  io/object_tracks_file_test.cpp
  io/prophesee_test.cpp
  io/proprioception_logs_test.cpp
  io/read_ahead_stream_test.cpp
  io/reordering_stream_test.cpp
  io/text_format_test.cpp
  io/yarp_log_test.cpp
  live/live_labeller_test.cpp
  live/live_node_core_test.cpp
  objects/normal_flow_test.cpp
  objects/object_segmenter_test.cpp
  parallel/worker_pool_test.cpp
  pipeline/independent_motion_pipeline_test.cpp
  pipeline/live_mode_test.cpp
  pipeline/time_base_test.cpp
  pipeline/recording_velocities_test.cpp
  pipeline/source_events_test.cpp
  pipeline/velocity_schedule_test.cpp
  sim/event_generator_test.cpp
  sim/hd_presets_test.cpp
  sim/head_kinematics_test.cpp
  sim/simulator_test.cpp
  sim/true_corners_test.cpp
  tracking/corner_tracker_test.cpp
  tracking/line_fit_test.cpp
  host/corner_backend_test.cpp
  host/vulkan_context_test.cpp
  host/vulkan_corner_detector_test.cpp
  host/vulkan_device_side_test.cpp
  host/vulkan_device_prepare_test.cpp
  bench_baseline/time_image_baseline_test.cpp
  cli/align_cli_test.cpp
  cli/bad_input_matrix_test.cpp
  cli/corner_quality_cli_test.cpp
  cli/corners_cli_test.cpp
  cli/eval_dense_cli_test.cpp
  cli/hd_sensor_cli_test.cpp
  cli/imd_cli_test.cpp
  cli/interruption_cli_test.cpp
  cli/option_values_test.cpp
  cli/run_live_cli_test.cpp
  cli/track_cli_test.cpp
  cli/train_run_cli_test.cpp)
set_target_properties(imd_tests PROPERTIES UNITY_BUILD ${IMD_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
target_include_directories(imd_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_include_directories(imd_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(imd_tests PRIVATE IMD_BINARY="$<TARGET_FILE:imd>")
add_dependencies(imd_tests imd)
target_link_libraries(imd_tests PRIVATE imd_io imd_sim imd_corners imd_tracking imd_pipeline imd_eval imd_vulkan imd_live imd_ros_core GTest::gtest_main ${HDF5_C_LIBRARIES}
  PkgConfig::LZ4 PkgConfig::ZSTD nlohmann_json::nlohmann_json)
gtest_discover_tests(imd_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The Python package's tests (pytest), one ctest entry per file so that they run in parallel;
# checked against the imd command line, which they find through IMD_BIN. In the sanitizer build
# the module is instrumented, so python3 (which is not) starts with the sanitizers' runtimes
# preloaded; their leak check stays off there, since the interpreter keeps its own allocations
# until exit by design.
set(IMD_PYTHON_TEST_ENV "PYTHONPATH=${IMD_PYTHON_DIR}" "IMD_BIN=$<TARGET_FILE:imd>" "PYTHONDONTWRITEBYTECODE=1")
if(IMD_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE IMD_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE IMD_LIBUBSAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND IMD_PYTHON_TEST_ENV "LD_PRELOAD=${IMD_LIBASAN} ${IMD_LIBUBSAN}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
# A ROS 1 bag written by rosbag from a simulated recording, against the folder it came from.
add_test(NAME cli.bag_recording
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/bag_recording_test.py --imd $<TARGET_FILE:imd>
          --work ${CMAKE_CURRENT_BINARY_DIR}/bag_recording)
set_tests_properties(cli.bag_recording PROPERTIES TIMEOUT 300 ENVIRONMENT "${IMD_PYTHON_TEST_ENV}")

foreach(python_test io stages refusals examples)
  add_test(NAME python.${python_test}
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${python_test}.py)
  set_tests_properties(python.${python_test} PROPERTIES TIMEOUT 600 ENVIRONMENT "${IMD_PYTHON_TEST_ENV}")
endforeach()

# The documentation's checks (docs/development.md): the generated part of docs/cli.md against
# `imd --help`, every link between the README and docs/, no reference to past work in them
# (sessions, issues, bare commits: docs.history), the README's and the tutorial's runnable blocks and its
# excerpt of examples/, and the API reference without a Doxygen warning. They test the text,
# not the code, so the Release build runs them and the sanitizer build does not.
if(NOT IMD_SANITIZE)
  add_test(NAME docs.cli COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/cli-doc.sh --check $<TARGET_FILE:imd>)
  add_test(NAME docs.links COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-doc-links.py ${PROJECT_SOURCE_DIR})
  add_test(NAME docs.history COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/history_test.sh ${PROJECT_SOURCE_DIR} ${Python_EXECUTABLE})
  add_test(NAME docs.readme COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${Python_EXECUTABLE})
  add_test(NAME docs.tutorial COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/tutorial_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${Python_EXECUTABLE})
  add_test(NAME docs.api COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/api_test.sh ${CMAKE_BINARY_DIR}/docs/Doxyfile)
  set_tests_properties(docs.readme docs.api PROPERTIES TIMEOUT 600)
endif()
