# Pipeline stages, one library per folder, in data-flow order.
add_library(imd_events STATIC events/stream_slicer.cpp)
# Headers are included by their folder ("pipeline/..."): from src/ here, from include/imd installed.
target_include_directories(imd_events PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/imd>)

add_library(imd_io STATIC
  io/aedat4_format.cpp
  io/atomic_output.cpp
  io/bag/bag_reader.cpp
  io/bag/chunk_decompression.cpp
  io/bag/mcap_reader.cpp
  io/bag/ros1_bag_reader.cpp
  io/bag/ros2_bag_folder.cpp
  io/bag/ros2_sqlite_reader.cpp
  io/bag/bag_event_stream.cpp
  io/bag/bag_motion_logs.cpp
  io/bag/bag_topic_choice.cpp
  io/bag/event_packet_decoder.cpp
  io/bag/ros_messages.cpp
  io/binary_input.cpp
  io/dat_format.cpp
  io/decoding_stream.cpp
  io/dsec_hdf5_format.cpp
  io/event_files.cpp
  io/event_validator.cpp
  io/evt2_format.cpp
  io/evt3_format.cpp
  io/line_reader.cpp
  io/output_folder.cpp
  io/quoted_input.cpp
  io/native_format.cpp
  io/object_tracks_file.cpp
  io/prophesee_header.cpp
  io/png_file.cpp
  io/proprioception_logs.cpp
  io/read_ahead_stream.cpp
  io/reordering_stream.cpp
  io/recording.cpp
  io/temporary_files.cpp
  io/text_format.cpp
  io/yarp_log_format.cpp)
