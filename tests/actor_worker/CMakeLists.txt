gwnav_test(navigation_task_test unit SOURCES navigation_task_test.cc LIBS actor_worker)
gwnav_test(her_relabel_task_test unit SOURCES her_relabel_task_test.cc LIBS actor_worker)
gwnav_test(gw_train_local_cli_test integration SOURCES gw_train_local_cli_test.cc
           LIBS learner TIMEOUT 600)
add_dependencies(gw_train_local_cli_test gw-train-local gw-eval)
gwnav_test(bench_wire_environment_test unit SOURCES bench_wire_environment_test.cc
           LIBS actor_testbench actor_worker)
