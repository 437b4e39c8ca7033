# gwnav: autonomous guidewire navigation, trained in simulation, distributed over DDS.
# One library target per component folder; executables are thin mains and land in build/bin/.
cmake_minimum_required(VERSION 3.22)
project(gwnav VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GWNAV_NATIVE "Compile with -march=native (2-4x faster dense and banded maths)" ON)
option(GWNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GWNAV_TSAN "Build with ThreadSanitizer (not together with GWNAV_SANITIZE)" OFF)
option(GWNAV_BUILD_TESTS "Build tests and benchmarks" ON)
# libFuzzer targets (tests/fuzz/): needs clang; instruments every library for coverage and
# checks it with AddressSanitizer + UBSan. deploy/fuzz.sh configures such a build of its own.
option(GWNAV_FUZZ "Build the libFuzzer targets (clang only)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# Runtime data (QoS profiles, default configs) next to bin/, found relative to the executable.
set(GWNAV_SHARE_DIR ${CMAKE_BINARY_DIR}/share/gwnav)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)

# Warnings apply to our own targets only (generated code is compiled without -Werror noise).
set(GWNAV_WARNINGS -Wall -Wextra -Wpedantic)
if(GWNAV_NATIVE)
  add_compile_options(-march=native)
endif()
if(GWNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GWNAV_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GWNAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GWNAV_TSAN)
  if(GWNAV_SANITIZE OR GWNAV_FUZZ)
    message(FATAL_ERROR "GWNAV_TSAN cannot be combined with GWNAV_SANITIZE or GWNAV_FUZZ")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Eigen puts a matrix product's packing buffers on the stack below this size and mallocs them
# above it. Its default (128 KiB) sends every 256 x 256 product of the learner's networks to the
# heap, 42 mallocs of up to 256 KiB per DDPG update (learner_allocation_test counts them); 1 MiB
# keeps them on the stack (at most 2 x 256 KiB for the largest product, far inside a thread's
# 8 MiB). One value for every target, as the One Definition Rule requires of an Eigen macro.
add_compile_definitions(EIGEN_STACK_ALLOCATION_LIMIT=1048576)

include(GwnavFastddsgen)

add_subdirectory(idl)
add_subdirectory(deploy)
add_subdirectory(sim_core)
add_subdirectory(learner)
add_subdirectory(actor_worker)
add_subdirectory(tracker)
add_subdirectory(manipulator_agent)

if(GWNAV_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
elseif(GWNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
