gwnav_test(policy_weights_crc_test unit SOURCES policy_weights_crc_test.cc LIBS idl)
gwnav_test(config_loader_test unit SOURCES config_loader_test.cc
  LIBS idl_config runtime learner actor_worker tracker manipulator_agent)
gwnav_test(transport_profile_test unit SOURCES transport_profile_test.cc LIBS idl)
gwnav_test(participant_addresses_test unit SOURCES participant_addresses_test.cc LIBS idl)
gwnav_test(task_fingerprint_test unit SOURCES task_fingerprint_test.cc LIBS idl_config)
gwnav_test(checked_type_support_test unit SOURCES checked_type_support_test.cc LIBS idl)
gwnav_test(in_process_delivery_test unit SOURCES in_process_delivery_test.cc
  LIBS idl gwnav_test_support)
