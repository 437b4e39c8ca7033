# learner: everything that learns, in layers (docs/architecture.md, docs/layers.md):
#   learning       the maths: MLP + Adam on Eigen, input normalisers, episodes, the HER replay and
#                  sampler, the rate limiter, DDPG, the Learner that drives them, checkpoints,
#                  ONNX export. No DDS, no OpenCV, no physics: episodes are float matrices.
#   learner_wire   episodes and policy weights to and from their DDS types (gw_rl.idl)
#   training_run   what a training run is, whatever feeds it: the Learner, its run directory
#                  (metrics, evaluations, plots), the evaluation schedule, checkpoints, export
#   learner_node   the learner process: the Learner fed from DDS
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs)

set(GWNAV_PROTO_OUT ${CMAKE_BINARY_DIR}/proto_gen)  # as idl/config/CMakeLists.txt
set(learning_protos checkpoint onnx_model)
set(learning_proto_sources)
foreach(name IN LISTS learning_protos)
  set(proto ${CMAKE_CURRENT_SOURCE_DIR}/learning/${name}.proto)
  set(out ${GWNAV_PROTO_OUT}/learner/learning/${name}.pb.cc
          ${GWNAV_PROTO_OUT}/learner/learning/${name}.pb.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GWNAV_PROTO_OUT}
    COMMAND protobuf::protoc --cpp_out=${GWNAV_PROTO_OUT} -I ${CMAKE_SOURCE_DIR} ${proto}
    DEPENDS ${proto} protobuf::protoc
    COMMENT "protoc learner/learning/${name}.proto"
    VERBATIM)
  list(APPEND learning_proto_sources ${out})
endforeach()

set(learning_sources
  learning/adam.cc
  learning/checkpoint.cc
  learning/ddpg.cc
  learning/episode.cc
  learning/her_sampler.cc
  learning/learner.cc
  learning/learner_config.cc
  learning/mlp.cc
  learning/normalizer.cc
  learning/onnx_export.cc
  learning/policy.cc
  learning/rate_limiter.cc
  learning/replay_buffer.cc
  learning/run_progress.cc)
add_library(learning STATIC ${learning_sources} ${learning_proto_sources})
target_include_directories(learning PUBLIC ${CMAKE_SOURCE_DIR} ${GWNAV_PROTO_OUT})
target_link_libraries(learning PUBLIC idl_config runtime Eigen3::Eigen protobuf::libprotobuf)
set_source_files_properties(${learning_sources} PROPERTIES COMPILE_OPTIONS "${GWNAV_WARNINGS}")

add_library(learner_wire STATIC wire/episode_chunks.cc wire/policy_weights.cc)
target_link_libraries(learner_wire PUBLIC learning idl)
target_compile_options(learner_wire PRIVATE ${GWNAV_WARNINGS})

add_library(training_run STATIC
  run/evaluation_schedule.cc
  run/learning_curve.cc
  run/run_directory.cc
  run/run_milestones.cc
  run/training_run.cc)
target_link_libraries(training_run PUBLIC learning opencv_core PRIVATE opencv_imgproc opencv_imgcodecs)
target_compile_options(training_run PRIVATE ${GWNAV_WARNINGS})

add_library(learner_node STATIC node/ingest_gate_rule.cc node/learner_node.cc)
target_link_libraries(learner_node PUBLIC training_run learner_wire idl runtime)
target_compile_options(learner_node PRIVATE ${GWNAV_WARNINGS})

# The component as a whole, for the tools and tests that use all of it.
add_library(learner INTERFACE)
target_link_libraries(learner INTERFACE learning learner_wire training_run learner_node)

add_executable(gw-learner tools/gw_learner_main.cc)
target_link_libraries(gw-learner PRIVATE learner_node runtime)
target_compile_options(gw-learner PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-compare-runs tools/gw_compare_runs_main.cc)
target_link_libraries(gw-compare-runs PRIVATE training_run runtime)
target_compile_options(gw-compare-runs PRIVATE ${GWNAV_WARNINGS})
