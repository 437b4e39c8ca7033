# deploy: how gwnav processes are launched and operated. The `deploy` library holds the
# conventions every main follows (flags, config loading, log format, signals); the scripts
# (setup.sh, test.sh) and the default configs live beside it.
add_library(deploy STATIC
  runtime/atomic_file.cc
  runtime/command_line.cc
  runtime/logging.cc
  runtime/process_config.cc
  runtime/shutdown_signal.cc)
target_include_directories(deploy PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(deploy PUBLIC idl_config spdlog::spdlog Threads::Threads)
target_compile_options(deploy PRIVATE ${GWNAV_WARNINGS})
target_compile_definitions(deploy PRIVATE
  GWNAV_SOURCE_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

# Default configs travel with the binaries: build/share/gwnav/config/<role>.pbtxt.
file(GLOB default_configs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config/*.pbtxt)
foreach(config IN LISTS default_configs)
  get_filename_component(name ${config} NAME)
  configure_file(${config} ${GWNAV_SHARE_DIR}/config/${name} COPYONLY)
endforeach()

add_executable(gw-config tools/gw_config_main.cc)
target_link_libraries(gw-config PRIVATE deploy learner actor_worker tracker manipulator_agent)
target_compile_options(gw-config PRIVATE ${GWNAV_WARNINGS})
