# learner: replay with HER, DDPG updates, checkpoints. Knows nothing of physics.
add_library(learner STATIC learner_config.cc)
target_include_directories(learner PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(learner PUBLIC idl_config Eigen3::Eigen)
target_compile_options(learner PRIVATE ${GWNAV_WARNINGS})
