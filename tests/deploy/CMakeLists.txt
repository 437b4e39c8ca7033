gwnav_test(command_line_test unit SOURCES command_line_test.cc LIBS runtime)
gwnav_test(shutdown_signal_test unit SOURCES shutdown_signal_test.cc LIBS runtime)
gwnav_test(logging_test unit SOURCES logging_test.cc LIBS runtime)
gwnav_test(crc32_test unit SOURCES crc32_test.cc LIBS runtime)
