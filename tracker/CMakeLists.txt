# tracker: fluoroscopy frames in, tracking points out (classical OpenCV pipeline).
add_library(tracker STATIC tracker_config.cc)
target_include_directories(tracker PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tracker PUBLIC idl_config)
target_compile_options(tracker PRIVATE ${GWNAV_WARNINGS})
