gwnav_test(wire_tracker_test unit SOURCES wire_tracker_test.cc LIBS tracker_core runtime)
gwnav_test(frame_check_test unit SOURCES frame_check_test.cc LIBS tracker_core runtime)
gwnav_test(simulated_tracking_test unit SOURCES simulated_tracking_test.cc
           LIBS tracker_synthetic tracker_registration runtime)
gwnav_test(gw_tracker_cli_test integration SOURCES gw_tracker_cli_test.cc
           LIBS tracker_core gwnav_test_support)
add_dependencies(gw_tracker_cli_test gw-tracker)
gwnav_test(vessel_registration_test unit SOURCES vessel_registration_test.cc
           LIBS tracker_registration runtime)
gwnav_test(tracker_process_test integration SOURCES tracker_process_test.cc
           LIBS tracker_synthetic idl)
add_dependencies(tracker_process_test gw-tracker)
