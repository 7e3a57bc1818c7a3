# explorb-bench-can: motor_control's jitter next to a bare clock_nanosleep loop, and the
# command-to-wire latency, on UDP (native) or SocketCAN (in the hil VM: emulated time).
add_executable(explorb-bench-can CanBench.cpp)
target_include_directories(explorb-bench-can PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(explorb-bench-can PRIVATE explorb_tasks explorb_sim_drives explorb_can_transport Threads::Threads explorb_warnings)
add_test(NAME bench_can_smoke COMMAND explorb-bench-can --transport udp --seconds 3)
set_tests_properties(bench_can_smoke PROPERTIES LABELS benchmark TIMEOUT 60)
