# sim_core: the guidewire simulator. Knows nothing of DDS or learning: it links idl_config
# (protobuf schemas) and never idl (DDS).
add_library(sim_core STATIC sim_config.cc)
target_include_directories(sim_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(sim_core PUBLIC idl_config Eigen3::Eigen)
target_compile_options(sim_core PRIVATE ${GWNAV_WARNINGS})