add_dependencies(imd_io imd_flatbuffers)
target_include_directories(imd_io PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_include_directories(imd_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(imd_io PUBLIC imd_events Threads::Threads PRIVATE HDF5::HDF5 PkgConfig::LZ4 PkgConfig::ZSTD PNG::PNG SQLite::SQLite3 BZip2::BZip2)

add_library(imd_parallel STATIC parallel/worker_pool.cpp)
target_include_directories(imd_parallel PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/imd>)
target_link_libraries(imd_parallel PUBLIC Threads::Threads)

add_library(imd_corners STATIC
  corners/corner_detector.cpp
  corners/cpu_avx512_detector.cpp
  corners/cpu_detector.cpp
  corners/cpu_fast_detector.cpp
  corners/cpu_reference_detector.cpp
  corners/harris_parameters.cpp
  corners/harris_score.cpp
  corners/strip_threaded_detector.cpp
  corners/window_selection.cpp)
target_link_libraries(imd_corners PUBLIC imd_events imd_parallel)

configure_file(version.hpp.in ${CMAKE_BINARY_DIR}/generated/version.hpp @ONLY)

add_library(imd_sim STATIC
  sim/event_generator.cpp
  sim/head_kinematics.cpp
  sim/renderer.cpp
  sim/scene.cpp
  sim/simulation_config.cpp
  sim/simulator.cpp
  sim/trajectories.cpp
  sim/true_corners.cpp
  sim/world.cpp)
target_include_directories(imd_sim PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(imd_sim PUBLIC imd_io Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)

add_library(imd_tracking STATIC
  tracking/corner_tracker.cpp
  tracking/line_fit.cpp)
target_link_libraries(imd_tracking PUBLIC imd_events Eigen3::Eigen)

add_library(imd_egomotion STATIC
  egomotion/adaptive_window_estimator.cpp
  egomotion/clock_offset_estimator.cpp
  egomotion/egomotion_model.cpp
  egomotion/flow_field_model.cpp
  egomotion/flow_predictor.cpp
  egomotion/flow_statistics.cpp
  egomotion/model_folder.cpp
  egomotion/svr_regressor.cpp
  egomotion/velocity_history.cpp
  egomotion/velocity_source.cpp)
target_include_directories(imd_egomotion PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(imd_egomotion PUBLIC imd_tracking nlohmann_json::nlohmann_json PRIVATE imd_io svm OpenSSL::Crypto Threads::Threads)

add_library(imd_classify STATIC classify/mahalanobis_classifier.cpp)
target_link_libraries(imd_classify PUBLIC imd_egomotion)

add_library(imd_objects STATIC
  objects/normal_flow.cpp
  objects/object_segmenter.cpp
  objects/object_tracker.cpp
  objects/support_grid.cpp)
target_link_libraries(imd_objects PUBLIC imd_events)

add_library(imd_pipeline STATIC
  pipeline/flow_oracle.cpp
  pipeline/independent_motion_pipeline.cpp
  pipeline/load_shedder.cpp
  pipeline/model_training.cpp
  pipeline/realtime_replay.cpp
  pipeline/recording_velocities.cpp
  pipeline/training_samples.cpp
  pipeline/velocity_schedule.cpp)
target_link_libraries(imd_pipeline PUBLIC imd_io imd_corners imd_tracking imd_egomotion imd_classify imd_objects)

add_library(imd_eval STATIC
  eval/corner_quality.cpp
  eval/dense_label_evaluation.cpp
  eval/distance_timeline.cpp
  eval/flow_quality.cpp
  eval/frame_canvas.cpp
  eval/gnuplot_figure.cpp
  eval/label_evaluation.cpp
  eval/object_matching.cpp
  eval/precision_recall.cpp
  eval/window_detection.cpp)
target_link_libraries(imd_eval PUBLIC imd_io nlohmann_json::nlohmann_json)

add_executable(imd_core
  cli/main.cpp
  cli/align_command.cpp
  cli/classifier_options.cpp
  cli/convert_command.cpp
  cli/corner_quality_command.cpp
  cli/corners_command.cpp
  cli/devices_command.cpp
  cli/eval_command.cpp
  cli/harris_options.cpp
  cli/info_command.cpp
  cli/object_options.cpp
  cli/option_values.cpp
  cli/interruption.cpp
  cli/progress.cpp
  cli/bag_topic_options.cpp
  cli/read_options.cpp
  cli/render_command.cpp
  cli/reorder_window_option.cpp
  cli/run_command.cpp
  cli/simulate_command.cpp
  cli/track_command.cpp
  cli/train_command.cpp
  cli/tracker_options.cpp
  cli/training_options.cpp
  cli/time_offset_option.cpp
  cli/velocity_options.cpp)
set_target_properties(imd_core PROPERTIES UNITY_BUILD ${IMD_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 6 OUTPUT_NAME imd-core
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBEXECDIR}/imd)
target_link_libraries(imd_core PRIVATE imd_io imd_sim imd_corners imd_tracking imd_pipeline imd_eval imd_vulkan CLI11::CLI11 nlohmann_json::nlohmann_json)
# The program users start (cli/launcher.cpp: static, it blocks SIGINT and SIGTERM before
# imd-core's libraries load), running imd-core from libexec, in the build folder as installed.
file(RELATIVE_PATH IMD_CORE_FROM_BINDIR ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR} ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBEXECDIR}/imd/imd-core)
add_executable(imd cli/launcher.cpp)
target_compile_definitions(imd PRIVATE IMD_CORE_FROM_BINDIR="${IMD_CORE_FROM_BINDIR}")
# Static, so no sanitizer runtime (a sanitizer build checks imd-core).
target_compile_options(imd PRIVATE -fno-sanitize=all)
target_link_options(imd PRIVATE -fno-sanitize=all -static)
set_target_properties(imd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
add_dependencies(imd imd_core)

# imd run for a robot, as a class without middleware (the ROS node in ros/ wraps it), with imd
# run's own option helpers compiled in, so that its parameters mean what the command line's do.
add_library(imd_live STATIC
  live/live_labeller.cpp
  live/live_settings.cpp
  cli/bag_topic_options.cpp
  cli/classifier_options.cpp
  cli/harris_options.cpp
  cli/object_options.cpp
  cli/option_values.cpp
  cli/read_options.cpp
  cli/reorder_window_option.cpp
  cli/time_offset_option.cpp
  cli/tracker_options.cpp
  cli/training_options.cpp
  cli/velocity_options.cpp)
set_target_properties(imd_live PROPERTIES UNITY_BUILD ${IMD_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
target_link_libraries(imd_live PUBLIC imd_pipeline imd_vulkan PRIVATE CLI11::CLI11)
