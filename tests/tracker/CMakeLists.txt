gwnav_test(wire_tracker_test unit SOURCES wire_tracker_test.cc LIBS tracker_core runtime)
gwnav_test(frame_check_test unit SOURCES frame_check_test.cc LIBS tracker_core runtime)
gwnav_test(simulated_tracking_test unit SOURCES simulated_tracking_test.cc
           LIBS tracker_synthetic runtime)
gwnav_test(gw_tracker_cli_test integration SOURCES gw_tracker_cli_test.cc
           LIBS tracker_core gwnav_test_support)
add_dependencies(gw_tracker_cli_test gw-tracker)
