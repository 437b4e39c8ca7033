# tracker: fluoroscopy frames in, the wire's tracking points out.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui ximgproc)
#   tracker_core          the pipeline (OpenCV): frame checks, ridge filter, skeleton, tip filter,
#                         pixels to the image plane; and the config rules
#   tracker_registration  back-projection onto a vessel model (uses sim_core's anatomy and C-arm)
#   tracker_synthetic     simulated sequences with ground truth, and the accuracy measures
#   tracker_io            frame sources (video, image folder, camera), tracking.csv, overlays
#   tracker_node          the gw-tracker process on the DDS domain
#   gw-tracker            the executable: run (process), track (offline), overlay
add_library(tracker_core STATIC
  core/frame_check.cc
  core/image_plane.cc
  core/ridge_filter.cc
  core/skeleton_graph.cc
  core/tip_filter.cc
  core/tracker_config.cc
  core/wire_tracker.cc)
target_include_directories(tracker_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tracker_core PUBLIC idl_config Eigen3::Eigen ${OpenCV_LIBS})
target_compile_options(tracker_core PRIVATE ${GWNAV_WARNINGS})

# The config rules, for gw-config.
add_library(tracker INTERFACE)
target_link_libraries(tracker INTERFACE tracker_core)

add_library(tracker_synthetic STATIC
  synthetic/simulated_sequence.cc
  synthetic/tracking_accuracy.cc)
target_include_directories(tracker_synthetic PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tracker_synthetic PUBLIC tracker_core sim_physics sim_imaging)
target_compile_options(tracker_synthetic PRIVATE ${GWNAV_WARNINGS})

add_library(tracker_registration STATIC registration/vessel_registration.cc)
target_include_directories(tracker_registration PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tracker_registration PUBLIC sim_anatomy sim_imaging idl_config Eigen3::Eigen
                      ${OpenCV_LIBS})
target_compile_options(tracker_registration PRIVATE ${GWNAV_WARNINGS})

add_library(tracker_io STATIC
  io/frame_source.cc
  io/overlay.cc
  io/tracking_csv.cc)
target_include_directories(tracker_io PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tracker_io PUBLIC tracker_core ${OpenCV_LIBS})
target_compile_options(tracker_io PRIVATE ${GWNAV_WARNINGS})

add_library(tracker_node STATIC
  node/frame_tracker.cc
  node/topic_frame_source.cc
  node/tracker_node.cc)
target_include_directories(tracker_node PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tracker_node PUBLIC tracker_io tracker_registration idl runtime)
target_compile_options(tracker_node PRIVATE ${GWNAV_WARNINGS})

add_executable(gw-tracker tools/gw_tracker_main.cc)
target_link_libraries(gw-tracker PRIVATE tracker_node runtime)
target_compile_options(gw-tracker PRIVATE ${GWNAV_WARNINGS})
