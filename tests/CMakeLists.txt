# Tests: tests/<component>/ for unit tests, tests/integration/ for several processes, tests/bench/
# for benchmarks (which print figures and never pass/fail on time).
#
# Every test executable is one CTest test with its own DDS domain (GWNAV_TEST_DOMAIN, handed
# out deterministically from 10 upwards, at most 100), so parallel ctest runs never cross-talk.
# Test binaries land in build/bin like every executable.
set(GWNAV_TEST_BIN ${CMAKE_BINARY_DIR}/bin)

add_library(gwnav_test_support STATIC support/child_process.cc support/small_disk.cc
            support/wire_samples.cc)
target_include_directories(gwnav_test_support PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(gwnav_test_support PUBLIC idl runtime)
target_compile_options(gwnav_test_support PRIVATE ${GWNAV_WARNINGS})

# A counting global operator new, for the tests that assert allocation-free hot paths only.
add_library(gwnav_allocation_counter STATIC support/allocation_counter.cc)
target_include_directories(gwnav_allocation_counter PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(gwnav_allocation_counter PRIVATE ${GWNAV_WARNINGS})

# Toy goal-reaching tasks for the learning tests.
add_library(gwnav_learning_test_support STATIC support/point_mass_task.cc)
target_link_libraries(gwnav_learning_test_support PUBLIC actor_worker)
target_compile_options(gwnav_learning_test_support PRIVATE ${GWNAV_WARNINGS})

set_property(GLOBAL PROPERTY GWNAV_NEXT_TEST_DOMAIN 10)

# Hands out the next free test domain in `out_var`.
function(gwnav_allocate_domain out_var)
  get_property(domain GLOBAL PROPERTY GWNAV_NEXT_TEST_DOMAIN)
  if(domain GREATER 100)
    message(FATAL_ERROR "more tests than DDS test domains 10-100")
  endif()
  math(EXPR next "${domain} + 1")
  set_property(GLOBAL PROPERTY GWNAV_NEXT_TEST_DOMAIN ${next})
  set(${out_var} ${domain} PARENT_SCOPE)
endfunction()

set(GWNAV_TEST_ENV_MODIFICATION
  "ROS_DISCOVERY_SERVER=unset:" "FASTRTPS_DEFAULT_PROFILES_FILE=unset:")
if(GWNAV_SANITIZE)
  # Debian's libfastrtps 2.9.1 frees an RTPSReader member with a sized delete of the wrong
  # size (inside the library, seen in ~RTPSReader): not ours to fix, so that one check is off.
  # Everything else AddressSanitizer and UBSan find still fails the test, and every leak but
  # the OpenSSL objects Fast DDS's security plugins lose (tests/lsan_suppressions.txt).
  list(APPEND GWNAV_TEST_ENV_MODIFICATION "ASAN_OPTIONS=set:new_delete_type_mismatch=0"
    "LSAN_OPTIONS=set:suppressions=${CMAKE_SOURCE_DIR}/tests/lsan_suppressions.txt")
endif()
if(GWNAV_TSAN)
  # Races inside the uninstrumented libfastrtps are its own (TSan cannot see its atomics);
  # every report with a frame of ours fails the test, in the test and in the processes it starts.
  list(APPEND GWNAV_TEST_ENV_MODIFICATION
    "TSAN_OPTIONS=set:halt_on_error=1 exitcode=66 suppressions=${CMAKE_SOURCE_DIR}/tests/tsan_suppressions.txt")
endif()

# gwnav_test(NAME LABEL SOURCES ... LIBS ... [TIMEOUT s] [RUN_SERIAL] [THREADS])
# THREADS: the test runs code of ours on several threads (or starts processes that do); it is
# also labelled "threads", the set deploy/tsan.sh runs under ThreadSanitizer.
function(gwnav_test name label)
  cmake_parse_arguments(T "RUN_SERIAL;THREADS" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(T_THREADS)
    list(APPEND label threads)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} gwnav_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${GWNAV_WARNINGS})
  gwnav_allocate_domain(domain)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    LABELS "${label}"
    TIMEOUT ${T_TIMEOUT}
    RUN_SERIAL ${T_RUN_SERIAL}
    ENVIRONMENT "GWNAV_TEST_DOMAIN=${domain};GWNAV_QOS_PROFILES=${GWNAV_SHARE_DIR}/qos_profiles.xml;GWNAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin;GWNAV_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
    ENVIRONMENT_MODIFICATION "${GWNAV_TEST_ENV_MODIFICATION}")
endfunction()

gwnav_test(child_process_test unit SOURCES support/child_process_test.cc)

add_subdirectory(architecture)
add_subdirectory(idl)
add_subdirectory(deploy)
add_subdirectory(sim_core)
add_subdirectory(learner)
add_subdirectory(actor_worker)
add_subdirectory(tracker)
add_subdirectory(manipulator_agent)
add_subdirectory(monitor)
add_subdirectory(integration)
add_subdirectory(security)
add_subdirectory(fuzz)
add_subdirectory(bench)
