# idl: the wire contract (DDS types, QoS profiles, the typed Fast DDS layer) and the process
# configuration schemas. Two targets, because sim_core reads configs but must not link DDS:
#   idl         generated DDS types + gw::dds participant/writer/reader
#   idl_config  protobuf config schemas + the validating text-format loader

# ---- idl: DDS ----------------------------------------------------------------------------------
set(GWNAV_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
gwnav_fastddsgen(idl_generated ${GWNAV_IDL_GEN_DIR} wire/gw_rl.idl wire/gw_tb.idl)

add_library(idl STATIC ${idl_generated} dds/topics.cc dds/participant.cc dds/policy_weights_crc.cc
            dds/testbench_names.cc dds/participant_security.cc dds/participant_addresses.cc)
target_include_directories(idl PUBLIC ${CMAKE_SOURCE_DIR} ${GWNAV_IDL_GEN_DIR})
target_link_libraries(idl PUBLIC fastrtps fastcdr PRIVATE runtime spdlog::spdlog)
target_compile_definitions(idl PRIVATE
  GWNAV_SOURCE_QOS_PROFILES="${CMAKE_CURRENT_SOURCE_DIR}/wire/qos_profiles.xml")
# Generated code is not ours to warn about; our own files get the project warnings.
set_source_files_properties(dds/topics.cc dds/participant.cc dds/policy_weights_crc.cc
                            dds/testbench_names.cc dds/participant_security.cc
                            dds/participant_addresses.cc PROPERTIES
  COMPILE_OPTIONS "${GWNAV_WARNINGS}")

# The profiles file travels with the binaries: build/share/gwnav/qos_profiles.xml.
configure_file(wire/qos_profiles.xml ${GWNAV_SHARE_DIR}/qos_profiles.xml COPYONLY)

# ---- idl_config: protobuf ------------------------------------------------------------------------
add_subdirectory(config)
