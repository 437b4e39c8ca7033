# Fuzz targets: one LLVMFuzzerTestOneInput per parser of outside input, with its corpus in
# corpus/<name>/. Two builds of the same sources:
#  - the ordinary build (g++): each target with replay_main.cc, a CTest test that replays its
#    corpus (every crash a fuzzer found is kept there as a regression input);
#  - GWNAV_FUZZ=ON (clang, deploy/fuzz.sh): libFuzzer binaries, every library instrumented.
set(fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(fuzz_targets config vessel_json action_csv episode_chunk policy_weights fluoro_frame
                 device_protocol)
set(fuzz_libs_config idl_config)
set(fuzz_libs_vessel_json sim_anatomy)
set(fuzz_libs_action_csv sim_control)
set(fuzz_libs_episode_chunk learner_wire idl_config runtime)
set(fuzz_libs_policy_weights learner_wire idl)
set(fuzz_libs_fluoro_frame tracker_core idl idl_config runtime)
set(fuzz_libs_device_protocol manipulator_device manipulator_protocol)
# Seeds beside the corpus folder: the default configs are the config target's best start.
set(fuzz_seeds_config ${CMAKE_SOURCE_DIR}/deploy/config)

add_custom_target(fuzz_targets)
foreach(name ${fuzz_targets})
  set(target ${name}_fuzz)
  if(GWNAV_FUZZ)
    add_executable(${target} ${name}_fuzz.cc)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    # deploy/fuzz.sh runs every target listed here, from the seed folders in its file.
    string(REPLACE ";" "\n" seed_lines "${fuzz_corpus}/${name};${fuzz_seeds_${name}}")
    file(WRITE ${CMAKE_BINARY_DIR}/fuzz/${name}.seeds "${seed_lines}\n")
  else()
    add_executable(${target} ${name}_fuzz.cc replay_main.cc)
    add_test(NAME ${target}_corpus COMMAND ${target} ${fuzz_corpus}/${name} ${fuzz_seeds_${name}})
    set_tests_properties(${target}_corpus PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${fuzz_libs_${name}})
  target_compile_options(${target} PRIVATE ${GWNAV_WARNINGS})
  add_dependencies(fuzz_targets ${target})
endforeach()

if(NOT GWNAV_FUZZ)
  add_executable(fuzz_seeds fuzz_seeds.cc)
  target_include_directories(fuzz_seeds PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(fuzz_seeds PRIVATE learner_wire manipulator_protocol sim_anatomy idl runtime)
  target_compile_options(fuzz_seeds PRIVATE ${GWNAV_WARNINGS})
endif()
