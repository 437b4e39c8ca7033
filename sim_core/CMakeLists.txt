# sim_core: the guidewire simulator, in layers (docs/architecture.md, docs/layers.md):
#   sim_anatomy  vessel trees: the tree, its JSON file, the built-in models (porcine livers, an aortic route)
#   sim_control  the action commanded at the wire's base, its limits, the drive's ramp, action CSV files
#   sim_imaging  the C-arm projection, synthetic fluoroscopy, scene pictures, tracking points
#   sim_physics  the rod: wire model, energies, Newton step, linear solvers, the Simulator
#   sim_probes   scripted manoeuvres over the simulator (turn-then-push, steer-to-branch)
# Knows nothing of DDS or learning: it links idl_config (protobuf schemas), never idl (DDS).
# A testbench links anatomy + control + imaging and never the physics.
find_package(LAPACK REQUIRED)
find_package(SuiteSparse REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_library(sim_anatomy STATIC
  anatomy/aortic_route.cc
  anatomy/built_in_vessels.cc
  anatomy/json.cc
  anatomy/porcine_liver.cc
  anatomy/vessel_file.cc
  anatomy/vessel_perturbation.cc
  anatomy/vessel_tree.cc)
target_include_directories(sim_anatomy PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(sim_anatomy PUBLIC Eigen3::Eigen)
target_compile_options(sim_anatomy PRIVATE ${GWNAV_WARNINGS})

add_library(sim_control STATIC control/action_csv.cc control/drive_ramp.cc)
target_include_directories(sim_control PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(sim_control PRIVATE ${GWNAV_WARNINGS})

add_library(sim_imaging STATIC
  imaging/carm.cc
  imaging/field_of_view.cc
  imaging/fluoroscopy.cc
  imaging/scene_picture.cc
  imaging/tracking.cc)
target_include_directories(sim_imaging PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(sim_imaging PUBLIC sim_anatomy idl_config Eigen3::Eigen ${OpenCV_LIBS})
target_compile_options(sim_imaging PRIVATE ${GWNAV_WARNINGS})

add_library(sim_physics STATIC
  physics/band_system.cc
  physics/linear_solver.cc
  physics/contact.cc
  physics/newton_step.cc
  physics/rod_energy.cc
  physics/sim_config.cc
  physics/simulator.cc
  physics/wire_model.cc)
target_include_directories(sim_physics PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(sim_physics
  PUBLIC sim_anatomy sim_control sim_imaging idl_config Eigen3::Eigen
  PRIVATE ${LAPACK_LIBRARIES} SuiteSparse::CHOLMOD)
target_compile_options(sim_physics PRIVATE ${GWNAV_WARNINGS})

add_library(sim_probes STATIC
  probes/steer_to_branch.cc
  probes/turn_then_push.cc)
target_include_directories(sim_probes PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(sim_probes PUBLIC sim_physics)
target_compile_options(sim_probes PRIVATE ${GWNAV_WARNINGS})

# The component as a whole, for the tools and tests that use all of it.
add_library(sim_core INTERFACE)
target_link_libraries(sim_core INTERFACE sim_anatomy sim_control sim_imaging sim_physics sim_probes)

add_executable(gw-sim tools/gw_sim_main.cc)
target_link_libraries(gw-sim PRIVATE sim_core runtime)
target_compile_options(gw-sim PRIVATE ${GWNAV_WARNINGS})
