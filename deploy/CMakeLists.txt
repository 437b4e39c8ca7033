# deploy: how gwnav processes are launched and operated.
#   runtime     the bottom layer every main shares (flags, config loading and --print-config, log
#               format, SIGINT/SIGTERM, atomic files, CRC-32); it knows no component
#   gw-config   the top: a tool that checks and prints every component's config
# The scripts (setup.sh, test.sh, cluster.sh) and the default configs live beside them.
add_library(runtime STATIC
  runtime/atomic_file.cc
  runtime/command_line.cc
  runtime/crc32.cc
  runtime/logging.cc
  runtime/run_main.cc
  runtime/process_config.cc
  runtime/realtime_scheduling.cc
  runtime/shutdown_signal.cc)
target_include_directories(runtime PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(runtime
  PUBLIC idl_config spdlog::spdlog Threads::Threads
  PRIVATE CLI11::CLI11 ZLIB::ZLIB)
target_compile_options(runtime PRIVATE ${GWNAV_WARNINGS})
target_compile_definitions(runtime PRIVATE
  GWNAV_SOURCE_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

# Default configs travel with the binaries: build/share/gwnav/config/<role>.pbtxt.
file(GLOB default_configs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config/*.pbtxt)
foreach(config IN LISTS default_configs)
  get_filename_component(name ${config} NAME)
  configure_file(${config} ${GWNAV_SHARE_DIR}/config/${name} COPYONLY)
endforeach()

add_executable(gw-config tools/gw_config_main.cc)
target_link_libraries(gw-config PRIVATE runtime learning actor_simulated tracker manipulator_agent manipulator_twin)
target_compile_options(gw-config PRIVATE ${GWNAV_WARNINGS})
add_subdirectory(monitor)
