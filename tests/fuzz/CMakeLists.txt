# Fuzz targets, one per parser. Without IMD_FUZZ each is linked with replay_main.cpp and ctest
# replays its seeds and regression inputs through it (in the Release and the sanitizer build);
# with IMD_FUZZ (clang, `make fuzz`) each is a libFuzzer binary.

set(IMD_FUZZ_FORMATS native text evt2 evt3 dat aedat4 hdf5 yarp)
set(IMD_FUZZ_TARGETS)
foreach(format ${IMD_FUZZ_FORMATS})
  add_executable(fuzz_${format} fuzz_event_reader.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE IMD_FUZZ_FORMAT="${format}")
  target_link_libraries(fuzz_${format} PRIVATE imd_io)
  list(APPEND IMD_FUZZ_TARGETS fuzz_${format})
endforeach()
add_executable(fuzz_motion_log fuzz_motion_log.cpp)
target_link_libraries(fuzz_motion_log PRIVATE imd_io)
add_executable(fuzz_object_logs fuzz_object_logs.cpp)
target_link_libraries(fuzz_object_logs PRIVATE imd_io)
add_executable(fuzz_event_array fuzz_event_array.cpp)
target_link_libraries(fuzz_event_array PRIVATE imd_io)
add_executable(fuzz_model_folder fuzz_model_folder.cpp)
target_link_libraries(fuzz_model_folder PRIVATE imd_egomotion)
add_executable(fuzz_simulation_config fuzz_simulation_config.cpp)
target_link_libraries(fuzz_simulation_config PRIVATE imd_sim)
list(APPEND IMD_FUZZ_TARGETS fuzz_motion_log fuzz_object_logs fuzz_event_array fuzz_model_folder fuzz_simulation_config)

foreach(target ${IMD_FUZZ_TARGETS})
  if(IMD_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${target} PRIVATE replay_main.cpp)
  endif()
endforeach()
add_custom_target(fuzz_targets DEPENDS ${IMD_FUZZ_TARGETS})

if(NOT IMD_FUZZ)
  # The seeds, made once by the command line (scripts/fuzz-corpus.sh), then each target's
  # replay: its seeds and its regression inputs.
  add_test(NAME fuzz.corpus COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/fuzz-corpus.sh $<TARGET_FILE:imd> ${CMAKE_BINARY_DIR}/fuzz-corpus)
  set_tests_properties(fuzz.corpus PROPERTIES FIXTURES_SETUP fuzz_corpus TIMEOUT 300)
  foreach(target ${IMD_FUZZ_TARGETS})
    string(REPLACE "fuzz_" "" name ${target})
    add_test(NAME fuzz.${name} COMMAND ${target} ${CMAKE_BINARY_DIR}/fuzz-corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz.${name} PROPERTIES FIXTURES_REQUIRED fuzz_corpus TIMEOUT 300)
  endforeach()
endif()
