# The wheel-drive control path end to end (label "integration"): the master's own code against the
# emulated drives, on the in-process virtual bus and on CAN over UDP (the SocketCAN run is in hil).
add_executable(can_scenarios CanScenarios.cpp)
target_include_directories(can_scenarios PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(can_scenarios PRIVATE explorb_tasks explorb_sim_drives explorb_can_transport Threads::Threads explorb_warnings)
add_test(NAME can_scenarios_virtual_bus COMMAND can_scenarios --transport virtual)
add_test(NAME can_scenarios_udp COMMAND can_scenarios --transport udp --port 24100)
set_tests_properties(can_scenarios_virtual_bus can_scenarios_udp PROPERTIES LABELS integration TIMEOUT 120)

# The two real programs over CAN on UDP: explorb configures and starts explorb-sim's emulated
# drives at start-up, runs motor_control, and leaves them shut down when it exits.
set(CAN_CONFIG ${CMAKE_CURRENT_BINARY_DIR}/explorb-can-udp.yaml)
file(WRITE ${CAN_CONFIG} "dds: {domain_id: 131}\ncan: {transport: udp, udp_local_port: 24200, udp_remote_port: 24201}\n")
add_test(NAME can_explorb_drives_explorb_sim
         COMMAND ${PROJECT_SOURCE_DIR}/tests/integration/dds/run_pair.sh 1.5 --
                 $<TARGET_FILE:explorb-sim> run --world procedural --domain 131 --can-udp 24201 24200 --duration 120 --
                 ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:explorb>|--config|${CAN_CONFIG}|--self-check|--duration|2"
                 -DEXPECT_EXIT=0 "-DEXPECT_OUTPUT=CAN wheel drives \\(udp\\): drives 1 and 2 configured"
                 -P ${PROJECT_SOURCE_DIR}/tests/integration/expect_run.cmake)
set_tests_properties(can_explorb_drives_explorb_sim PROPERTIES LABELS integration TIMEOUT 120)
