# idl_config: process configuration schemas (proto3) and their validating loader.
# protoc runs with the repository root as import path, so imports read "idl/config/x.proto"
# and generated headers are included as "idl/config/x.pb.h".
set(GWNAV_PROTO_OUT ${CMAKE_BINARY_DIR}/proto_gen)
set(config_protos bounds dds task sim learner actor_worker tracker manipulator_agent twin)
set(config_proto_sources)
foreach(name IN LISTS config_protos)
  set(proto ${CMAKE_CURRENT_SOURCE_DIR}/${name}.proto)
  set(out ${GWNAV_PROTO_OUT}/idl/config/${name}.pb.cc ${GWNAV_PROTO_OUT}/idl/config/${name}.pb.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GWNAV_PROTO_OUT}
    COMMAND protobuf::protoc --cpp_out=${GWNAV_PROTO_OUT} -I ${CMAKE_SOURCE_DIR}
            -I ${Protobuf_INCLUDE_DIRS} ${proto}
    DEPENDS ${proto} protobuf::protoc
    COMMENT "protoc ${name}.proto"
    VERBATIM)
  list(APPEND config_proto_sources ${out})
endforeach()

add_library(idl_config STATIC ${config_proto_sources} config_loader.cc task_fingerprint.cc)
target_include_directories(idl_config PUBLIC ${CMAKE_SOURCE_DIR} ${GWNAV_PROTO_OUT})
target_link_libraries(idl_config PUBLIC protobuf::libprotobuf)
set_source_files_properties(config_loader.cc task_fingerprint.cc PROPERTIES COMPILE_OPTIONS "${GWNAV_WARNINGS}")
