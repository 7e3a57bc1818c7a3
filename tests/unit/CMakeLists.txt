# Unit tests: one executable per component, label "unit". Every executable links the allocation
# counter, so any test may prove that a path allocates nothing.
# explorb_unit_tests builds them all, outside `all` (the release and asan build presets name it;
# toolchain/test.sh runs them under ASan+UBSan, not in the release build). THREADS marks the tests
# that run more than one thread of the project's code (label "threads": the tsan preset builds
# explorb_threaded_unit_tests and runs only these). ThreadSanitizer reports races between threads;
# the other tests run the project's code on one thread (the task tests' Cyclone threads are a
# library built without TSan, whose accesses it cannot see), so it would have nothing to report.
add_custom_target(explorb_unit_tests)
add_custom_target(explorb_threaded_unit_tests)
function(explorb_unit_test name)
  cmake_parse_arguments(ARG "THREADS" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} EXCLUDE_FROM_ALL ${ARG_SOURCES} $<TARGET_OBJECTS:explorb_test_alloc_counter>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE EXPLORB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main explorb_warnings)
  # Each test file keeps its own rigs in an anonymous namespace: never one unity file (the sanitizer
  # presets build the libraries so).
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)
  add_dependencies(explorb_unit_tests ${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "unit" TIMEOUT 120)
  if(ARG_THREADS)
    add_dependencies(explorb_threaded_unit_tests ${name})
    set_tests_properties(${name} PROPERTIES LABELS "unit;threads")
  endif()
endfunction()

# realtime/ (the threaded ones also run under TSan, all under ASan+UBSan: see toolchain/test.sh)
explorb_unit_test(unit_rt_spsc_queue THREADS SOURCES SpscQueueTest.cpp LIBS explorb_rt_queues)
explorb_unit_test(unit_rt_mpmc_queue THREADS SOURCES MpmcQueueTest.cpp LIBS explorb_rt_queues)
explorb_unit_test(unit_rt_mailbox THREADS SOURCES MailboxTest.cpp LIBS explorb_rt_queues)
explorb_unit_test(unit_rt_object_pool THREADS SOURCES ObjectPoolTest.cpp LIBS explorb_rt_queues)
explorb_unit_test(unit_rt_budget THREADS SOURCES BudgetTest.cpp LIBS explorb_rt_budget)
explorb_unit_test(unit_rt_work_queue THREADS SOURCES WorkQueueTest.cpp LIBS explorb_rt_sched)
explorb_unit_test(unit_rt_wake_event THREADS SOURCES WakeEventTest.cpp LIBS explorb_rt_sched)
explorb_unit_test(unit_rt_scheduler THREADS SOURCES SchedulerTest.cpp LIBS explorb_rt_sched explorb_rt_queues)
explorb_unit_test(unit_rt_pipeline THREADS SOURCES RtPipelineTest.cpp ${PROJECT_SOURCE_DIR}/tests/support/DemoPipeline.cpp
                  LIBS explorb_rt_sched explorb_rt_queues)

# Real clocks with lateness asserted (a run computing 15 ms must not be counted as held off its
# CPU): each alone under `ctest -j2`, as the live integration tests are.
set_tests_properties(unit_rt_budget unit_rt_work_queue unit_rt_wake_event unit_rt_scheduler unit_rt_pipeline
                     PROPERTIES PROCESSORS 2)

# drivers/formats: the floor shared with the off-board tools
explorb_unit_test(unit_formats SOURCES FormatsAtomicFileTest.cpp FormatsRouteFileTest.cpp FormatsTumAteTest.cpp FormatsG2oTest.cpp
                  FormatsCommandLineTest.cpp
                  LIBS explorb_formats)

# drivers/dds
explorb_unit_test(unit_dds_validation SOURCES DdsValidationTest.cpp LIBS explorb_dds)
explorb_unit_test(unit_dds_msg_idl SOURCES MsgIdlTest.cpp)
explorb_unit_test(unit_dds_participant SOURCES DdsParticipantTest.cpp LIBS explorb_dds)

# sim_bridge/
explorb_unit_test(unit_sim_render SOURCES SimRenderTest.cpp LIBS explorb_sim_render)
explorb_unit_test(unit_sim_motion SOURCES SimMotionTest.cpp LIBS explorb_sim_motion explorb_sim_world)
find_package(OpenCV REQUIRED COMPONENTS features2d)
explorb_unit_test(unit_sim_features SOURCES SimFeaturesTest.cpp LIBS explorb_sim_render explorb_sim_world opencv_features2d)

# firmware_app/
explorb_unit_test(unit_app_config SOURCES ConfigTest.cpp LIBS explorb_config explorb_app)
explorb_unit_test(unit_app_deployment THREADS SOURCES DeploymentTest.cpp LIBS explorb_app)
set_tests_properties(unit_app_deployment PROPERTIES PROCESSORS 2)  # real clock, as unit_rt_* above
explorb_unit_test(unit_gs_mcap SOURCES McapTest.cpp LIBS explorb_mcap)
explorb_unit_test(unit_gs_play SOURCES GsPlayTest.cpp LIBS explorb_gs)
explorb_unit_test(unit_sim_world SOURCES WorldLoaderTest.cpp LIBS explorb_sim_world)
explorb_unit_test(unit_sim_planner SOURCES SimPlannerTest.cpp LIBS explorb_sim_core)
explorb_unit_test(unit_sim_simulation SOURCES SimSimulationTest.cpp LIBS explorb_sim_dds)
explorb_unit_test(unit_nav SOURCES NavTest.cpp NavDepthScanTest.cpp LIBS explorb_mission)

# drivers/can
explorb_unit_test(unit_can_transport SOURCES CanTransportTest.cpp LIBS explorb_can_transport)
explorb_unit_test(unit_can_protocol SOURCES CanProtocolTest.cpp LIBS explorb_can_protocol)
explorb_unit_test(unit_can_device SOURCES CanDeviceTest.cpp LIBS explorb_can_device)
explorb_unit_test(unit_sim_drives SOURCES SimDrivesTest.cpp LIBS explorb_sim_drives explorb_can_transport)
explorb_unit_test(unit_app_motor_control SOURCES MotorControlTest.cpp LIBS explorb_tasks explorb_sim_drives)
explorb_unit_test(unit_telemetry SOURCES TelemetryTest.cpp LIBS explorb_telemetry)
explorb_unit_test(unit_slam_orb SOURCES SlamOrbTest.cpp LIBS explorb_slam_features opencv_imgcodecs)
explorb_unit_test(unit_slam_optim SOURCES SlamOptimTest.cpp LIBS explorb_slam_optim)
explorb_unit_test(unit_slam_ba SOURCES SlamBaTest.cpp LIBS explorb_slam_ba)
explorb_unit_test(unit_slam_pose_graph SOURCES SlamPoseGraphTest.cpp LIBS explorb_slam_ba)
explorb_unit_test(unit_slam_mapping SOURCES SlamMappingTest.cpp LIBS explorb_slam_tracking)
explorb_unit_test(unit_slam_frame SOURCES SlamFrameTest.cpp LIBS explorb_slam_tracking)
explorb_unit_test(unit_slam_loop SOURCES SlamLoopTest.cpp LIBS explorb_slam_tracking)
explorb_unit_test(unit_slam_odometry SOURCES SlamOdometryTest.cpp LIBS explorb_slam_tracking)
# Eight drives of a synthetic tracker: well under a second in release, about 3 minutes under ThreadSanitizer.
set_tests_properties(unit_slam_odometry PROPERTIES TIMEOUT 400)
explorb_unit_test(unit_slam_place SOURCES SlamPlaceTest.cpp LIBS explorb_slam_place opencv_imgcodecs)
explorb_unit_test(unit_decision_dopt SOURCES DecisionDOptimalityTest.cpp LIBS explorb_decision explorb_formats)
explorb_unit_test(unit_graph_extraction SOURCES GraphExtractionTest.cpp LIBS explorb_graph)

# The tasks of firmware_app/tasks, one test file each.
add_subdirectory(tasks)
