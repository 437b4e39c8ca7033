gwnav_test(rod_geometry_test unit SOURCES rod_geometry_test.cc LIBS sim_core)
gwnav_test(vessel_tree_test unit SOURCES vessel_tree_test.cc LIBS sim_core)
gwnav_test(rod_physics_test unit SOURCES rod_physics_test.cc LIBS sim_core TIMEOUT 300)
gwnav_test(liver_random_test unit SOURCES liver_random_test.cc LIBS sim_core TIMEOUT 600)
gwnav_test(imaging_test unit SOURCES imaging_test.cc LIBS sim_core)
gwnav_test(gw_sim_cli_test integration SOURCES gw_sim_cli_test.cc LIBS sim_core)
add_dependencies(gw_sim_cli_test gw-sim)
gwnav_test(step_allocation_test unit SOURCES step_allocation_test.cc
           LIBS sim_core gwnav_allocation_counter)
