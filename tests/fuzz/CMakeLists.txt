# Fuzz targets (libFuzzer's LLVMFuzzerTestOneInput), one per input from outside: the link's
# frame decoder, the link's Envelope decode, the firmware's handling of whatever a peer sends,
# a fixture model upload, a scenario file, the authenticated link. With
# -DAPPRENTICE_LIBFUZZER=ON (a clang build, scripts/fuzz.sh) they are coverage-guided fuzzers
# under ASan and UBSan (without its vptr check: the firmware has no RTTI) and ctest runs each for 10 s; otherwise they are linked with the replay
# driver and ctest runs each seed corpus and 20,000 inputs mutated from it.
option(APPRENTICE_LIBFUZZER "build the fuzz targets as libFuzzer fuzzers (clang)" OFF)
set(FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

function(apprentice_fuzz_target name)
  set(libs ${ARGN})
  if(APPRENTICE_LIBFUZZER)
    add_executable(fuzz_${name} fuzz_${name}.cc)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr)
    # New inputs go to a scratch folder, never into the repository's corpus.
    add_test(NAME fuzz_${name}
             COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
                     $<TARGET_FILE:fuzz_${name}> -max_total_time=10 -seed=1 -print_final_stats=1
                     ${CMAKE_CURRENT_BINARY_DIR}/new_${name} ${FUZZ_CORPUS}/${name})
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/new_${name})
  else()
    # Fewer mutations where a seed is large (a taught table object is 360 kB).
    set(mutations 20000)
    if(DEFINED FUZZ_MUTATIONS_${name})
      set(mutations ${FUZZ_MUTATIONS_${name}})
    endif()
    add_executable(fuzz_${name} fuzz_${name}.cc replay_main.cc)
    add_test(NAME fuzz_${name}_replay COMMAND fuzz_${name} ${FUZZ_CORPUS}/${name} --mutations ${mutations} --seed 1)
  endif()
  target_include_directories(fuzz_${name} PRIVATE ${APPRENTICE_ROOT})
  target_link_libraries(fuzz_${name} PRIVATE ${libs})
  apprentice_warnings(fuzz_${name})
endfunction()

apprentice_fuzz_target(frame_decoder apprentice_wire)
apprentice_fuzz_target(link_envelope apprentice_proto_nanopb)
apprentice_fuzz_target(fixture_model apprentice_firmware apprentice_schema)
apprentice_fuzz_target(model_upload apprentice_firmware apprentice_wire apprentice_schema apprentice_hal)
apprentice_fuzz_target(scenario_json apprentice_fixture apprentice_common)
apprentice_fuzz_target(firmware_link apprentice_firmware apprentice_wire apprentice_schema apprentice_hal)
apprentice_fuzz_target(link_auth apprentice_firmware apprentice_wire apprentice_schema apprentice_hal)
# The host's file loaders (tests/fuzz/file_target.h): bad bytes get apprentice::Error only.
apprentice_fuzz_target(task_observations apprentice_task apprentice_common)
apprentice_fuzz_target(task_scene apprentice_task apprentice_common)
apprentice_fuzz_target(glove_recording apprentice_grasp apprentice_common)
apprentice_fuzz_target(grasp_contacts apprentice_grasp apprentice_common)
apprentice_fuzz_target(fixture_model_file apprentice_fixture apprentice_common)
apprentice_fuzz_target(fixture_run apprentice_fixture_robot apprentice_common)
apprentice_fuzz_target(teaching_script apprentice_teaching apprentice_common)
apprentice_fuzz_target(camera_calibration apprentice_vision apprentice_common)
apprentice_fuzz_target(vision_object apprentice_vision apprentice_common)
apprentice_fuzz_target(image apprentice_vision apprentice_common)
apprentice_fuzz_target(task_document apprentice_task apprentice_common)
apprentice_fuzz_target(grasp_mapping apprentice_grasp apprentice_common)
apprentice_fuzz_target(grasp_recognizer apprentice_grasp apprentice_common)
# A passing network is run on five inputs per mutation: fewer mutations.
set(FUZZ_MUTATIONS_grasp_map_network 3000)
apprentice_fuzz_target(grasp_map_network apprentice_grasp apprentice_common)
set(FUZZ_MUTATIONS_table_object 2000)
apprentice_fuzz_target(table_object apprentice_vision apprentice_common)
# The simulator's inputs from files: a scene, a simulated operator's options.
apprentice_fuzz_target(sim_scene apprentice_sim_board apprentice_common)
apprentice_fuzz_target(operator_options apprentice_sim_operator apprentice_common)
# The sim endpoint's requests, served by a board (Simbody and the firmware: slow per input).
set(FUZZ_MUTATIONS_sim_requests 1000)
apprentice_fuzz_target(sim_requests apprentice_sim_board apprentice_common)
