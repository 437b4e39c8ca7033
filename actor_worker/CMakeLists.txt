# actor_worker: the navigation task over an environment interface, policy inference, and the
# actor process that streams episodes to the learner.
add_library(actor_worker STATIC actor_worker_config.cc)
target_include_directories(actor_worker PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(actor_worker PUBLIC sim_core idl_config)
target_compile_options(actor_worker PRIVATE ${GWNAV_WARNINGS})
