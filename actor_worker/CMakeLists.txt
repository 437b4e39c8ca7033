# actor_worker: the navigation task over an environment interface (simulator now, testbench
# later), the episode runner with exploration, and the in-process trainer; the actor process
# that streams episodes to the learner over DDS builds on the same classes.
add_library(actor_worker STATIC
  actor_node.cc
  actor_worker_config.cc
  episode_runner.cc
  evaluation_report.cc
  local_trainer.cc
  navigation_task.cc
  sim_wire_environment.cc)
target_include_directories(actor_worker PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(actor_worker PUBLIC sim_core learner idl_config deploy Threads::Threads)
target_compile_options(actor_worker PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-train-local tools/gw_train_local_main.cc)
target_link_libraries(gw-train-local PRIVATE actor_worker)
target_compile_options(gw-train-local PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-eval tools/gw_eval_main.cc)
target_link_libraries(gw-eval PRIVATE actor_worker)
target_compile_options(gw-eval PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-actor tools/gw_actor_main.cc)
target_link_libraries(gw-actor PRIVATE actor_worker)
target_compile_options(gw-actor PRIVATE ${GWNAV_WARNINGS})
