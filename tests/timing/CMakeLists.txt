# Real-time timing checks on this machine (label "timing"); tolerances are in each test's header.
add_executable(timing_periodic PeriodicTimingTest.cpp)
target_link_libraries(timing_periodic PRIVATE explorb_rt_sched GTest::gtest_main explorb_warnings)
add_test(NAME timing_periodic COMMAND timing_periodic)
set_tests_properties(timing_periodic PROPERTIES LABELS "timing" TIMEOUT 60 RUN_SERIAL TRUE)
