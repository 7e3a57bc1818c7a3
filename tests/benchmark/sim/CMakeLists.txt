# explorb-bench-sim: the ray-cast sensors (Kinect 640x480 RGB-D with noise, 720-beam lidar) in the
# AWS house and bookstore and the procedural world, ms per frame/scan against the one-core goals
# (15 ms, 2 ms). Google Benchmark; builds build/bin/explorb-bench-sim.
add_executable(explorb-bench-sim SimBench.cpp)
# Same default as explorb-sim (sim_bridge/simulator/app/CMakeLists.txt): the folder holding worlds/.
target_compile_definitions(explorb-bench-sim PRIVATE EXPLORB_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
target_link_libraries(explorb-bench-sim PRIVATE
  explorb_sim_render explorb_sim_world benchmark::benchmark explorb_warnings)

# Smoke run (labelled "benchmark", so the release test preset skips it): the procedural world only,
# so it needs no data; fails only if the program cannot render.
# (The iteration counts are fixed whole sweeps over the poses, so --benchmark_min_time has no effect.)
add_test(NAME bench_sim_smoke COMMAND explorb-bench-sim --benchmark_filter=Procedural)
set_tests_properties(bench_sim_smoke PROPERTIES LABELS benchmark TIMEOUT 120)
