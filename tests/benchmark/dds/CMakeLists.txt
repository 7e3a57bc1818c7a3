# explorb-bench-dds: the project's DDS path (drivers/dds) for a 30 Hz RGB-D stream between two
# processes, against Cyclone's own ddsperf at the same sample sizes and rate, in one run.
# A timed tool (not Google Benchmark); builds build/bin/explorb-bench-dds. Needs `ddsperf`
# (cyclonedds-tools) on PATH at run time.
add_executable(explorb-bench-dds DdsBench.cpp DdsBenchRoles.cpp DdsBenchProcs.cpp)
target_include_directories(explorb-bench-dds PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb-bench-dds PRIVATE explorb_dds explorb_rt_time explorb_warnings)

# Smoke run (labelled "benchmark", so the release test preset skips it): fails only if a process
# could not run or nothing was received; the PASS/MISS verdict does not fail it. Domains 155-157,
# away from the tests (101-104) and from a manual run at the default 150-152.
add_test(NAME bench_dds_smoke COMMAND explorb-bench-dds --seconds 2 --domain 155)
set_tests_properties(bench_dds_smoke PROPERTIES LABELS benchmark TIMEOUT 180)
