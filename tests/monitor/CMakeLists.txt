set(monitor_libs monitor idl runtime)
gwnav_test(rate_window_test unit SOURCES rate_window_test.cc LIBS ${monitor_libs})
gwnav_test(sample_fields_test unit SOURCES sample_fields_test.cc LIBS ${monitor_libs})
gwnav_test(domain_graph_test unit SOURCES domain_graph_test.cc LIBS ${monitor_libs})
gwnav_test(process_table_test unit SOURCES process_table_test.cc LIBS ${monitor_libs})
gwnav_test(monitor_process_test integration SOURCES monitor_process_test.cc LIBS ${monitor_libs}
  TIMEOUT 240 THREADS)
add_dependencies(monitor_process_test gw-monitor)
