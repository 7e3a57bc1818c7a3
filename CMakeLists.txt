cmake_minimum_required(VERSION 3.25)
# C is enabled because Cyclone DDS's idlc emits C (designated initializers g++ rejects).
project(explorb-rt VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Active visual SLAM exploration (ExplORB-SLAM) as a real-time onboard executable")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(EXPLORB_WERROR "Treat warnings as errors (CI builds)" OFF)
option(EXPLORB_BUILD_TESTS "Build the tests" ON)
option(EXPLORB_BUILD_BENCHMARKS "Build the explorb-bench-* benchmarks" ON)
set(EXPLORB_SANITIZER "" CACHE STRING "Sanitizer build: '', 'address' (ASan+UBSan) or 'thread' (TSan)")
option(EXPLORB_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang, with EXPLORB_SANITIZER=address)" OFF)
option(EXPLORB_FUZZ_COVERAGE "With EXPLORB_FUZZ: every library instrumented for libFuzzer's coverage too" ON)

# Programs land in bin/ of the build tree, so `build/bin/explorb` and `build/bin/explorb-bench-*`.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# One interface target carries the project's warning and sanitizer flags; every component links it.
add_library(explorb_warnings INTERFACE)
target_compile_options(explorb_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wcast-align -Wnull-dereference -Wdouble-promotion -Wformat=2
  -Wimplicit-fallthrough $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor -Woverloaded-virtual>
  $<$<BOOL:${EXPLORB_WERROR}>:-Werror>)
# clang's -Wdouble-promotion also flags each exact float-to-double initialisation (`double r =
# ranges[i]`); GCC's, the product compiler's, flags the arithmetic promotions the project means.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_compile_options(explorb_warnings INTERFACE -Wno-double-promotion)
endif()
if(EXPLORB_SANITIZER STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(EXPLORB_SANITIZER STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT EXPLORB_SANITIZER STREQUAL "")
  message(FATAL_ERROR "EXPLORB_SANITIZER must be '', 'address' or 'thread', got '${EXPLORB_SANITIZER}'")
endif()
# GCC's -Wmaybe-uninitialized gives false positives under the sanitizers' instrumentation (GCC's
# manual says so; seen in libstdc++'s <regex> at -O1). The release build, -O2 without them, keeps it.
if(NOT EXPLORB_SANITIZER STREQUAL "" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized)
endif()
# Fuzzing: EXPLORB_FUZZ builds the harnesses of tests/fuzz (each links libFuzzer's main with
# -fsanitize=fuzzer, and is itself instrumented for coverage). EXPLORB_FUZZ_COVERAGE instruments
# every library too (-fsanitize=fuzzer-no-link; the other executables of the tree still link): the
# `fuzz` preset's long runs need it to find new paths; the `asan` preset's regression runs replay
# their corpora without it, which keeps its unit tests at half the run time.
if(EXPLORB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EXPLORB_FUZZ needs clang and clang++ (libFuzzer), got ${CMAKE_C_COMPILER_ID}/${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT EXPLORB_SANITIZER STREQUAL "address")
    message(FATAL_ERROR "EXPLORB_FUZZ needs EXPLORB_SANITIZER=address (a harness reports what ASan and UBSan see)")
  endif()
  if(EXPLORB_FUZZ_COVERAGE)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()

find_package(Threads REQUIRED)

add_subdirectory(realtime)
add_subdirectory(drivers)
add_subdirectory(firmware_app)
add_subdirectory(sim_bridge)

if(EXPLORB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EXPLORB_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
