# actor_worker: everything that acts, in layers (docs/architecture.md, docs/layers.md):
#   actor_task       the navigation task over the WireEnvironment interface (simulator or
#                    testbench), the episode runner with exploration, the evaluation report;
#                    knows anatomy, imaging and learning, not the physics
#   actor_simulated  the simulator behind that interface, and the actor config's rules
#   actor_testbench  a bench (tracker + manipulator, or the digital twin) behind that interface,
#                    the testbench's episodes, policies from files (OpenCV dnn for ONNX), report
#                    and videos
#   actor_bench_node the testbench over DDS: TrackingPoints / ManipulatorState in, commands out,
#                    the learner's live policy
#   actor_node       the actor process: episodes out and weights in over DDS
#   actor_local      the one-process trainer: environments on threads, the learner in-process
add_library(actor_task STATIC
  task/episode_runner.cc
  task/evaluation_report.cc
  task/navigation_task.cc
  task/tracking_delay.cc)
target_include_directories(actor_task PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(actor_task PUBLIC learning sim_anatomy sim_control sim_imaging idl_config)
target_compile_options(actor_task PRIVATE ${GWNAV_WARNINGS})

add_library(actor_simulated STATIC
  simulated/actor_worker_config.cc
  simulated/sim_wire_environment.cc)
target_link_libraries(actor_simulated PUBLIC actor_task sim_physics)
target_compile_options(actor_simulated PRIVATE ${GWNAV_WARNINGS})

find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc videoio dnn)
add_library(actor_testbench STATIC
  testbench/bench_episode_video.cc
  testbench/bench_report.cc
  testbench/bench_session.cc
  testbench/bench_targets.cc
  testbench/bench_wire_environment.cc
  testbench/onnx_action_source.cc
  testbench/twin_record.cc)
target_include_directories(actor_testbench PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(actor_testbench PUBLIC actor_task opencv_core
                      PRIVATE opencv_imgproc opencv_videoio opencv_dnn)
target_compile_options(actor_testbench PRIVATE ${GWNAV_WARNINGS})

add_library(actor_bench_node STATIC
  bench_node/dds_bench_io.cc
  bench_node/live_policy.cc)
target_link_libraries(actor_bench_node PUBLIC actor_testbench learner_wire idl runtime)
target_compile_options(actor_bench_node PRIVATE ${GWNAV_WARNINGS})

add_library(actor_node STATIC node/actor_node.cc)
target_link_libraries(actor_node PUBLIC actor_task learner_wire idl runtime Threads::Threads)
target_compile_options(actor_node PRIVATE ${GWNAV_WARNINGS})

add_library(actor_local STATIC local/local_trainer.cc)
target_link_libraries(actor_local PUBLIC actor_task training_run Threads::Threads)
target_compile_options(actor_local PRIVATE ${GWNAV_WARNINGS})

# The component as a whole, for the tools and tests that use all of it.
add_library(actor_worker INTERFACE)
target_link_libraries(actor_worker INTERFACE actor_task actor_simulated actor_node actor_local)

add_executable(gw-train-local tools/gw_train_local_main.cc)
target_link_libraries(gw-train-local PRIVATE actor_local actor_simulated runtime)
target_compile_options(gw-train-local PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-eval tools/gw_eval_main.cc)
target_link_libraries(gw-eval PRIVATE actor_simulated sim_probes runtime)
target_compile_options(gw-eval PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-actor tools/gw_actor_main.cc)
target_link_libraries(gw-actor PRIVATE actor_node actor_simulated runtime)
target_compile_options(gw-actor PRIVATE ${GWNAV_WARNINGS})

# The testbench actor: no simulator in it (docs/layers.md, layer actor_bench_tools).
add_executable(gw-testbench tools/gw_testbench_main.cc)
target_link_libraries(gw-testbench PRIVATE actor_bench_node runtime)
target_compile_options(gw-testbench PRIVATE ${GWNAV_WARNINGS})
