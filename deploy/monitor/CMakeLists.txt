# deploy/monitor: gw-monitor, which reads a domain's topics (list, echo, hz, bw, status).
#   monitor        the topic catalogue, sample fields, rate windows, the topic and process tables
#   monitor_tools  gw-monitor's main
add_library(monitor STATIC
  domain_graph.cc
  monitor_verbs.cc
  process_table.cc
  rate_window.cc
  sample_fields.cc
  topic_catalog.cc)
target_include_directories(monitor PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(monitor PUBLIC idl runtime)
target_compile_options(monitor PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-monitor tools/gw_monitor_main.cc)
target_link_libraries(gw-monitor PRIVATE monitor runtime)
target_compile_options(gw-monitor PRIVATE ${GWNAV_WARNINGS})
