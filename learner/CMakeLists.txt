# learner: networks (MLP + Adam on Eigen), input normalisation, the HER replay and sampler, the
# rate limiter, DDPG, the Learner that drives them, checkpoints and ONNX export. Knows nothing
# of physics: episodes are fixed-width float vectors (episode.h).
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs dnn)

set(GWNAV_PROTO_OUT ${CMAKE_BINARY_DIR}/proto_gen)  # as idl/config/CMakeLists.txt
set(learner_protos checkpoint onnx_model)
set(learner_proto_sources)
foreach(name IN LISTS learner_protos)
  set(proto ${CMAKE_CURRENT_SOURCE_DIR}/${name}.proto)
  set(out ${GWNAV_PROTO_OUT}/learner/${name}.pb.cc ${GWNAV_PROTO_OUT}/learner/${name}.pb.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GWNAV_PROTO_OUT}
    COMMAND protobuf::protoc --cpp_out=${GWNAV_PROTO_OUT} -I ${CMAKE_SOURCE_DIR} ${proto}
    DEPENDS ${proto} protobuf::protoc
    COMMENT "protoc learner/${name}.proto"
    VERBATIM)
  list(APPEND learner_proto_sources ${out})
endforeach()

set(learner_sources
  adam.cc
  checkpoint.cc
  ddpg.cc
  episode.cc
  episode_chunks.cc
  her_sampler.cc
  learner.cc
  learner_config.cc
  learner_node.cc
  mlp.cc
  normalizer.cc
  onnx_export.cc
  policy.cc
  policy_weights.cc
  rate_limiter.cc
  replay_buffer.cc
  learning_curve.cc
  run_directory.cc
  run_progress.cc)
add_library(learner STATIC ${learner_sources} ${learner_proto_sources})
target_include_directories(learner PUBLIC ${CMAKE_SOURCE_DIR} ${GWNAV_PROTO_OUT})
target_link_libraries(learner PUBLIC idl_config idl deploy Eigen3::Eigen ${OpenCV_LIBS})
set_source_files_properties(${learner_sources} PROPERTIES COMPILE_OPTIONS "${GWNAV_WARNINGS}")

add_executable(gw-learner tools/gw_learner_main.cc)
target_link_libraries(gw-learner PRIVATE learner)
target_compile_options(gw-learner PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-compare-runs tools/gw_compare_runs_main.cc)
target_link_libraries(gw-compare-runs PRIVATE learner)
target_compile_options(gw-compare-runs PRIVATE ${GWNAV_WARNINGS})
