gwnav_test(navigation_task_test unit SOURCES navigation_task_test.cc LIBS actor_worker)
gwnav_test(her_relabel_task_test unit SOURCES her_relabel_task_test.cc LIBS actor_worker)
