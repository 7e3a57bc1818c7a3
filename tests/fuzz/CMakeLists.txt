# libFuzzer harnesses (issue 22), built only with EXPLORB_FUZZ=ON: the `fuzz` preset (clang, ASan+
# UBSan, the libraries instrumented with -fsanitize=fuzzer-no-link) for toolchain/fuzz.sh's long
# runs, and the `asan` preset (only the harnesses instrumented) for the regression runs. One executable
# fuzz_NAME per parser, its seed corpus in corpus/NAME/ (small files, the project's own valid
# inputs; crashing inputs stay there as regressions once fixed). Each is a ctest test, label "fuzz":
# run_harness.sh runs it EXPLORB_FUZZ_SECONDS on a copy of its corpus in the build tree and fails
# on any crash, leak, UB or timeout. toolchain/fuzz.sh runs them long.
# explorb_fuzz builds every harness (the fuzz build preset builds only this, the asan one also it).
set(EXPLORB_FUZZ_SECONDS 5 CACHE STRING "Seconds each fuzz_* ctest runs its harness")
add_custom_target(explorb_fuzz)

function(explorb_fuzz_harness name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${ARG_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS} explorb_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(explorb_fuzz fuzz_${name})
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_harness.sh $<TARGET_FILE:fuzz_${name}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_BINARY_DIR}/regression/${name}
                   ${EXPLORB_FUZZ_SECONDS})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS "fuzz" TIMEOUT 300)
endfunction()

# drivers/dds: the sample validators, fed through Cyclone's normaliser and deserialiser; the config trace
explorb_fuzz_harness(dds_samples SOURCES DdsSamples.cpp LIBS explorb_dds)
explorb_fuzz_harness(dds_trace SOURCES DdsTrace.cpp LIBS explorb_dds)
# drivers/can: frame decoders, the cannelloni codec, SDO
explorb_fuzz_harness(can_frames SOURCES CanFrames.cpp LIBS explorb_can_protocol)
explorb_fuzz_harness(cannelloni SOURCES Cannelloni.cpp LIBS explorb_can_transport)
explorb_fuzz_harness(sdo_responses SOURCES SdoResponses.cpp LIBS explorb_can_protocol)
# firmware_app: the configuration, the vocabulary file
explorb_fuzz_harness(config SOURCES Config.cpp LIBS explorb_config)
explorb_fuzz_harness(vocabulary SOURCES Vocabulary.cpp LIBS explorb_slam_place)
# drivers/formats: route files, g2o, TUM trajectories and dataset folders
explorb_fuzz_harness(route_yaml SOURCES Route.cpp LIBS explorb_formats)
target_compile_definitions(fuzz_route_yaml PRIVATE EXPLORB_ROUTE_EXT=".yaml")
explorb_fuzz_harness(route_text SOURCES Route.cpp LIBS explorb_formats)
target_compile_definitions(fuzz_route_text PRIVATE EXPLORB_ROUTE_EXT=".txt")
explorb_fuzz_harness(g2o SOURCES G2o.cpp LIBS explorb_formats)
explorb_fuzz_harness(tum_trajectory SOURCES TumTrajectory.cpp LIBS explorb_formats)
explorb_fuzz_harness(tum_dataset SOURCES TumDataset.cpp LIBS explorb_formats)
# sim_bridge: the SDF world loader, the COLLADA import, the MCAP reader
explorb_fuzz_harness(sdf_world SOURCES SdfWorld.cpp LIBS explorb_sim_world)
explorb_fuzz_harness(collada SOURCES Collada.cpp LIBS explorb_sim_world)
explorb_fuzz_harness(mcap SOURCES Mcap.cpp LIBS explorb_mcap)

# The seed writer (see SeedWriter.cpp): a plain program, not linked with libFuzzer.
add_executable(explorb-fuzz-seeds SeedWriter.cpp)
target_include_directories(explorb-fuzz-seeds PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb-fuzz-seeds PRIVATE explorb_dds explorb_can_protocol explorb_can_transport explorb_formats
                      explorb_mcap explorb_slam_place explorb_warnings)
