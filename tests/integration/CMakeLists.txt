# Multi-process tests of the wire contract. gw-wire-peer is the other process.
add_executable(gw-wire-peer wire_peer_main.cc)
target_link_libraries(gw-wire-peer PRIVATE runtime idl gwnav_test_support)
target_compile_options(gw-wire-peer PRIVATE ${GWNAV_WARNINGS})

set(peer_libs idl runtime)
gwnav_test(wire_roundtrip_test integration SOURCES wire_roundtrip_test.cc LIBS ${peer_libs})
gwnav_test(policy_weights_test integration SOURCES policy_weights_test.cc LIBS ${peer_libs})
gwnav_test(discovery_test integration SOURCES discovery_test.cc LIBS ${peer_libs} TIMEOUT 180)
gwnav_test(actor_status_test integration SOURCES actor_status_test.cc LIBS ${peer_libs})
# Serial: it compares /dev/shm before and after, which another test's participants would disturb.
gwnav_test(clean_shutdown_test integration SOURCES clean_shutdown_test.cc LIBS ${peer_libs}
  RUN_SERIAL)
foreach(t wire_roundtrip_test policy_weights_test discovery_test actor_status_test
          clean_shutdown_test)
  add_dependencies(${t} gw-wire-peer)
endforeach()

# No packet leaves loopback: inside a network namespace of its own with a veth interface,
# the round-trip and weights tests run and its transmit counter must not move; a control run
# with Fast DDS's untouched defaults must move it (so the check can see traffic at all).
# Needs root for the namespace; skipped (exit 77) otherwise.
gwnav_allocate_domain(netns_domain)
add_test(NAME loopback_only_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/loopback_only_test.sh
          ${GWNAV_TEST_BIN}/gw-wire-peer ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_defaults_profile.xml
          ${GWNAV_TEST_BIN}/wire_roundtrip_test ${GWNAV_TEST_BIN}/policy_weights_test)
set_tests_properties(loopback_only_test PROPERTIES
  LABELS integration TIMEOUT 180 SKIP_RETURN_CODE 77
  ENVIRONMENT "GWNAV_TEST_DOMAIN=${netns_domain};GWNAV_QOS_PROFILES=${GWNAV_SHARE_DIR}/qos_profiles.xml"
  ENVIRONMENT_MODIFICATION "${GWNAV_TEST_ENV_MODIFICATION}")

# The distributed actor-learner as processes (gw-learner, gw-actor), and the local cluster
# script that supervises them.
gwnav_test(distributed_training_test integration SOURCES distributed_training_test.cc
           LIBS idl idl_config runtime TIMEOUT 400 THREADS)
add_dependencies(distributed_training_test gw-learner gw-actor)
# Serial: it compares /dev/shm before and after.
gwnav_allocate_domain(cluster_script_domain)
add_test(NAME cluster_script_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_script_test.sh)
set_tests_properties(cluster_script_test PROPERTIES
  LABELS integration TIMEOUT 300 RUN_SERIAL TRUE
  ENVIRONMENT "GWNAV_TEST_DOMAIN=${cluster_script_domain};GWNAV_QOS_PROFILES=${GWNAV_SHARE_DIR}/qos_profiles.xml;GWNAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin;GWNAV_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
  ENVIRONMENT_MODIFICATION "${GWNAV_TEST_ENV_MODIFICATION}")
gwnav_test(bench_experience_test integration SOURCES bench_experience_test.cc
           LIBS learner_wire idl idl_config runtime TIMEOUT 180)
add_dependencies(bench_experience_test gw-learner)

# deploy/cluster.sh up --hosts across three network namespaces on a bridge: bad hosts files,
# training across hosts, a host cut off and back, a clean down. Needs root (skipped otherwise).
gwnav_allocate_domain(multihost_domain)
add_test(NAME multihost_cluster_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_cluster_test.sh)
set_tests_properties(multihost_cluster_test PROPERTIES
  LABELS integration TIMEOUT 480 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "GWNAV_TEST_DOMAIN=${multihost_domain};GWNAV_QOS_PROFILES=${GWNAV_SHARE_DIR}/qos_profiles.xml;GWNAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin;GWNAV_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
  ENVIRONMENT_MODIFICATION "${GWNAV_TEST_ENV_MODIFICATION}")

# deploy/slurm/gwnav.sbatch on a one-node Slurm that the test starts (munged, slurmctld, slurmd).
# Its own label: deploy/test.sh --cluster-tests (or ctest -L slurm) runs it; the default run does not.
add_test(NAME slurm_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh)
set_tests_properties(slurm_test PROPERTIES
  LABELS slurm TIMEOUT 420 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "GWNAV_QOS_PROFILES=${GWNAV_SHARE_DIR}/qos_profiles.xml;GWNAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin;GWNAV_SOURCE_DIR=${CMAKE_SOURCE_DIR}")

# The same cluster over real ssh: an sshd of the test's own in two of the namespaces. Its own
# label: deploy/test.sh --cluster-tests runs it (it needs openssh-server); the default run does not.
gwnav_allocate_domain(multihost_ssh_domain)
add_test(NAME multihost_ssh_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_ssh_test.sh)
set_tests_properties(multihost_ssh_test PROPERTIES
  LABELS ssh TIMEOUT 420 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "GWNAV_TEST_DOMAIN=${multihost_ssh_domain};GWNAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin;GWNAV_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
