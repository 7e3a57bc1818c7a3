# explorb-sim's command line (label "integration").
set(EXPECT ${PROJECT_SOURCE_DIR}/tests/integration/expect_run.cmake)
set(SCRATCH ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set(SIM $<TARGET_FILE:explorb-sim>)
add_test(NAME sim_render_procedural COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|render|--world|procedural|--seed|3|--pose|0|0|0.5|--out|${SCRATCH}/procedural"
         -DEXPECT_EXIT=0 "-DEXPECT_OUTPUT=procedural-3: [0-9]+ models.*rendered at \\(0.00, 0.00, 0.50 rad\\)" -P ${EXPECT})
add_test(NAME sim_render_house COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|render|--world|house|--pose|0|0|0|--noise|off|--out|${SCRATCH}/house"
         -DEXPECT_EXIT=0 "-DEXPECT_OUTPUT=small_house: 87 models, 147764 visual.*2 substitutions.*aws_Carpet_01.png missing" -P ${EXPECT})
add_test(NAME sim_render_missing_world COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|render|--world|/nonexistent/x.world|--out|${SCRATCH}/none"
         -DEXPECT_EXIT=1 "-DEXPECT_OUTPUT=/nonexistent/x.world" -P ${EXPECT})
add_test(NAME sim_render_bad_pose COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|render|--pose|1|two|3|--out|${SCRATCH}/none" -DEXPECT_EXIT=2
         "-DEXPECT_OUTPUT=bad value for --pose: expected --pose X Y YAW" -P ${EXPECT})
# The images a render leaves: 8-bit colour, 16-bit depth, the scan plot.
add_test(NAME sim_render_outputs COMMAND ${CMAKE_COMMAND} -DDIR=${SCRATCH}/procedural -P ${CMAKE_CURRENT_SOURCE_DIR}/check_render.cmake)
set_tests_properties(sim_render_outputs PROPERTIES DEPENDS sim_render_procedural)
set_tests_properties(sim_render_procedural sim_render_house sim_render_missing_world sim_render_bad_pose sim_render_outputs
                     PROPERTIES LABELS integration TIMEOUT 120)
# explorb-sim route: the procedural world's mission route (the figure-eight's 16 waypoints).
add_test(NAME sim_route_procedural COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|route|--world|procedural|--out|${CMAKE_CURRENT_BINARY_DIR}/eight.txt" -DEXPECT_EXIT=0
         "-DEXPECT_OUTPUT=16 waypoints written to .*eight.txt" -P ${EXPECT})
set_tests_properties(sim_route_procedural PROPERTIES LABELS integration TIMEOUT 60)
# A clone without ../shared has no AWS worlds: the house test says so and is skipped, not failed.
set_tests_properties(sim_render_house PROPERTIES SKIP_REGULAR_EXPRESSION "no AWS worlds under")

# explorb-sim run over DDS between real processes: the robot's side receives every sensor stream at
# its rate and drives the base over rt/cmd_vel (domain 130).
add_executable(sim_stream_check SimStreamCheck.cpp)
target_include_directories(sim_stream_check PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sim_stream_check PRIVATE explorb_sensors explorb_rt_time explorb_warnings)
add_test(NAME sim_run_streams_over_dds
         COMMAND ${PROJECT_SOURCE_DIR}/tests/integration/dds/run_pair.sh --
                 ${SIM} run --world procedural --seed 3 --domain 130 --rtf 0.5 --duration 60 --ready @READY@ --
                 $<TARGET_FILE:sim_stream_check> --domain 130 --turn 2 --timeout 60)
set_tests_properties(sim_run_streams_over_dds PROPERTIES LABELS integration TIMEOUT 120)

# explorb-sim drive: a figure-eight recorded as a TUM RGB-D folder, twice, identical; bad input.
add_test(NAME sim_drive_deterministic_tum COMMAND ${CMAKE_COMMAND} -DSIM=${SIM}
         "-DARGS=--world|procedural|--seed|3|--duration|3" -DDIR=${SCRATCH}/drive -P ${CMAKE_CURRENT_SOURCE_DIR}/check_drive.cmake)
add_test(NAME sim_drive_bad_path COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|drive|--world|procedural|--path|/nonexistent/route.txt|--out|${SCRATCH}/none" -DEXPECT_EXIT=1
         "-DEXPECT_OUTPUT=/nonexistent/route.txt: cannot open" -P ${EXPECT})
add_test(NAME sim_drive_existing_out COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|drive|--world|procedural|--out|${CMAKE_CURRENT_SOURCE_DIR}" -DEXPECT_EXIT=1
         "-DEXPECT_OUTPUT=exists already" -P ${EXPECT})
# The house's own route (planned round the furniture), the first 8 s.
add_test(NAME sim_drive_house_route COMMAND ${CMAKE_COMMAND}
         "-DCMD=${SIM}|drive|--world|house|--path|${PROJECT_SOURCE_DIR}/../shared/data/worlds/small-house/routes/route.yaml|--duration|8|--out|${SCRATCH}/house-drive"
         -DCLEAN_DIR=${SCRATCH}/house-drive -DEXPECT_EXIT=0 "-DEXPECT_OUTPUT=route: [0-9]+ waypoints.*drove [0-9.]+ m in 8.0 sim s .*241 frames at 30 Hz, bumps 0" -P ${EXPECT})
set_tests_properties(sim_drive_deterministic_tum sim_drive_bad_path sim_drive_existing_out sim_drive_house_route
                     PROPERTIES LABELS integration TIMEOUT 600)
set_tests_properties(sim_drive_house_route PROPERTIES SKIP_REGULAR_EXPRESSION "no AWS worlds under")

# explorb-sim run --run-dir: 3 sim s of the procedural world as fast as possible (domain 171) leave
# ground_truth.tum (a pose per camera frame: 90 or 91 at 30 Hz) and sim.json (end_reason duration).
add_test(NAME sim_run_dir_written COMMAND ${CMAKE_COMMAND} -DSIM=${SIM}
         "-DARGS=--world|procedural|--duration|3|--rtf|0|--domain|171" -DDIR=${SCRATCH}/run-dir
         -DFRAMES_MIN=85 -DFRAMES_MAX=95 -DEND_REASON=duration -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_dir.cmake)
# The robot goes away: a stub master on CAN over UDP (ports 24310/24311) falls silent 2 s after the
# drives answered it; explorb-sim says so, exits 3 and still writes the run folder (domain 172).
add_executable(can_master_stub CanMasterStub.cpp)
target_include_directories(can_master_stub PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(can_master_stub PRIVATE explorb_can_protocol explorb_can_transport explorb_warnings)
add_test(NAME sim_robot_lost_exit_3
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_robot_lost.sh ${SIM} $<TARGET_FILE:can_master_stub> 172 24310 24311
                 ${SCRATCH}/robot-lost)
set_tests_properties(sim_run_dir_written sim_robot_lost_exit_3 PROPERTIES LABELS integration TIMEOUT 120)
# Live: processes on timers with rates or delays asserted; each runs alone under `ctest -j2`.
set_tests_properties(sim_run_streams_over_dds sim_run_dir_written sim_robot_lost_exit_3 PROPERTIES PROCESSORS 2)
