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

# monitor_dashboard: gw-monitor serve, the live web dashboard (cpp-httplib, Chart.js from
# Debian's libjs-chart.js); its page lives in dashboard/web and travels with the binaries
# (build/share/gwnav/dashboard).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(monitor_dashboard STATIC
  dashboard/dashboard_server.cc
  dashboard/dashboard_state.cc
  dashboard/json_writer.cc
  dashboard/run_history.cc
  dashboard/serve_verb.cc)
target_include_directories(monitor_dashboard PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(monitor_dashboard PUBLIC monitor tracker_core idl_config runtime
  PRIVATE PkgConfig::HTTPLIB ${OpenCV_LIBS})
target_compile_options(monitor_dashboard PRIVATE ${GWNAV_WARNINGS})
target_compile_definitions(monitor_dashboard PRIVATE
  GWNAV_SOURCE_DASHBOARD_DIR="${CMAKE_CURRENT_SOURCE_DIR}/dashboard/web")
foreach(file index.html dashboard.js dashboard.css)
  configure_file(dashboard/web/${file} ${GWNAV_SHARE_DIR}/dashboard/${file} COPYONLY)
endforeach()
target_link_libraries(gw-monitor PRIVATE monitor_dashboard)
