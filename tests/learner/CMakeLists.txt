gwnav_test(point_mass_learning_test unit SOURCES point_mass_learning_test.cc
           LIBS gwnav_learning_test_support TIMEOUT 400)
