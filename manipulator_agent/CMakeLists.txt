# manipulator_agent: executes ManipulatorCommand on a device backend within safety limits.
#   manipulator_agent     the config rules (for gw-config)
#   manipulator_protocol  the device protocol (docs/device_protocol.md): CRC-16, frames, messages
#   manipulator_safety    the host safety layer: every command and report passes through it
add_library(manipulator_agent STATIC manipulator_agent_config.cc)
target_include_directories(manipulator_agent PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(manipulator_agent PUBLIC idl_config)
target_compile_options(manipulator_agent PRIVATE ${GWNAV_WARNINGS})

add_library(manipulator_protocol STATIC
  protocol/crc16.cc
  protocol/frame_codec.cc
  protocol/messages.cc)
target_include_directories(manipulator_protocol PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(manipulator_protocol PRIVATE ${GWNAV_WARNINGS})

add_library(manipulator_safety STATIC safety/safety_supervisor.cc)
target_include_directories(manipulator_safety PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(manipulator_safety PUBLIC idl_config spdlog::spdlog)
target_compile_options(manipulator_safety PRIVATE ${GWNAV_WARNINGS})
