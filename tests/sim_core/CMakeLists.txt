gwnav_test(rod_geometry_test unit SOURCES rod_geometry_test.cc LIBS sim_core)
gwnav_test(vessel_tree_test unit SOURCES vessel_tree_test.cc LIBS sim_core)
gwnav_test(rod_physics_test unit SOURCES rod_physics_test.cc LIBS sim_core TIMEOUT 300)
gwnav_test(liver_random_test unit SOURCES liver_random_test.cc LIBS sim_core TIMEOUT 600)
