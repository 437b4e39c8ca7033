# manipulator_agent: executes ManipulatorCommand on a device backend within safety limits.
#   manipulator_agent     the config rules (for gw-config)
#   manipulator_protocol  the device protocol (docs/device_protocol.md): CRC-16, frames, messages
#   manipulator_safety    the host safety layer: every command and report passes through it
#   manipulator_device    the device side: motion models, the firmware logic, the pty it serves on
#   manipulator_backend   the host's device link: serial port, in-process device, protocol client
#   manipulator_node      the gw-manipulator process on the DDS domain
#   manipulator_twin      the digital twin's motion model: the carriage driving sim_core's wire,
#                         and its sim-to-real gaps
#   gw-manipulator, gw-device-emu, gw-teleop, gw-twin   the executables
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

add_library(manipulator_device STATIC
  device/device_firmware.cc
  device/motion_model.cc
  device/pty_port.cc)
target_include_directories(manipulator_device PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(manipulator_device PUBLIC manipulator_protocol util)
target_compile_options(manipulator_device PRIVATE ${GWNAV_WARNINGS})

add_library(manipulator_backend STATIC
  backend/device_client.cc
  backend/serial_port.cc
  backend/simulated_link.cc)
target_include_directories(manipulator_backend PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(manipulator_backend PUBLIC manipulator_device manipulator_safety
                      manipulator_protocol spdlog::spdlog)
target_compile_options(manipulator_backend PRIVATE ${GWNAV_WARNINGS})

add_library(manipulator_node STATIC node/manipulator_node.cc node/teleop_keys.cc)
target_include_directories(manipulator_node PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(manipulator_node PUBLIC manipulator_backend idl runtime)
target_compile_options(manipulator_node PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-manipulator tools/gw_manipulator_main.cc)
target_link_libraries(gw-manipulator PRIVATE manipulator_node manipulator_agent runtime)
target_compile_options(gw-manipulator PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-device-emu tools/gw_device_emu_main.cc)
target_link_libraries(gw-device-emu PRIVATE manipulator_device runtime)
target_compile_options(gw-device-emu PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-teleop tools/gw_teleop_main.cc)
target_link_libraries(gw-teleop PRIVATE manipulator_node runtime)
target_compile_options(gw-teleop PRIVATE ${GWNAV_WARNINGS})

add_library(manipulator_twin STATIC twin/twin_gaps.cc twin/twin_motion_model.cc)
target_include_directories(manipulator_twin PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(manipulator_twin PUBLIC manipulator_device sim_physics)
target_compile_options(manipulator_twin PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-twin tools/gw_twin_main.cc)
target_link_libraries(gw-twin PRIVATE manipulator_twin sim_imaging idl runtime)
target_compile_options(gw-twin PRIVATE ${GWNAV_WARNINGS})
