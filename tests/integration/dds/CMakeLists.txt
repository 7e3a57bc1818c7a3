# DDS between real processes on loopback (label "integration").
add_executable(dds_probe DdsProbe.cpp ProbeStream.cpp)
target_include_directories(dds_probe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(dds_probe PRIVATE explorb_dds explorb_formats explorb_rt_time explorb_warnings)

set(PAIR ${CMAKE_CURRENT_SOURCE_DIR}/run_pair.sh)
set(PROBE $<TARGET_FILE:dds_probe>)
# Each test has its own domain id, so tests never see each other's traffic.
add_test(NAME dds_every_topic_between_processes
         COMMAND ${PAIR} -- ${PROBE} send --domain 101 --seconds 20 --ready @READY@ -- ${PROBE} expect --domain 101 --timeout 15)
add_test(NAME dds_late_joiner_gets_latched_topics
         COMMAND ${PAIR} -- ${PROBE} send --domain 102 --latched-only --seconds 20 --ready @READY@
                             -- ${PROBE} expect --domain 102 --latched-only --timeout 10)
add_test(NAME dds_malformed_samples_rejected
         COMMAND ${PAIR} -- ${PROBE} send-malformed --domain 103 --seconds 20 --ready @READY@
                           -- ${PROBE} expect-malformed --domain 103 --timeout 15)
# The camera's 30 Hz colour + depth stream between processes. Best effort, keep last 1: a host
# stall drops frames by design (latest wins), and these VMs stall for a few hundred ms now and
# then (8-10 % lost in one CI run of 6 s), so 85 % must arrive; rates under load are benchmarked
# (explorb-bench-dds), not asserted here.
add_test(NAME dds_rgbd_stream_30hz
         COMMAND ${PAIR} -- ${PROBE} stream --domain 104 --seconds 6 --ready @READY@
                             -- ${PROBE} receive-stream --domain 104 --seconds 6 --min-fraction 0.85)
set_tests_properties(dds_every_topic_between_processes dds_late_joiner_gets_latched_topics
                     dds_malformed_samples_rejected dds_rgbd_stream_30hz
                     PROPERTIES LABELS integration TIMEOUT 120)

# The camera path: DDS -> CameraInput (wq:dds_io) -> mailbox -> a real-time task, no allocation there.
add_executable(camera_input_check CameraInputCheck.cpp $<TARGET_OBJECTS:explorb_test_alloc_counter>)
target_include_directories(camera_input_check PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(camera_input_check PRIVATE explorb_sensors explorb_rt_sched explorb_warnings)
add_test(NAME dds_camera_input_to_realtime_task
         COMMAND ${PAIR} -- ${PROBE} stream --domain 105 --seconds 7 --ready @READY@
                             -- $<TARGET_FILE:camera_input_check> --domain 105 --seconds 4)
set_tests_properties(dds_camera_input_to_realtime_task PROPERTIES LABELS integration TIMEOUT 120)
# Live: processes on timers with rates or delays asserted; each runs alone under `ctest -j2`.
set_tests_properties(dds_every_topic_between_processes dds_late_joiner_gets_latched_topics dds_malformed_samples_rejected
                     dds_rgbd_stream_30hz dds_camera_input_to_realtime_task PROPERTIES PROCESSORS 2)
