# Queue micro-benchmarks: explorb::rt::SpscQueue/MpmcQueue side by side with moodycamel's
# ReaderWriterQueue/ConcurrentQueue. Builds build/bin/explorb-bench-queues.
find_package(benchmark REQUIRED)
find_path(EXPLORB_READERWRITERQUEUE_INCLUDE_DIR readerwriterqueue/readerwriterqueue.h REQUIRED)
find_path(EXPLORB_CONCURRENTQUEUE_INCLUDE_DIR concurrentqueue/concurrentqueue.h REQUIRED)

add_executable(explorb-bench-queues QueueBench.cpp)
# SYSTEM: the peers' headers are not held to the project's -Werror warning set.
target_include_directories(explorb-bench-queues SYSTEM PRIVATE
  ${EXPLORB_READERWRITERQUEUE_INCLUDE_DIR} ${EXPLORB_CONCURRENTQUEUE_INCLUDE_DIR})
target_link_libraries(explorb-bench-queues PRIVATE
  explorb_rt_queues benchmark::benchmark Threads::Threads explorb_warnings)

# Smoke run (labelled "benchmark", so the release test preset skips it): fails if a queue loses,
# duplicates or reorders items.
add_test(NAME bench_queues_smoke COMMAND explorb-bench-queues --benchmark_min_time=0.01)
set_tests_properties(bench_queues_smoke PROPERTIES LABELS benchmark)
add_subdirectory(dds)
add_subdirectory(sim)
add_subdirectory(can)
add_subdirectory(slam)
add_subdirectory(dopt)
