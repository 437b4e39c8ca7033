# Benchmarks print figures (JSON on stdout); they never pass or fail on time. They land in
# build/bin beside the product binaries.
add_executable(wire_bench wire_bench.cc)
target_link_libraries(wire_bench PRIVATE idl runtime gwnav_test_support)
target_compile_options(wire_bench PRIVATE ${GWNAV_WARNINGS})

add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE sim_core runtime)
target_compile_options(sim_bench PRIVATE ${GWNAV_WARNINGS})

add_executable(learner_bench learner_bench.cc)
target_link_libraries(learner_bench PRIVATE learner runtime)
target_compile_options(learner_bench PRIVATE ${GWNAV_WARNINGS})

add_executable(ingest_bench ingest_bench.cc)
target_link_libraries(ingest_bench PRIVATE learner runtime gwnav_test_support)
target_compile_options(ingest_bench PRIVATE ${GWNAV_WARNINGS})

add_executable(tracker_bench tracker_bench.cc)
target_link_libraries(tracker_bench PRIVATE tracker_synthetic tracker_registration sim_core runtime)
target_compile_options(tracker_bench PRIVATE ${GWNAV_WARNINGS})

add_executable(tracker_latency_bench tracker_latency_bench.cc)
target_link_libraries(tracker_latency_bench PRIVATE tracker_synthetic idl runtime gwnav_test_support)
target_compile_options(tracker_latency_bench PRIVATE ${GWNAV_WARNINGS})
add_dependencies(tracker_latency_bench gw-tracker)

add_executable(manipulator_bench manipulator_bench.cc)
target_link_libraries(manipulator_bench PRIVATE manipulator_device idl runtime gwnav_test_support)
target_compile_options(manipulator_bench PRIVATE ${GWNAV_WARNINGS})
add_dependencies(manipulator_bench gw-manipulator)
