# sim_core: the guidewire simulator. Knows nothing of DDS or learning: it links idl_config
# (protobuf schemas) and never idl (DDS). The pipeline is in the file names:
# vessel_tree -> wire_model -> rod_geometry / newton_step (energy, contact, Newton) ->
# simulator (insertion, control steps, outputs) -> carm / fluoroscopy (imaging).
find_package(LAPACK REQUIRED)
find_package(SuiteSparse REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(sim_core STATIC
  band_system.cc
  carm.cc
  fluoroscopy.cc
  json.cc
  linear_solver.cc
  newton_step.cc
  porcine_liver.cc
  scene_picture.cc
  sim_config.cc
  simulator.cc
  steer_to_branch.cc
  tracking.cc
  turn_then_push.cc
  vessel_file.cc
  vessel_tree.cc
  wire_model.cc)
target_include_directories(sim_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(sim_core PUBLIC idl_config Eigen3::Eigen ${OpenCV_LIBS} PRIVATE ${LAPACK_LIBRARIES} SuiteSparse::CHOLMOD)
target_compile_options(sim_core PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-sim tools/gw_sim_main.cc)
target_link_libraries(gw-sim PRIVATE sim_core deploy)
target_compile_options(gw-sim PRIVATE ${GWNAV_WARNINGS})
