set(monitor_libs monitor idl runtime)
gwnav_test(rate_window_test unit SOURCES rate_window_test.cc LIBS ${monitor_libs})
gwnav_test(sample_fields_test unit SOURCES sample_fields_test.cc LIBS ${monitor_libs})
gwnav_test(domain_graph_test unit SOURCES domain_graph_test.cc LIBS ${monitor_libs})
gwnav_test(process_table_test unit SOURCES process_table_test.cc LIBS ${monitor_libs})
gwnav_test(monitor_process_test integration SOURCES monitor_process_test.cc LIBS ${monitor_libs}
  TIMEOUT 240 THREADS)
add_dependencies(monitor_process_test gw-monitor)
gwnav_test(json_writer_test unit SOURCES json_writer_test.cc LIBS monitor_dashboard)
gwnav_test(run_history_test unit SOURCES run_history_test.cc LIBS monitor_dashboard)
gwnav_test(dashboard_state_test unit SOURCES dashboard_state_test.cc LIBS monitor_dashboard)
# A cluster, the dashboard and headless Chromium: about a minute on 2 cores.
pkg_check_modules(TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
gwnav_test(dashboard_browser_test integration SOURCES dashboard_browser_test.cc
  LIBS monitor_dashboard PkgConfig::TEST_HTTPLIB ${OpenCV_LIBS} TIMEOUT 420 THREADS)
add_dependencies(dashboard_browser_test gw-monitor gw-learner gw-actor)
