gwnav_test(frame_codec_test unit SOURCES frame_codec_test.cc LIBS manipulator_protocol)
gwnav_test(safety_supervisor_test unit SOURCES safety_supervisor_test.cc
           LIBS manipulator_safety manipulator_agent runtime)
gwnav_test(manipulator_process_test integration SOURCES manipulator_process_test.cc LIBS idl
           THREADS)
add_dependencies(manipulator_process_test gw-manipulator gw-device-emu gw-wire-peer)
gwnav_test(device_firmware_test unit SOURCES device_firmware_test.cc LIBS manipulator_backend)
gwnav_test(teleop_keys_test unit SOURCES teleop_keys_test.cc LIBS manipulator_node)
add_dependencies(teleop_keys_test gw-teleop)
gwnav_test(twin_motion_model_test unit SOURCES twin_motion_model_test.cc LIBS manipulator_twin
           THREADS)
gwnav_test(twin_loop_test integration SOURCES twin_loop_test.cc LIBS idl THREADS)
add_dependencies(twin_loop_test gw-twin gw-manipulator gw-tracker)
gwnav_test(twin_gaps_test unit SOURCES twin_gaps_test.cc LIBS manipulator_twin runtime)
