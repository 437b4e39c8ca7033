gwnav_test(include_layers_test unit SOURCES include_layers_test.cc)
