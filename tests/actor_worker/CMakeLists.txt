gwnav_test(navigation_task_test unit SOURCES navigation_task_test.cc LIBS actor_worker)
gwnav_test(her_relabel_task_test unit SOURCES her_relabel_task_test.cc LIBS actor_worker)
gwnav_test(gw_train_local_cli_test integration SOURCES gw_train_local_cli_test.cc
           LIBS learner TIMEOUT 600 THREADS)
add_dependencies(gw_train_local_cli_test gw-train-local gw-eval)
gwnav_test(bench_wire_environment_test unit SOURCES bench_wire_environment_test.cc
           LIBS actor_testbench actor_worker)
find_package(OpenCV 4.6 REQUIRED COMPONENTS videoio)
gwnav_test(testbench_process_test integration SOURCES testbench_process_test.cc
           LIBS actor_testbench idl opencv_videoio TIMEOUT 300)
add_dependencies(testbench_process_test gw-testbench gw-twin gw-tracker gw-manipulator)
gwnav_test(bench_episode_video_test unit SOURCES bench_episode_video_test.cc
           LIBS actor_testbench opencv_videoio THREADS)
gwnav_test(testbench_parts_test unit SOURCES testbench_parts_test.cc LIBS actor_testbench)
gwnav_test(tracking_delay_test unit SOURCES tracking_delay_test.cc LIBS actor_task)
gwnav_test(episode_runner_test unit SOURCES episode_runner_test.cc
           LIBS actor_task gwnav_learning_test_support)
gwnav_test(evaluation_report_test unit SOURCES evaluation_report_test.cc LIBS actor_worker learner)
gwnav_test(actor_seeds_test unit SOURCES actor_seeds_test.cc LIBS actor_node)
