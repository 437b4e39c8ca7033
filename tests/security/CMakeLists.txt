# DDS Security: the secure profile and deploy/pki.sh against the attacks they exist for.
gwnav_test(secure_domain_test integration SOURCES secure_domain_test.cc LIBS idl runtime TIMEOUT 180)
add_dependencies(secure_domain_test gw-manipulator)
# Alone: beside the suite's other process tests (once, testbench_process_test and
# manipulator_process_test) the manipulator agent saw no status from the twin for 0.109 s, its
# 0.1 s link watchdog latched a fault, as it must, and the run failed.
gwnav_test(secure_processes_test integration SOURCES secure_processes_test.cc
           LIBS actor_testbench learning idl idl_config runtime TIMEOUT 300 RUN_SERIAL)
add_dependencies(secure_processes_test gw-learner gw-actor gw-testbench gw-twin gw-tracker
                 gw-manipulator)
