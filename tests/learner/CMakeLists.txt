gwnav_test(mlp_test unit SOURCES mlp_test.cc LIBS learner)
gwnav_test(rate_limiter_test unit SOURCES rate_limiter_test.cc LIBS learner)
gwnav_test(replay_her_test unit SOURCES replay_her_test.cc LIBS learner)
gwnav_test(checkpoint_test unit SOURCES checkpoint_test.cc LIBS learner THREADS)
find_package(OpenCV 4.6 REQUIRED COMPONENTS dnn)
gwnav_test(onnx_parity_test unit SOURCES onnx_parity_test.cc LIBS learner opencv_dnn)
gwnav_test(learner_allocation_test unit SOURCES learner_allocation_test.cc
           LIBS learner gwnav_allocation_counter)
gwnav_test(point_mass_learning_test unit SOURCES point_mass_learning_test.cc
           LIBS gwnav_learning_test_support TIMEOUT 400)
gwnav_test(wire_codec_test unit SOURCES wire_codec_test.cc LIBS learner)
gwnav_test(evaluation_schedule_test unit SOURCES evaluation_schedule_test.cc LIBS training_run)
gwnav_test(ddpg_test unit SOURCES ddpg_test.cc LIBS learning)
gwnav_test(normalizer_test unit SOURCES normalizer_test.cc LIBS learning)
