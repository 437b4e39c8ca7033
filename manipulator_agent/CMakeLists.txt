# manipulator_agent: executes ManipulatorCommand on a device backend within safety limits.
add_library(manipulator_agent STATIC manipulator_agent_config.cc)
target_include_directories(manipulator_agent PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(manipulator_agent PUBLIC idl_config)
target_compile_options(manipulator_agent PRIVATE ${GWNAV_WARNINGS})
